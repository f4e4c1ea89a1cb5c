# bench/control: Monte-Carlo benchmark of the depth controllers (build/bench/control/control_bench).
# Every float flies float-sim's world (float_sim_world: the firmware's own FloatApp, sequencer and
# motion code), so there is no bench copy of the plant, the sequencer or the judge.
find_package(Threads REQUIRED)
if(TARGET float_sim_world)
  add_executable(control_bench main.cpp population.cpp)
  target_include_directories(control_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(control_bench PRIVATE float_sim_world Threads::Threads)
  target_compile_definitions(control_bench PRIVATE
    CONTROL_BENCH_DEFAULT_OUT="${PROJECT_SOURCE_DIR}/bench/out/control.json")
  # make test's short seeded slice: a few floats (and two in World Championship water), the cascade
  # must pass them all (honest judge).
  add_test(NAME control_bench.slice
    COMMAND control_bench --floats 4 --wc-floats 2 --seed 7 --controllers cascade --min-pass 1.0
            --out ${CMAKE_BINARY_DIR}/bench-slice/control.json)

  # Corner floats (smallest/largest authority, inertia and drag; slowest stroke) under ctest.
  find_package(GTest REQUIRED)
  add_executable(control_corners_test corners_test.cpp population.cpp)
  target_include_directories(control_corners_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(control_corners_test PRIVATE float_sim_world GTest::gtest GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(control_corners_test DISCOVERY_TIMEOUT 30 TEST_PREFIX "control.")
endif()
