cmake_minimum_required(VERSION 3.25)
project(plumb VERSION 0.1.0 DESCRIPTION "Accurate toolface and azimuth of borehole inclinometers near vertical" LANGUAGES CXX)

# What to build besides the library. Tests, benchmarks and the Cortex-M4F
# cross-build are built only when asked for (./scripts/dev test asks for all
# three). A part that is asked for and whose dependency is missing stops the
# configure with the Debian package to install; nothing is skipped silently.
option(PLUMB_BUILD_APPS "Build and install the plumb command-line tool" ON)
option(PLUMB_BUILD_TESTS "Build the test suite (GoogleTest); it builds the plumb tool and the host firmware library it runs" OFF)
option(PLUMB_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(PLUMB_BUILD_FIRMWARE "Build the freestanding C firmware corrector for the host (plumb::plumb_fw)" OFF)
option(PLUMB_BUILD_FIRMWARE_CROSS "Cross-compile the firmware corrector for a Cortex-M4F (arm-none-eabi-gcc, newlib)" OFF)
option(PLUMB_BUILD_PYTHON "Build the Python module plumb (pybind11, NumPy; python/)" OFF)
option(PLUMB_BUILD_EXAMPLES "Build the library examples in examples/" ${PROJECT_IS_TOP_LEVEL})
option(PLUMB_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
# The sanitizer build and the fuzzers (cmake/sanitizers.cmake, docs/testing.md).
option(PLUMB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (GCC or Clang)" OFF)
option(PLUMB_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (Clang, libclang-rt-14-dev); implies PLUMB_SANITIZE" OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# plumb_find_package(NAME DEBIAN_PACKAGE NEEDED_BY [find_package arguments...]):
# find_package, or a configure error naming what needs NAME and the Debian
# package that provides it.
macro(plumb_find_package name debian_package needed_by)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    if("${needed_by}" MATCHES "^PLUMB_BUILD_(TESTS|BENCHMARKS|FIRMWARE_CROSS|PYTHON)$")
      set(plumb_setup "scripts/setup.sh --tests")
    else()
      set(plumb_setup "scripts/setup.sh")
    endif()
    message(FATAL_ERROR "${needed_by} needs ${name} ${ARGV3} or newer, which was not found: "
                        "install Debian's ${debian_package} (${plumb_setup} installs it)")
  endif()
endmacro()

set(plumb_needs_cli OFF)  # the tests run the plumb tool
if(PLUMB_BUILD_APPS OR PLUMB_BUILD_TESTS OR PLUMB_BUILD_FUZZERS)  # fuzz/ parses the commands' options
  set(plumb_needs_cli ON)
endif()
set(plumb_needs_firmware OFF)  # the tests hold the firmware corrector to the library; plumb export builds its tables
if(PLUMB_BUILD_FIRMWARE OR PLUMB_BUILD_FIRMWARE_CROSS OR plumb_needs_cli)
  set(plumb_needs_firmware ON)
endif()

plumb_find_package(Eigen3 libeigen3-dev "the library" 3.3 NO_MODULE)
plumb_find_package(Boost libboost-dev "the library" 1.74)
plumb_find_package(nlohmann_json nlohmann-json3-dev "the library" 3.10)
plumb_find_package(fmt libfmt-dev "the library" 9)
include(cmake/GeographicLibTarget.cmake)
if(NOT GeographicLib_FOUND)
  message(FATAL_ERROR "the library needs GeographicLib, which was not found: "
                      "install Debian's libgeographiclib-dev (scripts/setup.sh installs it)")
endif()
find_package(Threads REQUIRED)
if(plumb_needs_cli)
  plumb_find_package(CLI11 libcli11-dev "the plumb tool" 2.1)
endif()
if(PLUMB_BUILD_TESTS)
  plumb_find_package(GTest libgtest-dev PLUMB_BUILD_TESTS 1.12)
endif()
if(PLUMB_BUILD_PYTHON)
  # The Python module (python/): the interpreter is Debian's, /usr/bin/python3,
  # whose packages provide pybind11, NumPy and pytest (python3-dev,
  # pybind11-dev, python3-numpy, python3-pytest), unless Python_EXECUTABLE
  # names another.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python interpreter the module is built for")
  endif()
  # Development: the module's headers, and libpython for the tests' embedded interpreter.
  plumb_find_package(Python python3-dev PLUMB_BUILD_PYTHON 3.9 COMPONENTS Interpreter Development)
  set(PYBIND11_FINDPYTHON ON)
  plumb_find_package(pybind11 pybind11-dev PLUMB_BUILD_PYTHON 2.10 CONFIG)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE plumb_numpy_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT plumb_numpy_rc EQUAL 0)
    message(FATAL_ERROR "PLUMB_BUILD_PYTHON needs NumPy for ${Python_EXECUTABLE}, which was not found: install Debian's "
                        "python3-numpy (scripts/setup.sh --tests installs it)")
  endif()
endif()
if(PLUMB_BUILD_BENCHMARKS)
  plumb_find_package(benchmark libbenchmark-dev PLUMB_BUILD_BENCHMARKS 1.7)
endif()

include(GNUInstallDirs)
if(plumb_needs_firmware)
  enable_language(C)  # firmware/ (C99); here, before any directory that compiles C
endif()
if(PLUMB_BUILD_TESTS OR PLUMB_BUILD_FUZZERS)  # fuzz/: each fuzzer is a ctest entry too
  enable_testing()
endif()

include(cmake/sanitizers.cmake)
add_subdirectory(src)
if(plumb_needs_cli)
  add_subdirectory(apps)
endif()
if(plumb_needs_firmware)
  add_subdirectory(firmware)
endif()
if(PLUMB_BUILD_PYTHON)  # before tests/: its tests run the module
  add_subdirectory(python)
endif()
if(PLUMB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PLUMB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PLUMB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PLUMB_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
plumb_sanitizer_defaults()

if(PLUMB_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS plumb plumb_core plumb_io plumb_sim plumb_report EXPORT plumbTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/plumb DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT plumbTargets NAMESPACE plumb:: FILE plumbTargets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plumb)
  configure_package_config_file(cmake/plumbConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/plumbConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plumb)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/plumbConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/plumbConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/plumbConfigVersion.cmake cmake/GeographicLibTarget.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plumb)
  if(PLUMB_BUILD_APPS)  # not when the CLI is built only for the tests
    install(TARGETS plumb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
