# fuzz/ - libFuzzer targets, one per reader of outside input (docs/testing.md).
# Configured with PLUMB_BUILD_FUZZERS (Clang, libFuzzer: cmake/sanitizers.cmake),
# which builds everything with AddressSanitizer and UBSan. The library and the
# commands get libFuzzer's coverage instrumentation here, so that the fuzzers
# see which branches of plumb an input reaches.
foreach(t plumb_core plumb_io plumb_sim plumb_report plumb_cli_commands)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# Each fuzzer is a ctest entry (label fuzz) that runs it for
# PLUMB_FUZZ_SECONDS from its seed corpus, fuzz/corpus/NAME/ (read only: new
# inputs go to a scratch corpus in the build directory, emptied at each run).
# Any crash, sanitizer report, leak, uncaught exception, input slower than
# -timeout or memory above -rss_limit_mb fails it; libFuzzer writes the input
# as crash-* / leak-* / timeout-* / oom-* in fuzz/artifacts/ of the build.
set(PLUMB_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzzer runs in ctest (label fuzz)")
set(PLUMB_FUZZ_RSS_MB 2048 CACHE STRING "libFuzzer -rss_limit_mb for the fuzzers")

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_options.txt "")
# plumb_fuzzer(NAME MAX_LEN [LIBRARIES...]): fuzz/NAME.cpp, its corpus
# fuzz/corpus/NAME/ and, if present, its dictionary fuzz/NAME.dict.
function(plumb_fuzzer name max_len)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE plumb::plumb plumb_private_headers ${ARGN})
  set(options -max_len=${max_len} -timeout=10 -rss_limit_mb=${PLUMB_FUZZ_RSS_MB} -print_final_stats=1)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    list(APPEND options -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  list(JOIN options " " options_text)
  file(APPEND ${CMAKE_CURRENT_BINARY_DIR}/fuzz_options.txt "${name}:OPTIONS=${options_text}\n")  # fuzz/run_all.sh
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name} -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts
      -DSECONDS=${PLUMB_FUZZ_SECONDS} "-DOPTIONS=${options}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(${name} PROPERTIES LABELS fuzz COST 20 TIMEOUT 600)
endfunction()

# -max_len: the largest input a fuzzer makes, in bytes (libFuzzer cuts longer
# seeds to it: each is at least its largest seed).
plumb_fuzzer(fuzz_csv 4096)
plumb_fuzzer(fuzz_las 8192)
plumb_fuzzer(fuzz_table_json 8192)
plumb_fuzzer(fuzz_noise_json 10240)
plumb_fuzzer(fuzz_sensor_json 4096)
plumb_fuzzer(fuzz_base_shots 4096)
plumb_fuzzer(fuzz_base_json 8192)
plumb_fuzzer(fuzz_cli_options 1024 plumb_cli_commands)
