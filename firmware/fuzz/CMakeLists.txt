# libFuzzer targets (ASan + UBSan) for the bad-input paths: ESPB's USB line parser, the ESP-NOW
# frame decoders and ESPA's validation, ESPB's and ESPA's apps on the test doubles, and the mission
# log's CSV replay.
#
# Two ways in:
# - from the top-level build (`add_subdirectory(firmware/fuzz)`): whatever the main compiler is,
#   this file builds itself again as a separate project with clang++ (ExternalProject, in
#   build/fuzz) and registers a short seeded run of every target with ctest. Without a clang++ that
#   links -fsanitize=fuzzer, one ctest entry is reported as skipped with the packages to install.
# - standalone: cmake -S firmware/fuzz -B /tmp/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.20)

set(FUZZ_TARGETS command_line frames bridge float_app mission_log)
# Executions of the short seeded ctest run (a few seconds each under ASan; `make fuzz` runs >= 1e6).
set(FUZZ_CI_RUNS_command_line 40000)
set(FUZZ_CI_RUNS_frames 200000)
set(FUZZ_CI_RUNS_bridge 10000)
set(FUZZ_CI_RUNS_float_app 1500)
set(FUZZ_CI_RUNS_mission_log 60000)
# Defects found by these targets and reported to their owners (firmware/fuzz/crashes/<target>-<name>,
# /tmp/fs-status/fuzz.md). While a name is listed, the seeded runs tolerate that one invariant (so
# they keep exploring) and its reproducer is an expected failure. Once the owner's fix lands the
# reproducer's test fails as "unexpectedly passed": remove the name here and it stays as a
# regression test.
# All nine found so far are fixed (fixer helper, 2026-12-13): their reproducers are regression tests.
set(FUZZ_TOLERATE_LIST)

if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  # ---- included from the top-level project -------------------------------------------------------
  option(FLOAT_FUZZ "Build the libFuzzer targets with clang and run them briefly under ctest" ON)
  if(NOT FLOAT_FUZZ)
    return()
  endif()
  set(FUZZ_HINT "install the Debian packages clang and libclang-rt-dev (apt-get install clang libclang-rt-dev)")
  find_program(FUZZ_CLANGXX NAMES clang++ clang++-19 clang++-18 clang++-17 clang++-16 clang++-15 clang++-14)
  set(FUZZ_OK FALSE)
  if(FUZZ_CLANGXX)
    # Does it link a fuzzer with both sanitizers (the runtime is a separate Debian package)?
    set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
    file(WRITE ${probe_dir}/probe.cpp
         "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
    execute_process(COMMAND ${FUZZ_CLANGXX} -fsanitize=fuzzer,address,undefined ${probe_dir}/probe.cpp -o
                            ${probe_dir}/probe RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
    if(probe_rc EQUAL 0)
      set(FUZZ_OK TRUE)
    endif()
  endif()
  if(NOT FUZZ_OK)
    message(STATUS "fuzz: no clang++ that links -fsanitize=fuzzer,address,undefined; ${FUZZ_HINT}")
    add_test(NAME fuzz.unavailable
             COMMAND sh -c "echo 'fuzz targets not built: ${FUZZ_HINT}'; exit 77")
    set_tests_properties(fuzz.unavailable PROPERTIES SKIP_RETURN_CODE 77)
    return()
  endif()
  message(STATUS "fuzz: libFuzzer targets with ${FUZZ_CLANGXX} in ${CMAKE_BINARY_DIR}/fuzz")

  string(REPLACE ";" "," FUZZ_TOLERATE "${FUZZ_TOLERATE_LIST}")
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz-tolerate.txt "${FUZZ_TOLERATE}\n")  # read by run_fuzz.sh
  include(ExternalProject)
  set(FUZZ_BIN ${CMAKE_BINARY_DIR}/fuzz)
  ExternalProject_Add(float_fuzz
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
    BINARY_DIR ${FUZZ_BIN}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${FUZZ_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
               -DFLOAT_WERROR=${FLOAT_WERROR}
    BUILD_ALWAYS ON  # the sources live in the main tree: let the inner build decide what is stale
    INSTALL_COMMAND ""
    USES_TERMINAL_BUILD ON)

  foreach(t ${FUZZ_TARGETS})
    set(work ${FUZZ_BIN}/work/${t})
    # New inputs go to the scratch dir (first), the checked-in seeds (second) are only read.
    # Deterministic: a fixed seed from an emptied scratch dir plus the seeds.
    add_test(NAME fuzz.${t}
             COMMAND sh -c "rm -rf \"$0\" && mkdir -p \"$0\" && exec \"$@\" \"$0\" ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}"
                     ${work} ${FUZZ_BIN}/fuzz_${t} -seed=1 -runs=${FUZZ_CI_RUNS_${t}} -max_len=512 -timeout=10
                     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${FUZZ_BIN}/work/${t}-)
    set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 120
                         ENVIRONMENT "FS_FUZZ_TOLERATE=${FUZZ_TOLERATE};UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
  endforeach()
  # Every reproducer in crashes/ is replayed on its own: red until the owner's fix lands.
  file(GLOB crash_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/crashes/*)
  foreach(f ${crash_files})
    get_filename_component(name ${f} NAME)
    string(REGEX MATCH "^[a-z_]+" t ${name})
    string(REGEX REPLACE "^${t}-" "" defect ${name})
    string(REGEX REPLACE "[.].*$" "" defect ${defect})  # <target>-<defect>.<variant>
    # Every other open defect is tolerated, so the reproducer fails on its own invariant only.
    set(others ${FUZZ_TOLERATE_LIST})
    list(REMOVE_ITEM others ${defect})
    string(REPLACE ";" "," others "${others}")
    add_test(NAME fuzz.crash.${name} COMMAND ${FUZZ_BIN}/fuzz_${t} ${f})
    set_tests_properties(fuzz.crash.${name} PROPERTIES LABELS fuzz
                         ENVIRONMENT "FS_FUZZ_TOLERATE=${others};UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
    list(FIND FUZZ_TOLERATE_LIST ${defect} open)
    if(open GREATER -1)
      # A reported, still open defect: expected to fail (turns into a failure once it is fixed, so
      # its name leaves FUZZ_TOLERATE and the reproducer becomes a regression test).
      set_tests_properties(fuzz.crash.${name} PROPERTIES WILL_FAIL TRUE)
    endif()
  endforeach()
  return()
endif()

# ---- standalone project, compiled with clang++ ------------------------------------------------------
project(float_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "firmware/fuzz needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
endif()

set(REPO ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-Wall -Wextra ${SANITIZE} -fsanitize=fuzzer-no-link)
add_link_options(${SANITIZE})

# The same portable core, rebuilt instrumented (other helpers' code: warnings shown, not fatal here,
# since clang warns about things the main gcc build does not).
add_subdirectory(${REPO}/firmware/lib ${CMAKE_BINARY_DIR}/float_core)
add_library(fuzz_support STATIC fuzz_support.cpp ${REPO}/firmware/test/support/fakes.cpp)
target_include_directories(fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${REPO}/firmware/test)
target_link_libraries(fuzz_support PUBLIC float_core)

option(FLOAT_WERROR "Treat warnings in the fuzz targets as errors" ON)
foreach(t ${FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE fuzz_support)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  if(FLOAT_WERROR)
    target_compile_options(fuzz_${t} PRIVATE -Werror)
  endif()
endforeach()
