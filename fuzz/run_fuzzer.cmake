# Runs one fuzzer for SECONDS from its seed corpus SEEDS (never written to),
# with WORK as a fresh scratch corpus and ARTIFACTS for the inputs of
# findings; OPTIONS are libFuzzer's. Fails when the fuzzer does (a finding)
# or when a seed is missing. Called by the ctest entries of fuzz/CMakeLists.txt.
cmake_minimum_required(VERSION 3.25)
file(GLOB seeds ${SEEDS}/*)
if(NOT seeds)
  message(FATAL_ERROR "run_fuzzer.cmake: no seed corpus in ${SEEDS}")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK} ${ARTIFACTS})
get_filename_component(name ${FUZZER} NAME)
execute_process(COMMAND ${FUZZER} ${OPTIONS} -max_total_time=${SECONDS} -artifact_prefix=${ARTIFACTS}/${name}-
                        ${WORK} ${SEEDS}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${name} failed (${rc}): the input is in ${ARTIFACTS}/${name}-*; "
                      "reproduce with ${FUZZER} ${ARTIFACTS}/${name}-<file>")
endif()
