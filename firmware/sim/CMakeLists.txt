# float-sim: the firmware core (FloatApp + BridgeApp) on simulated hardware in a simulated pool.
#   float_sim_models  actuator, sensors, virtual radio, devices, judge, scenarios (no firmware apps);
#                     the plant and its parameters are firmware/lib/pool_model (fw_pool_model), which
#                     the HIL mode also runs on ESPA
#   float_sim_world   World (both apps wired to the models) + headless mission runner and report
#   float-sim         the executable (build/float-sim): interactive pty/TCP or headless `run`
#   sim_tests         GoogleTest suite under ctest
find_package(nlohmann_json 3 REQUIRED)

add_library(float_sim_models STATIC
  world/src/actuator.cpp
  world/src/devices.cpp
  world/src/judge.cpp
  world/src/power.cpp
  world/src/radio.cpp
  world/src/scenario.cpp
  world/src/sensors.cpp)
target_include_directories(float_sim_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/world/include)
target_link_libraries(float_sim_models PUBLIC fw_pool_model fw_hal fw_common nlohmann_json::nlohmann_json)

add_library(float_sim_world STATIC
  world/src/world.cpp
  world/src/drill.cpp
  world/src/mission_run.cpp
  world/src/packet_judge.cpp
  world/src/report.cpp
  world/src/station.cpp)
target_link_libraries(float_sim_world PUBLIC float_sim_models float_core)

add_executable(float-sim
  app/main.cpp
  app/cli.cpp
  app/interactive.cpp
  app/serial_ports.cpp)
target_link_libraries(float-sim PRIVATE float_sim_world)
set_target_properties(float-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(GTest REQUIRED)
file(GLOB SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/models/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test/world/*_test.cpp)
add_executable(sim_tests ${SIM_TESTS})
target_link_libraries(sim_tests PRIVATE float_sim_world GTest::gtest GTest::gtest_main)
target_compile_definitions(sim_tests PRIVATE FLOAT_SIM_BINARY="$<TARGET_FILE:float-sim>"
                                             FLOAT_SIM_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 30 TEST_PREFIX "sim.")

# libfloat_plant.so: the plant above (lib/pool_model, compiled from the same sources) behind a C API
# for the station's fit (server/float_station/fit, loaded with ctypes): one physics model.
add_library(float_plant SHARED
  fit/plant_capi.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../lib/pool_model/src/plant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../lib/pool_model/src/params.cpp)
target_include_directories(float_plant PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/fit
  ${CMAKE_CURRENT_SOURCE_DIR}/../include
  ${CMAKE_CURRENT_SOURCE_DIR}/../lib/pool_model/include)
target_compile_definitions(float_plant PRIVATE FLOAT_HOST_BUILD=1)
set_target_properties(float_plant PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The C API is tested against the Plant it wraps (test/models/plant_capi_test.cpp).
target_sources(sim_tests PRIVATE fit/plant_capi.cpp)
target_include_directories(sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fit)
