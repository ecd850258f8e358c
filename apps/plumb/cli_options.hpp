// apps/plumb/cli_options.hpp - option values shared by several commands.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "plumb/angles.hpp"
#include "plumb/calibration_table.hpp"

namespace plumb::cli {

/// "A,B,C" -> three finite numbers; UsageError naming `option` otherwise.
Vec3<double> parse_triple(const std::string& option, const std::string& text);

/// A CLI11 check for a count option (std::size_t and the like): the text must
/// be a whole number >= 0 that fits in 64 bits, else "expected a whole number
/// >= 0, got '-1'". CLI11 itself would read "-1" into an unsigned option as its
/// largest value. The count's lower bound (at least 1, at least 2, ...) stays
/// the library's (ParameterError, named by its flag).
CLI::Validator whole_number();

/// Reads and validates a calibration table file (plumb::read_table_file).
CalibrationTable load_table(const std::string& path);

}  // namespace plumb::cli
