# cmake/sanitizers.cmake - the sanitizer build (PLUMB_SANITIZE) and the
# libFuzzer targets (PLUMB_BUILD_FUZZERS); docs/testing.md.
#
# PLUMB_SANITIZE compiles and links everything that follows (the library, the
# plumb tool, the tests, the firmware corrector for the host) with
# AddressSanitizer (LeakSanitizer included) and UndefinedBehaviorSanitizer,
# every report fatal (-fno-sanitize-recover=all), with GCC or Clang.
# PLUMB_BUILD_FUZZERS needs Clang with libFuzzer (Debian's clang and
# libclang-rt-14-dev) and implies PLUMB_SANITIZE: the library and the
# commands are then also compiled with libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link, fuzz/CMakeLists.txt).
if(PLUMB_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PLUMB_BUILD_FUZZERS needs Clang with libFuzzer, but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (Debian's clang and "
                        "libclang-rt-14-dev; scripts/setup.sh --tests installs them)")
  endif()
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,address,undefined")
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]] PLUMB_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT PLUMB_HAVE_LIBFUZZER)
    unset(PLUMB_HAVE_LIBFUZZER CACHE)  # checked again at the next configure
    message(FATAL_ERROR "PLUMB_BUILD_FUZZERS needs libFuzzer with AddressSanitizer and UBSan "
                        "(-fsanitize=fuzzer,address,undefined), which ${CMAKE_CXX_COMPILER} cannot link: "
                        "install Debian's libclang-rt-14-dev (scripts/setup.sh --tests installs it)")
  endif()
  set(PLUMB_SANITIZE ON)
endif()

if(PLUMB_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "^(GNU|Clang)$")
    message(FATAL_ERROR "PLUMB_SANITIZE needs GCC or Clang, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(plumb_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${plumb_sanitize_flags})
  add_link_options(${plumb_sanitize_flags})
  # The sanitizers' defaults (cmake/sanitizer_options.cpp), linked into every
  # C++ program by plumb_sanitizer_defaults() once all targets exist.
  add_library(plumb_sanitizer_options OBJECT ${CMAKE_CURRENT_LIST_DIR}/sanitizer_options.cpp)
endif()

# plumb_sanitizer_defaults(): links plumb_sanitizer_options into every
# executable of the project (each directory's targets, recursively), so that a
# sanitizer report in any program a test runs ends it with its own exit code.
function(plumb_sanitizer_defaults)
  if(NOT PLUMB_SANITIZE)
    return()
  endif()
  set(dirs ${PROJECT_SOURCE_DIR})
  while(dirs)
    list(POP_FRONT dirs dir)
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    list(APPEND dirs ${subdirs})
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS targets)
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "EXECUTABLE")
        target_link_libraries(${t} PRIVATE plumb_sanitizer_options)
      endif()
    endforeach()
  endwhile()
endfunction()
