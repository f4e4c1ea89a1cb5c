# The portable firmware core: one static library per folder, each linking only the layers below it.
# A library compiles with its own headers and those of what it links, nothing else, so an include
# against the layering does not compile (firmware/test/layering proves it under ctest). The host
# build has no Arduino.h on any of these include paths: a portable library that includes a board
# header does not compile either (and `make lint` greps for it).
#
#   fw_common   firmware/include (config.h, float_common.h)        header-only
#   fw_hal      lib/hal: the hardware interfaces                    header-only
#   fw_protocol     -> fw_common
#   fw_control      -> fw_common
#   fw_mission      -> fw_common (the MATE numbers of the contract)
#   fw_mission_log  -> fw_hal, fw_common (the contract's flash columns)
#   fw_motion       -> fw_hal, fw_common
#   fw_pool_model   -> fw_common
#   fw_manual_keyboard -> fw_hal, fw_common
#   fw_bridge       -> fw_protocol, fw_hal, fw_common                ESPB
#   fw_float_app    -> fw_protocol, fw_control, fw_mission, fw_mission_log, fw_motion,
#                      fw_pool_model, fw_hal, fw_common              ESPA
# float_core: all of them, for float-sim, the test suites and the benches. The board adapters
# (lib/esp32*) are PlatformIO's and firmware/esp32check's, not a host library.

add_library(fw_common INTERFACE)
target_include_directories(fw_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
add_library(fw_hal INTERFACE)
target_include_directories(fw_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/hal/include)

set(FLOAT_CORE_LIBRARIES)
function(float_library name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/*.cpp)
  add_library(fw_${name} STATIC ${sources})
  target_include_directories(fw_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include)
  target_link_libraries(fw_${name} PUBLIC ${ARGN})
  set(FLOAT_CORE_LIBRARIES ${FLOAT_CORE_LIBRARIES} fw_${name} PARENT_SCOPE)
endfunction()

float_library(protocol fw_common)
float_library(control fw_common)
float_library(mission fw_common)
float_library(mission_log fw_hal fw_common)
float_library(motion fw_hal fw_common)
float_library(pool_model fw_common)
float_library(manual_keyboard fw_hal fw_common)
float_library(bridge fw_protocol fw_hal fw_common)
float_library(float_app fw_protocol fw_control fw_mission fw_mission_log fw_motion fw_pool_model fw_hal
              fw_common)

add_library(float_core INTERFACE)
target_link_libraries(float_core INTERFACE ${FLOAT_CORE_LIBRARIES})
# Spelled out too, for the ESP32 compile check, which takes the core's headers but none of its
# libraries ($<TARGET_PROPERTY:float_core,INTERFACE_INCLUDE_DIRECTORIES>).
set(FLOAT_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../include ${CMAKE_CURRENT_SOURCE_DIR}/hal/include)
foreach(lib ${FLOAT_CORE_LIBRARIES})
  string(REPLACE "fw_" "" dir ${lib})
  list(APPEND FLOAT_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/include)
endforeach()
target_include_directories(float_core INTERFACE ${FLOAT_CORE_INCLUDES})
