# bench/fit: fit_population prints bench-control's hidden floats for `make bench-fit`
# (bench/fit/fit_bench.py flies them in float-sim and fits them with the station's fit).
if(TARGET float_sim_world)
  add_executable(fit_population population_main.cpp ../control/population.cpp)
  target_include_directories(fit_population PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../control)
  target_link_libraries(fit_population PRIVATE float_sim_world)
endif()
