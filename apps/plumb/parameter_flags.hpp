// apps/plumb/parameter_flags.hpp - the command line's names for the library's
// parameters. The library reports a parameter out of range by its name in the
// API (plumb::ParameterError::parameter(), e.g. "tf_step_deg"); the command
// line says which of its flags set it ("--tf-step").
#pragma once

#include <string>
#include <string_view>

#include <plumb/core/error.hpp>

namespace plumb::cli {

/// The flag that sets library parameter `parameter`, or an empty view when no
/// flag does (the parameter came from a file, or is set by the command itself).
std::string_view flag_of(std::string_view parameter);

/// The message main() prints for a ParameterError: "--flag: message", or the
/// message alone when no flag sets the parameter.
std::string usage_message(const ParameterError& e);

}  // namespace plumb::cli
