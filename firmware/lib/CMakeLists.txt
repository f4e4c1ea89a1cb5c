# float_core: every portable library under firmware/lib (all but the board adapters), as one static
# library. A new portable library only needs lib/<name>/include and lib/<name>/src.
file(GLOB FLOAT_CORE_DIRS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(FLOAT_CORE_SOURCES)
set(FLOAT_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../include)
foreach(dir ${FLOAT_CORE_DIRS})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} OR dir STREQUAL "esp32")
    continue()
  endif()
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/include)
    list(APPEND FLOAT_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/include)
  endif()
  file(GLOB_RECURSE dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/src/*.cpp)
  list(APPEND FLOAT_CORE_SOURCES ${dir_sources})
endforeach()

add_library(float_core STATIC ${FLOAT_CORE_SOURCES})
target_include_directories(float_core PUBLIC ${FLOAT_CORE_INCLUDES})
# The core must stay board-agnostic: fail the build if anything includes Arduino.h.
target_compile_definitions(float_core PUBLIC FLOAT_HOST_BUILD=1)
