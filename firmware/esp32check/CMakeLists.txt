# Compile check of the ESP32 board adapters (firmware/lib/esp32*) and the three board mains against
# the project's API-faithful stand-in headers (firmware/stand_in), with the project's -Wall -Wextra
# -Werror. Nothing is linked: this checks types and calls, not behaviour. One object library per
# Arduino core generation, so both ESP-NOW callback signatures (and the LEDC API change) are checked:
#   esp32check_core2: arduino-esp32 2.0.17 / IDF 4.4 (espressif32@6.13.0, what platformio.ini builds)
#   esp32check_core3: arduino-esp32 3.3.x  / IDF 5.5 (pioarduino 55.03.x), with OTA credentials set
#                     and an ESP-NOW encryption key
#   esp32check_pool:  ESPA's main with -DPOOL_TEST_PROFILE (the espA_pool env), core 2.0.17
#   esp32check_hil:   ESPA's main with the HIL code (pool_model, float_app, mission_log), core 2.0.17
set(FW ${CMAKE_CURRENT_SOURCE_DIR}/..)
# One PlatformIO library per set of third-party libraries (esp32: the core only; esp32_stepper,
# esp32_tof, esp32_sensors, esp32_ota), so a board env compiles only the adapters its main includes.
set(ESP32_ADAPTER_LIBS esp32 esp32_stepper esp32_tof esp32_sensors esp32_ota)
set(ESP32_ADAPTER_SOURCES)
set(ESP32_ADAPTER_INCLUDES)
foreach(lib ${ESP32_ADAPTER_LIBS})
  file(GLOB sources CONFIGURE_DEPENDS ${FW}/lib/${lib}/src/*.cpp)
  list(APPEND ESP32_ADAPTER_SOURCES ${sources})
  list(APPEND ESP32_ADAPTER_INCLUDES ${FW}/lib/${lib}/include)
endforeach()
set(ESP32_MAINS ${FW}/src/espA/main.cpp ${FW}/src/espB/main.cpp ${FW}/src/espA_manual_keyboard/main.cpp)
set_source_files_properties(${FW}/src/espA/main.cpp PROPERTIES COMPILE_DEFINITIONS ESPA_BUILD)
set_source_files_properties(${FW}/src/espA_manual_keyboard/main.cpp PROPERTIES COMPILE_DEFINITIONS ESPA_BUILD)
set_source_files_properties(${FW}/src/espB/main.cpp PROPERTIES COMPILE_DEFINITIONS ESPB_BUILD)

function(add_esp32_check name idf_major idf_minor)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} PRIVATE
    ${FW}/stand_in
    ${ESP32_ADAPTER_INCLUDES}
    $<TARGET_PROPERTY:float_core,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(${name} PRIVATE
    ESP32 ESP_PLATFORM ARDUINO_ARCH_ESP32 ARDUINO=10812
    FS_STANDIN_IDF_MAJOR=${idf_major} FS_STANDIN_IDF_MINOR=${idf_minor})
endfunction()

add_esp32_check(esp32check_core2 4 4 ${ESP32_ADAPTER_SOURCES} ${ESP32_MAINS})
add_esp32_check(esp32check_core3 5 5 ${ESP32_ADAPTER_SOURCES} ${ESP32_MAINS})
target_compile_definitions(esp32check_core3 PRIVATE
  [[FLOAT_AP_SSID="FloatCheck"]] [[FLOAT_AP_PASSWORD="check-only-not-a-secret"]]
  [[FS_ESPNOW_LMK="check-only-key16"]])  # compiles the encrypted-peer branch too
add_esp32_check(esp32check_pool 4 4 ${FW}/src/espA/main.cpp)
target_compile_definitions(esp32check_pool PRIVATE POOL_TEST_PROFILE)

# The HIL build (issue 17): ESPA's main with the portable code that runs float-sim's plant on the
# board (lib/pool_model, ESPA's app with its HIL gates and console commands, the flash log), compiled
# with the board's defines against the stand-ins, as PlatformIO's LDF pulls them into env espA.
file(GLOB ESP32_HIL_SOURCES CONFIGURE_DEPENDS ${FW}/lib/pool_model/src/*.cpp ${FW}/lib/float_app/src/*.cpp
  ${FW}/lib/mission_log/src/*.cpp)
add_esp32_check(esp32check_hil 4 4 ${FW}/src/espA/main.cpp ${ESP32_HIL_SOURCES})
target_include_directories(esp32check_hil PRIVATE ${FW}/lib/float_app/src)

add_custom_target(esp32check DEPENDS esp32check_core2 esp32check_core3 esp32check_pool esp32check_hil)

# Host tests of the adapters' own logic (ESP-NOW queueing, send results, peer/RSSI filtering, the
# TOF frame reduction, the OTA window's hand-over, routes and upload flow, and the library traps of
# the stepper, Bar02, VL53L7CX, INA219 and NVS adapters) against the stand-ins plus
# test doubles of the WiFi task and the web server, once per core generation (core3 with throwaway AP
# credentials, core2 without: the refusal path). They join ctest like the core suite.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(core 2 3)
  set(name esp32_adapter_tests_core${core})
  add_executable(${name}
    ${CMAKE_CURRENT_SOURCE_DIR}/host/adapter_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/host/ota_portal_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/host/device_adapters_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/host/fake_wifi.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/host/fake_web.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/host/fake_devices.cpp
    ${FW}/lib/esp32/src/espnow_radio.cpp
    ${FW}/lib/esp32_ota/src/ota_portal.cpp
    ${FW}/lib/esp32_tof/src/vl53l7cx_frame.cpp
    ${FW}/lib/esp32_tof/src/vl53l7cx_range.cpp
    ${FW}/lib/esp32_sensors/src/bar02_pressure.cpp
    ${FW}/lib/esp32_stepper/src/fas_stepper.cpp
    ${FW}/lib/esp32_sensors/src/ina219_battery.cpp
    ${FW}/lib/esp32/src/nvs_settings.cpp)
  target_include_directories(${name} PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/host
    ${FW}/stand_in
    ${ESP32_ADAPTER_INCLUDES}
    $<TARGET_PROPERTY:float_core,INTERFACE_INCLUDE_DIRECTORIES>)
  if(core EQUAL 2)
    target_compile_definitions(${name} PRIVATE FS_STANDIN_IDF_MAJOR=4 FS_STANDIN_IDF_MINOR=4)
  else()
    target_compile_definitions(${name} PRIVATE FS_STANDIN_IDF_MAJOR=5 FS_STANDIN_IDF_MINOR=5
      [[FLOAT_AP_SSID="FloatCheck"]] [[FLOAT_AP_PASSWORD="check-only-not-a-secret"]])
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX "core${core}." DISCOVERY_TIMEOUT 30)
endforeach()
