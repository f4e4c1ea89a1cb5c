# bench/hil: the HIL mode's tick cost on the host (build/bench/hil/hil_bench, make bench-hil).
# The one counting replacement of operator new, shared with core_tests' fixed-memory tests.
add_executable(hil_bench main.cpp ${PROJECT_SOURCE_DIR}/firmware/test/alloc/alloc_count.cpp)
target_include_directories(hil_bench PRIVATE ${PROJECT_SOURCE_DIR}/firmware/lib/float_app/src
  ${PROJECT_SOURCE_DIR}/firmware/test/alloc)
target_link_libraries(hil_bench PRIVATE float_core)
target_compile_definitions(hil_bench PRIVATE HIL_BENCH_DEFAULT_OUT="${PROJECT_SOURCE_DIR}/bench/out/hil.json")
