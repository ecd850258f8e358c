# The commands (everything but main.cpp) are a library of their own, which the
# plumb tool and the option-parsing fuzzer (fuzz/fuzz_cli_options.cpp) link.
add_library(plumb_cli_commands STATIC
  plumb/commands.cpp
  plumb/cli_options.cpp
  plumb/cmd_angles.cpp
  plumb/cmd_base.cpp
  plumb/cmd_calibrate.cpp
  plumb/cmd_correct.cpp
  plumb/cmd_demo.cpp
  plumb/cmd_evaluate.cpp
  plumb/cmd_export.cpp
  plumb/cmd_field.cpp
  plumb/cmd_limits.cpp
  plumb/cmd_report.cpp
  plumb/cmd_model.cpp
  plumb/cmd_noise.cpp
  plumb/cmd_simulate.cpp
  plumb/cmd_survey.cpp
  plumb/parameter_flags.cpp
  plumb/log_io.cpp
  plumb/site_flags.cpp
)
add_executable(plumb_cli plumb/main.cpp)
set_target_properties(plumb_cli PROPERTIES OUTPUT_NAME plumb RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Every command includes CLI11, which is header-only: compiled one source at a
# time, each source optimizes its own copy of CLI11's App and Option code. In
# batches of 8 sources the whole tool compiles in about a third of the CPU
# time. Functions and constants local to a source (anonymous namespace,
# static) must therefore have names unique across apps/.
set_target_properties(plumb_cli_commands PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
foreach(t plumb_cli_commands plumb_cli)
  target_compile_options(${t} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow>)
  # GCC 12 at -O3 reports a false -Wrestrict overlap inside std::string's
  # operator+(const char*, std::string&&) where it inlines it, as it does in the
  # combined sources (a known GCC 12 false positive): off for GCC 12 only.
  target_compile_options(${t} PRIVATE
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_GREATER_EQUAL:$<CXX_COMPILER_VERSION>,12>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
endforeach()
# cmd_export.cpp builds the firmware's tables with the host side of the
# firmware corrector (firmware/plumb_fw_build.h, in plumb_fw).
target_include_directories(plumb_cli_commands INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/plumb)
target_link_libraries(plumb_cli_commands PUBLIC plumb::plumb plumb_private_headers CLI11::CLI11 fmt::fmt PRIVATE plumb_fw nlohmann_json::nlohmann_json)
target_link_libraries(plumb_cli PRIVATE plumb_cli_commands)
