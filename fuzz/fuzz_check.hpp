// fuzz/fuzz_check.hpp - what every fuzz target shares (docs/testing.md).
//
// A target feeds its input to one reader of plumb. The contract it holds the
// reader to: the input is read, or refused with plumb::DataError (bad data)
// or plumb::UsageError / ParameterError (a bad request); any other exception
// escapes the target and libFuzzer reports it as a crash (uncaught exception:
// std::terminate), as it reports every sanitizer finding, leak, timeout and
// out-of-memory. fuzz_check() adds the targets' own properties (an output
// that must read back).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <plumb/core/error.hpp>

namespace plumb::fuzz {

/// The input as text.
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Stops the run with `what` when `ok` is false: a finding, as a crash.
inline void fuzz_check(bool ok, std::string_view what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_check failed: %.*s\n", static_cast<int>(what.size()), what.data());
  std::abort();
}

/// Runs `f`: reading or refusing (DataError, UsageError) is the contract;
/// anything else escapes.
template <class F>
void refused_or_read(F&& f) {
  try {
    f();
  } catch (const DataError&) {
  } catch (const UsageError&) {  // ParameterError too
  }
}

}  // namespace plumb::fuzz
