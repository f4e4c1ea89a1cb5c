# One layering probe (firmware/test/layering/CMakeLists.txt): compile SOURCE with exactly the include
# path of one core library and expect EXPECT (pass, or fail because MISSING is not on that path).
#   cmake -DCXX=<compiler> -DINCLUDES=<dir|dir|...> -DSOURCE=<file> -DEXPECT=pass|fail [-DMISSING=<header>]
#         -P check_include.cmake
string(REPLACE "|" ";" dirs "${INCLUDES}")
set(flags)
foreach(d IN LISTS dirs)
  list(APPEND flags "-I${d}")
endforeach()
execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only ${flags} ${SOURCE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(EXPECT STREQUAL "pass")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${SOURCE} should compile with this library's include path:\n${err}")
  endif()
  return()
endif()
if(rc EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled: ${MISSING} is reachable from a library that must not see it")
endif()
string(FIND "${err}" "${MISSING}" at)
if(at EQUAL -1 OR NOT err MATCHES "No such file|file not found")
  message(FATAL_ERROR "${SOURCE} failed, but not because ${MISSING} is out of reach:\n${err}")
endif()
message(STATUS "refused as it must: ${MISSING}")
