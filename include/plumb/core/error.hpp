// plumb/core/error.hpp - the error hierarchy. The library reports bad user data by
// throwing DataError (file, line, column, value named); it never aborts on user
// data. The command line maps DataError to exit 1 and UsageError to exit 2.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace plumb {

/// Bad input data or an I/O failure. what() reads "FILE:LINE: message"
/// (or "FILE: message" when no line applies), ready for "plumb: error: ".
class DataError : public std::runtime_error {
 public:
  DataError(std::string file, std::size_t line, const std::string& message);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }  ///< 1-based; 0 = none
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string message_;
};

/// A request that cannot be carried out as given (bad option value, options
/// that contradict each other). The command line exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter of a library call outside its valid range. The library speaks
/// in quantities: parameter() is the parameter's name as the library's API
/// spells it (the field of an options struct, e.g. "samples" or
/// "tf_step_deg"), what() a sentence about the quantity ("the number of draws
/// per point must be at least 2, got 1"). The command line maps parameter()
/// to the flag that sets it (apps/plumb/parameter_flags.cpp); the library
/// never knows a flag's name.
class ParameterError : public UsageError {
 public:
  ParameterError(std::string parameter, const std::string& message);
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace plumb
