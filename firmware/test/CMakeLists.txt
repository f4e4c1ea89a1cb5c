# GoogleTest suites of the portable core: every firmware/test/*_test.cpp joins one executable.
find_package(GTest REQUIRED)
file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB CORE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(core_tests ${CORE_TEST_SOURCES} ${CORE_TEST_SUPPORT})
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  # ESPA's internal pieces with their own unit tests (sensor_watch.h)
  ${CMAKE_CURRENT_SOURCE_DIR}/../lib/float_app/src)
target_link_libraries(core_tests PRIVATE float_core float_sim_models GTest::gtest GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 30)

# HIL's fixed-memory check (issue 17) replaces the global operator new, so it is its own executable.
add_executable(hil_memory_tests ${CMAKE_CURRENT_SOURCE_DIR}/alloc/hil_memory_test.cpp)
target_include_directories(hil_memory_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../lib/float_app/src)
target_link_libraries(hil_memory_tests PRIVATE float_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(hil_memory_tests DISCOVERY_TIMEOUT 30)
