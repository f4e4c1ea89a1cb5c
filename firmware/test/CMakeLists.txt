# GoogleTest suites of the portable core: every firmware/test/*_test.cpp joins one executable.
find_package(GTest REQUIRED)
file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB CORE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
# alloc/alloc_count.cpp replaces the global operator new so the fixed-memory tests can count.
add_executable(core_tests ${CORE_TEST_SOURCES} ${CORE_TEST_SUPPORT} ${CMAKE_CURRENT_SOURCE_DIR}/alloc/alloc_count.cpp)
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  # ESPA's internal pieces with their own unit tests (sensor_watch.h)
  ${CMAKE_CURRENT_SOURCE_DIR}/../lib/float_app/src)
target_link_libraries(core_tests PRIVATE float_core float_sim_models GTest::gtest GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 30)
add_subdirectory(layering)  # the core libraries include only what their layer links
# One line of every signal the firmware emits, for the station parser's contract test.
add_executable(signal_examples signal_examples.cpp)
target_link_libraries(signal_examples PRIVATE fw_protocol)
set_target_properties(signal_examples PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
