include(GoogleTest)

# The helpers the tests share, compiled once: cli_runner (runs the built
# plumb tool, temporary directories, CSV read-back) and browser_check
# (headless Chromium). Every test executable links it.
add_library(plumb_test_support STATIC cli_runner.cpp browser_check.cpp)
# The tests' own code is compiled with -Og, after the build type's -O3: it is
# assertions and set-up, not the code under test (the library and the tool,
# which keep the build type's flags), and optimizing it took two thirds of the
# suite's build CPU time (test_formats.cpp: 22.4 s at -O3, 9.7 s at -Og).
set(plumb_test_optimization $<$<CXX_COMPILER_ID:GNU,Clang>:-Og>)
target_compile_options(plumb_test_support PRIVATE ${plumb_test_optimization})
target_link_libraries(plumb_test_support PUBLIC plumb::plumb plumb_private_headers PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(plumb_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(plumb_test_support PRIVATE PLUMB_EXE="$<TARGET_FILE:plumb_cli>")
add_dependencies(plumb_test_support plumb_cli)  # run_plumb runs it

# One GoogleTest executable per concept.
#   plumb_test(NAME SOURCES... [SUITES SUITE...]): each test case is its own
#     ctest entry, except the test cases of each SUITE, which run together as
#     one ctest entry named SUITE: for suites whose shared fixture (e.g. a
#     pipeline of plumb runs in SetUpTestSuite) is expensive, so that it runs
#     once rather than once per test case (each ctest entry is a process).
#   plumb_suite_test(NAME SOURCES...): the whole executable is one ctest entry.
function(plumb_test_executable name)
  foreach(helper cli_runner.cpp browser_check.cpp)
    if(helper IN_LIST ARGN)
      message(FATAL_ERROR "tests/CMakeLists.txt: ${name} lists ${helper}; it is in plumb_test_support, "
                          "which every test executable links: leave it out")
    endif()
  endforeach()
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${plumb_test_optimization})
  target_link_libraries(${name} PRIVATE plumb_test_support plumb::plumb GTest::gtest_main Eigen3::Eigen
                                        Boost::headers fmt::fmt nlohmann_json::nlohmann_json)
endfunction()
function(plumb_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SUITES")
  plumb_test_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  set(shared "")
  foreach(suite IN LISTS arg_SUITES)
    add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${suite} PROPERTIES COST 10)  # long: started first by ctest -j
    list(APPEND shared "${suite}.*")
  endforeach()
  if(shared)
    list(JOIN shared ":" shared)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${shared}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
function(plumb_suite_test name)
  plumb_test_executable(${name} ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES COST 10)
endfunction()

plumb_test(test_angles test_angles.cpp)
plumb_test(test_noise test_noise.cpp)
plumb_test(test_median test_median.cpp)
plumb_test(test_noise_model test_noise_model.cpp)
plumb_test(test_monte_carlo_paths test_monte_carlo_paths.cpp)
plumb_test(test_cli_noise test_cli_noise.cpp SUITES CliNoiseOnSimulatedRecord)
plumb_test(test_simulate test_simulate.cpp)
plumb_test(test_cli_simulate test_cli_simulate.cpp)
plumb_test(test_csv test_csv.cpp)
plumb_test(test_block_stream test_block_stream.cpp)
plumb_test(test_cli_angles test_cli_angles.cpp)
# The column table against docs/formats.md, the writers and the help.
plumb_test(test_log_columns test_log_columns.cpp)
target_compile_definitions(test_log_columns PRIVATE PLUMB_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
plumb_test(test_calibration_table test_calibration_table.cpp)
plumb_test(test_formats test_formats.cpp)
plumb_test(test_table_integrity test_table_integrity.cpp)
plumb_test(test_qc_flags test_qc_flags.cpp)
plumb_test(test_limit_verdicts test_limit_verdicts.cpp)
plumb_test(test_certificate test_certificate.cpp SUITES CertificateOfAStand)
plumb_test(test_process test_process.cpp)
plumb_test(test_correction test_correction.cpp)
plumb_suite_test(test_method_end_to_end test_method_end_to_end.cpp)
plumb_suite_test(test_demo test_demo.cpp)
plumb_test(test_report test_report.cpp SUITES RenderedReport CalibrationReportOfAStand)
plumb_test(test_report_browser test_report_browser.cpp)
target_compile_definitions(test_report_browser PRIVATE PLUMB_REPORT_ARTIFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/report_artifacts")
plumb_test(test_hermite test_hermite.cpp)
plumb_test(test_triangulation test_triangulation.cpp)
plumb_test(test_spline_surface test_spline_surface.cpp)
plumb_test(test_interpolators test_interpolators.cpp)
plumb_test(test_linear_surface test_linear_surface.cpp)
plumb_test(test_residual_model test_residual_model.cpp SUITES ResidualModelCoverage)
plumb_test(test_cross_validation test_cross_validation.cpp)
# The accuracy claims of docs/accuracy.md on the study's sensors (examples/sensors/).
plumb_test(test_accuracy test_accuracy.cpp SUITES AccuracyStudy)
target_compile_definitions(test_accuracy PRIVATE PLUMB_EXAMPLE_SENSORS="${PROJECT_SOURCE_DIR}/examples/sensors")
plumb_test(test_uncertainty test_uncertainty.cpp)
target_compile_definitions(test_uncertainty PRIVATE PLUMB_EXAMPLE_SENSORS="${PROJECT_SOURCE_DIR}/examples/sensors")

# The firmware corrector against the library (firmware/, docs/firmware.md).
# The table header it embeds is made at build time by the plumb CLI, as a
# user makes it; the sensor id has quotes, a comment end and '?' to test the
# escaping. firmware_header_table.c compiles the header as C99 -pedantic.
set(fw_table_dir ${CMAKE_CURRENT_BINARY_DIR}/firmware_table)
# plumb_outside.h: a sensor with a transverse nonlinearity the model lacks
# (examples/sensors/outside_model.json, seed 3), whose table has the axial
# tilt mu fitted and the residual's gate open in four rows: the model
# method's every part at work (exported with the default columns: 720, as
# the gate is open).
add_custom_command(OUTPUT ${fw_table_dir}/plumb_table.h ${fw_table_dir}/plumb_model.h ${fw_table_dir}/table.json
  ${fw_table_dir}/plumb_outside.h ${fw_table_dir}/table_outside.json
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fw_table_dir}
  COMMAND plumb_cli simulate stand --seed 11 -o ${fw_table_dir}/stand.csv
  COMMAND plumb_cli calibrate ${fw_table_dir}/stand.csv -o ${fw_table_dir}/table.json
    --sensor-id "fw \"test\" */ 1??=" --sigma 1.274e-4,1.223e-4,1.211e-4 --inc-accuracy 0.15
  COMMAND plumb_cli export ${fw_table_dir}/table.json --format c-header --grid-method spline
    -o ${fw_table_dir}/plumb_table.h
  COMMAND plumb_cli export ${fw_table_dir}/table.json --format c-header --grid-method model --prefix plumb_model
    -o ${fw_table_dir}/plumb_model.h
  COMMAND plumb_cli simulate stand --sensor ${PROJECT_SOURCE_DIR}/examples/sensors/outside_model.json --seed 3
    -o ${fw_table_dir}/stand_outside.csv
  COMMAND plumb_cli calibrate ${fw_table_dir}/stand_outside.csv -o ${fw_table_dir}/table_outside.json
    --sensor-id outside --sigma 1.274e-4,1.223e-4,1.211e-4 --inc-accuracy 0.15
  COMMAND plumb_cli export ${fw_table_dir}/table_outside.json --format c-header --grid-method model
    --prefix plumb_outside -o ${fw_table_dir}/plumb_outside.h
  DEPENDS plumb_cli ${PROJECT_SOURCE_DIR}/examples/sensors/outside_model.json
  COMMENT "plumb simulate stand | calibrate | export --format c-header -> ${fw_table_dir}/plumb_table.h"
  VERBATIM)
# One target drives the command; everything that reads its files depends on
# that target, so that a parallel build runs the command once (two targets
# that each list the files would each run it, at the same time).
add_custom_target(firmware_table_files DEPENDS ${fw_table_dir}/plumb_table.h ${fw_table_dir}/plumb_model.h
  ${fw_table_dir}/plumb_outside.h ${fw_table_dir}/table.json ${fw_table_dir}/table_outside.json)
add_library(firmware_header_table STATIC firmware_header_table.c)
add_dependencies(firmware_header_table firmware_table_files)
set_target_properties(firmware_header_table PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(firmware_header_table PRIVATE ${fw_table_dir})
target_compile_options(firmware_header_table PRIVATE $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Werror -pedantic>)
target_link_libraries(firmware_header_table PUBLIC plumb::plumb_fw)
# FirmwareOnStandTables builds three stand tables with the CLI in its fixture.
plumb_test(test_firmware test_firmware.cpp SUITES FirmwareOnStandTables)
target_link_libraries(test_firmware PRIVATE firmware_header_table plumb::plumb_fw)
target_compile_definitions(test_firmware PRIVATE PLUMB_FW_TABLE_JSON="${fw_table_dir}/table.json"
  PLUMB_FW_OUTSIDE_TABLE_JSON="${fw_table_dir}/table_outside.json")

# The corrector on an emulated Cortex-M4F (QEMU's mps2-an386): a bare-metal
# image (firmware/qemu/: vector table, start-up, linker script, semihosting
# output) with the exported header; test_firmware_qemu runs it and compares
# every result with the library and the host build. A second image, run
# with QEMU's instruction trace, gives the instructions per frame.
if(PLUMB_BUILD_FIRMWARE_CROSS)
  find_program(PLUMB_QEMU_ARM qemu-system-arm)
  if(NOT PLUMB_QEMU_ARM OR NOT EXISTS "${PLUMB_QEMU_ARM}")
    message(FATAL_ERROR "PLUMB_BUILD_FIRMWARE_CROSS runs the corrector on an emulated Cortex-M4 and needs "
                        "qemu-system-arm, which was not found: install Debian's qemu-system-arm "
                        "(scripts/setup.sh --tests installs it)")
  endif()
  set(qemu_dir ${CMAKE_CURRENT_BINARY_DIR}/firmware_qemu)
  set(qemu_src ${PROJECT_SOURCE_DIR}/firmware/qemu)
  set(qemu_compile ${PLUMB_ARM_GCC} ${PLUMB_FW_ARM_FLAGS} -std=c99 -Wall -Wextra -Werror)
  set(qemu_link ${PLUMB_ARM_GCC} ${PLUMB_FW_ARM_FLAGS} -nostartfiles -Wl,--gc-sections -T ${qemu_src}/mps2_an386.ld)
  add_custom_command(OUTPUT ${qemu_dir}/image.elf ${qemu_dir}/timing.elf
    COMMAND ${CMAKE_COMMAND} -E make_directory ${qemu_dir}
    COMMAND ${PLUMB_ARM_GCC} ${PLUMB_FW_ARM_C_FLAGS} ${PLUMB_FW_ARM_FLAGS} -c ${PROJECT_SOURCE_DIR}/firmware/plumb_fw.c
      -o ${qemu_dir}/plumb_fw.o
    COMMAND ${qemu_compile} -I${qemu_src} -c ${qemu_src}/startup.c -o ${qemu_dir}/startup.o
    COMMAND ${qemu_compile} -I${PROJECT_SOURCE_DIR}/firmware -I${fw_table_dir} -c ${qemu_src}/harness.c
      -o ${qemu_dir}/harness.o
    COMMAND ${qemu_compile} -DPLUMB_FW_HARNESS_TIMING -I${PROJECT_SOURCE_DIR}/firmware -I${fw_table_dir}
      -c ${qemu_src}/harness.c -o ${qemu_dir}/harness_timing.o
    COMMAND ${qemu_link} ${qemu_dir}/startup.o ${qemu_dir}/harness.o ${qemu_dir}/plumb_fw.o -lm -lc
      -o ${qemu_dir}/image.elf
    COMMAND ${qemu_link} ${qemu_dir}/startup.o ${qemu_dir}/harness_timing.o ${qemu_dir}/plumb_fw.o -lm -lc
      -o ${qemu_dir}/timing.elf
    DEPENDS ${qemu_src}/startup.c ${qemu_src}/harness.c ${fw_table_dir}/plumb_model.h ${fw_table_dir}/plumb_outside.h
      ${qemu_src}/harness.h ${qemu_src}/mps2_an386.ld
      ${PROJECT_SOURCE_DIR}/firmware/plumb_fw.c ${PROJECT_SOURCE_DIR}/firmware/plumb_fw.h ${fw_table_dir}/plumb_table.h
    COMMENT "Cortex-M4F: the on-target test images for QEMU mps2-an386"
    VERBATIM)
  add_custom_target(firmware_qemu_images ALL DEPENDS ${qemu_dir}/image.elf ${qemu_dir}/timing.elf)
  add_dependencies(firmware_qemu_images firmware_table_files)
  plumb_test(test_firmware_qemu test_firmware_qemu.cpp SUITES FirmwareOnQemu)
  add_dependencies(test_firmware_qemu firmware_qemu_images)
  target_link_libraries(test_firmware_qemu PRIVATE firmware_header_table plumb::plumb_fw)
  target_compile_definitions(test_firmware_qemu PRIVATE PLUMB_FW_TABLE_JSON="${fw_table_dir}/table.json"
    PLUMB_FW_OUTSIDE_TABLE_JSON="${fw_table_dir}/table_outside.json"
    PLUMB_QEMU_ARM="${PLUMB_QEMU_ARM}" PLUMB_QEMU_IMAGE="${qemu_dir}/image.elf"
    PLUMB_QEMU_TIMING_IMAGE="${qemu_dir}/timing.elf" PLUMB_ARM_NM="${PLUMB_ARM_NM}")
endif()

# The installed package is consumable with find_package(plumb), without
# Eigen, Boost or nlohmann-json (tests/install/run_install_test.cmake).
if(PLUMB_INSTALL)
  add_test(NAME install_find_package
    COMMAND ${CMAKE_COMMAND}
      -DPLUMB_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DPLUMB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
      -DGENERATOR=${CMAKE_GENERATOR}
      -DEXPECT_CLI=${PLUMB_BUILD_APPS}
      -DPYTHON=$<$<BOOL:${PLUMB_BUILD_PYTHON}>:${Python_EXECUTABLE}>
      -DPYTHON_INSTALL_DIR=${PLUMB_PYTHON_INSTALL_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
  set_tests_properties(install_find_package PROPERTIES COST 10)
endif()

# Every combination of the build options configures (tests/configure/):
# configure only, each into a scratch directory, with this build's generator.
# The demo's configure (defaults) and a build with everything off must not
# look for GoogleTest or Google Benchmark; an asked-for part whose dependency
# is missing must stop the configure and name the Debian package.
set(plumb_options PLUMB_BUILD_APPS PLUMB_BUILD_TESTS PLUMB_BUILD_BENCHMARKS PLUMB_BUILD_FIRMWARE
                  PLUMB_BUILD_FIRMWARE_CROSS PLUMB_BUILD_PYTHON PLUMB_BUILD_EXAMPLES PLUMB_INSTALL)
set(no_test_packages -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON)
# plumb_configure_test(NAME [SUBPROJECT] [EXPECT_ERROR REGEX] CMAKE_ARGS...):
# SUBPROJECT configures a parent project that adds plumb with add_subdirectory.
function(plumb_configure_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "SUBPROJECT" "EXPECT_ERROR" "")
  add_test(NAME configure_${name}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/configure/${name}
      -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER}
      "-DPREFIX_PATH=${CMAKE_PREFIX_PATH}" -DSUBPROJECT=${arg_SUBPROJECT} "-DEXPECT_ERROR=${arg_EXPECT_ERROR}"
      "-DARGS=${arg_UNPARSED_ARGUMENTS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/configure/run_configure.cmake)
  set_tests_properties(configure_${name} PROPERTIES LABELS configure)
endfunction()
set(all_off "")
set(all_on "")
foreach(option IN LISTS plumb_options)
  list(APPEND all_off -D${option}=OFF)
  if(option STREQUAL "PLUMB_BUILD_FIRMWARE_CROSS")
    list(APPEND all_on -D${option}=${PLUMB_BUILD_FIRMWARE_CROSS})  # only when this build has the cross compiler
  else()
    list(APPEND all_on -D${option}=ON)
  endif()
endforeach()
plumb_configure_test(demo_defaults ${no_test_packages})
plumb_configure_test(all_off ${all_off} ${no_test_packages})
foreach(option IN LISTS plumb_options)
  if(option STREQUAL "PLUMB_BUILD_FIRMWARE_CROSS" AND NOT PLUMB_BUILD_FIRMWARE_CROSS)
    continue()
  endif()
  string(REPLACE "PLUMB_BUILD_" "" short ${option})
  string(REPLACE "PLUMB_" "" short ${short})
  string(TOLOWER ${short} short)
  plumb_configure_test(only_${short} ${all_off} -D${option}=ON)
endforeach()
plumb_configure_test(all_on ${all_on})
plumb_configure_test(subproject SUBPROJECT ${no_test_packages})
plumb_configure_test(tests_without_gtest EXPECT_ERROR "PLUMB_BUILD_TESTS needs GTest.*libgtest-dev"
                     -DPLUMB_BUILD_TESTS=ON -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # the fuzzers need Clang (cmake/sanitizers.cmake)
  plumb_configure_test(fuzzers_without_clang EXPECT_ERROR "PLUMB_BUILD_FUZZERS needs Clang with libFuzzer.*libclang-rt-14-dev"
                       -DPLUMB_BUILD_FUZZERS=ON)
endif()
plumb_configure_test(python_without_pybind11 EXPECT_ERROR "PLUMB_BUILD_PYTHON needs pybind11.*pybind11-dev"
                     -DPLUMB_BUILD_PYTHON=ON -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON)
plumb_configure_test(cross_without_compiler EXPECT_ERROR "PLUMB_BUILD_FIRMWARE_CROSS needs arm-none-eabi-gcc.*gcc-arm-none-eabi"
                     -DPLUMB_BUILD_FIRMWARE_CROSS=ON -DPLUMB_ARM_GCC=/nonexistent/arm-none-eabi-gcc)
if(PLUMB_BUILD_FIRMWARE_CROSS)  # the cross compiler is there; QEMU is not
  plumb_configure_test(cross_without_qemu EXPECT_ERROR "needs qemu-system-arm.*Debian's qemu-system-arm"
                       -DPLUMB_BUILD_TESTS=ON -DPLUMB_BUILD_FIRMWARE_CROSS=ON -DPLUMB_QEMU_ARM=/nonexistent/qemu-system-arm)
endif()
plumb_test(test_evaluation test_evaluation.cpp)
# The WMM2025 field against the model's official test values (tests/data/wmm).
plumb_test(test_geomagnetic test_geomagnetic.cpp)
target_compile_definitions(test_geomagnetic PRIVATE PLUMB_WMM_TEST_VALUES="${CMAKE_CURRENT_SOURCE_DIR}/data/wmm/values.csv")
# The well's site in angles and correct: true azimuths, QC from the field.
plumb_test(test_true_north test_true_north.cpp)
# Minimum curvature against the ISCWSA wells (tests/data/survey) and closed forms.
plumb_test(test_survey test_survey.cpp)
target_compile_definitions(test_survey PRIVATE PLUMB_SURVEY_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/survey")
# The LAS reader and writer over real LAS files: tests/data/las (lasio's test
# files, MIT, copied unchanged; tests/data/las/README.md).
set(plumb_las_corpus "${CMAKE_CURRENT_SOURCE_DIR}/data/las")
plumb_test(test_las test_las.cpp)
target_compile_definitions(test_las PRIVATE PLUMB_LAS_CORPUS="${plumb_las_corpus}")
plumb_test(test_smoothing test_smoothing.cpp)
plumb_test(test_well_log test_well_log.cpp)
plumb_test(test_cli_las test_cli_las.cpp SUITES CliLas)
plumb_test(test_las_numbers test_las_numbers.cpp)
plumb_test(test_cli_las_hostile test_cli_las_hostile.cpp)
plumb_test(test_cli_guards test_cli_guards.cpp)
target_compile_definitions(test_cli_guards PRIVATE PLUMB_EXE="$<TARGET_FILE:plumb_cli>")  # run under ulimit
plumb_test(test_cli_outputs test_cli_outputs.cpp)
# the exported C header includes firmware/plumb_fw.h
target_compile_definitions(test_cli_outputs PRIVATE PLUMB_FIRMWARE_DIR="${PROJECT_SOURCE_DIR}/firmware")
plumb_test(test_las_stream test_las_stream.cpp)
plumb_test(test_cli_live test_cli_live.cpp SUITES CliLive)
plumb_test(test_cli_las_spool test_cli_las_spool.cpp)
# plumb correct --method linear against the NumPy script of the speed comparison
# (bench/numpy_correct.py), run by a python3 that imports NumPy: the cache
# variable PLUMB_PYTHON_NUMPY, else the first of python3 on PATH, /usr/bin/python3,
# /usr/local/bin/python3 that does; none is a configure error naming the package
# (nothing is skipped silently).
set(PLUMB_PYTHON_NUMPY "" CACHE FILEPATH "python3 with NumPy for test_numpy_reference (empty: search)")
set(plumb_python_numpy "${PLUMB_PYTHON_NUMPY}")
if(NOT plumb_python_numpy)
  find_program(plumb_python3_on_path python3)
  foreach(candidate ${plumb_python3_on_path} /usr/bin/python3 /usr/local/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE plumb_numpy_rc OUTPUT_QUIET ERROR_QUIET)
      if(plumb_numpy_rc EQUAL 0)
        set(plumb_python_numpy "${candidate}")
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT plumb_python_numpy)
  message(FATAL_ERROR "PLUMB_BUILD_TESTS needs a python3 with NumPy for test_numpy_reference, which was not found: "
                      "install Debian's python3-numpy (scripts/setup.sh --tests installs it), or set PLUMB_PYTHON_NUMPY")
endif()
plumb_test(test_numpy_reference test_numpy_reference.cpp SUITES NumpyReference)
target_compile_definitions(test_numpy_reference PRIVATE PLUMB_PYTHON_NUMPY="${plumb_python_numpy}"
                                                        PLUMB_NUMPY_CORRECT="${PROJECT_SOURCE_DIR}/bench/numpy_correct.py")
plumb_test(test_frame_block test_frame_block.cpp)
# The LAS block path against the frame path, byte for byte (the corpus and made logs).
plumb_test(test_las_blocks test_las_blocks.cpp)
target_compile_definitions(test_las_blocks PRIVATE PLUMB_LAS_CORPUS="${plumb_las_corpus}")
# plumb angles / correct, CSV to CSV on several threads (the block path):
# four suites on one fixture (a table, 100,000 survey rows), side by side with ctest -j.
plumb_test(test_cli_parallel test_cli_parallel.cpp SUITES CliParallelBytes CliParallelAwkward CliParallelDigits
           CliParallelErrors)
target_compile_definitions(test_cli_parallel PRIVATE PLUMB_EXE="$<TARGET_FILE:plumb_cli>")
# The four libraries' layering (core <- io <- sim <- report, no include cycle
# between concepts), checked from the sources' #include lines, and the
# checker's own cases: a deliberate violation of each rule it must catch.
add_test(NAME layering COMMAND ${plumb_python_numpy} ${CMAKE_CURRENT_SOURCE_DIR}/layering/test_layers.py
                               ${PROJECT_SOURCE_DIR})
# The base calibration: its fit against a forward model, and on real
# instruments (tests/data/real: a DistoX with PocketTopo's result, six SAP6
# with mag_cal's; README.md there) through the command line.
plumb_test(test_base_fit test_base_fit.cpp)
plumb_test(test_base_real test_base_real.cpp)
target_compile_definitions(test_base_real PRIVATE PLUMB_REAL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/real")
# The whole chain on the virtual tool: tumble, plumb base, the stand on the
# base-calibrated readings, check positions to 89 deg.
plumb_test(test_base_chain test_base_chain.cpp)
target_compile_definitions(test_base_chain PRIVATE PLUMB_SENSORS_DIR="${PROJECT_SOURCE_DIR}/examples/sensors")

# The Python module (python/, docs/python.md): its pytest suite against the
# built plumb tool (tests/python/test_module.py: the columns of plumb angles and
# plumb correct --digits 12, the messages, the flags, no copy, the GIL), and
# the module against the library in one process, bit for bit, through an
# embedded interpreter (test_python_module.cpp).
if(PLUMB_BUILD_PYTHON)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE plumb_pytest_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT plumb_pytest_rc EQUAL 0)
    message(FATAL_ERROR "PLUMB_BUILD_PYTHON with PLUMB_BUILD_TESTS needs pytest for ${Python_EXECUTABLE}, which was not "
                        "found: install Debian's python3-pytest (scripts/setup.sh --tests installs it)")
  endif()
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python_tmp
            ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES COST 10
    ENVIRONMENT "PYTHONPATH=${PLUMB_PYTHON_MODULE_DIR};PLUMB_EXE=$<TARGET_FILE:plumb_cli>")
  plumb_test(test_python_module test_python_module.cpp SUITES PythonModule)
  target_link_libraries(test_python_module PRIVATE pybind11::embed)
  target_compile_definitions(test_python_module PRIVATE PLUMB_PYTHON_MODULE_DIR="${PLUMB_PYTHON_MODULE_DIR}"
                                                       PLUMB_REAL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/real")
  add_dependencies(test_python_module plumb_python)
endif()
