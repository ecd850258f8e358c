// cmake/sanitizer_options.cpp - the defaults of AddressSanitizer,
// LeakSanitizer and UndefinedBehaviorSanitizer in the sanitizer build
// (PLUMB_SANITIZE, docs/testing.md), compiled into every program of the build.
// The sanitizers call these before main(); ASAN_OPTIONS and UBSAN_OPTIONS in
// the environment are applied after them and win.
//
// A report ends the program with exit code 86, not the sanitizers' default 1:
// plumb's own exit code for bad data is 1, and a test that expects it (a
// refused file) must not pass on a heap overflow or a leak on the error path.
// LeakSanitizer runs at exit (detect_leaks=1 is the default on x86-64 Linux;
// said here so that it holds elsewhere too).
extern "C" {
const char* __asan_default_options() { return "exitcode=86:detect_leaks=1:abort_on_error=0:strict_string_checks=1"; }
const char* __lsan_default_options() { return "exitcode=86"; }
const char* __ubsan_default_options() { return "exitcode=86:print_stacktrace=1:halt_on_error=1"; }
}
