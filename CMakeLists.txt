# Host build: the portable firmware core, its GoogleTest suite (ctest), float-sim, and a compile
# check of the ESP32 adapters against API-faithful stand-in headers. Board builds are PlatformIO's
# (platformio.ini).
cmake_minimum_required(VERSION 3.20)
project(float_station CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra)
option(FLOAT_WERROR "Treat warnings as errors" ON)
if(FLOAT_WERROR)
  add_compile_options(-Werror)
endif()

enable_testing()

add_subdirectory(firmware/lib)        # float_core: protocol, bridge, float_app, control, mission_log
add_subdirectory(firmware/sim)        # float-sim (build/float-sim)
add_subdirectory(firmware/test)       # GoogleTest suites under ctest
add_subdirectory(firmware/fuzz)       # libFuzzer targets (clang, ASan+UBSan) + short seeded ctest runs; -DFLOAT_FUZZ=OFF skips
add_subdirectory(firmware/esp32check) # ESP32 adapters and mains compiled against stand-in headers
add_subdirectory(bench/control)      # control_bench: Monte-Carlo of the depth controllers (make bench-control)
add_subdirectory(bench/hil)          # hil_bench: HIL tick cost and memory (make bench-hil)
add_subdirectory(bench/fit)          # fit_population: hidden floats for make bench-fit
