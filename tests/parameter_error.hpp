// tests/parameter_error.hpp - what a library call refuses: the library names a
// bad parameter by its API name and speaks in quantities, never in flags
// (plumb/core/error.hpp); the command line adds the flag.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include <plumb/core/error.hpp>

namespace plumb::test {

/// Expects `call` to throw plumb::ParameterError for `parameter`, with a
/// message that names no command-line flag. Returns the message ("" when
/// nothing or something else was thrown).
template <class Call>
std::string expect_parameter_error(Call&& call, const std::string& parameter) {
  try {
    call();
  } catch (const ParameterError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.parameter(), parameter) << message;
    EXPECT_EQ(message.find("--"), std::string::npos) << "the library names a flag: " << message;
    EXPECT_FALSE(message.empty());
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParameterError '" << parameter << "', got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected ParameterError '" << parameter << "', nothing was thrown";
  return "";
}

}  // namespace plumb::test
