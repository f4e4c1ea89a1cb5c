# bench/control: Monte-Carlo benchmark of the depth controllers (build/bench/control/control_bench).
# Flies float_core's controllers (cascade, PID) through firmware/sim's plant models when they are
# built (add this directory after firmware/sim), else through the test plant of firmware/test/support.
add_executable(control_bench
  main.cpp
  mission.cpp
  plants.cpp
  population.cpp
  ${PROJECT_SOURCE_DIR}/firmware/test/support/control_plant.cpp)
target_include_directories(control_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/firmware/test)
target_link_libraries(control_bench PRIVATE float_core)
if(TARGET float_sim_models)
  target_link_libraries(control_bench PRIVATE float_sim_models)
  target_compile_definitions(control_bench PRIVATE CONTROL_BENCH_HAVE_SIM=1)
endif()
target_compile_definitions(control_bench PRIVATE
  CONTROL_BENCH_DEFAULT_OUT="${PROJECT_SOURCE_DIR}/bench/out/control.json")
