// apps/plumb/cli_options.hpp - option values shared by several commands.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <plumb/core/angles.hpp>
#include <plumb/core/axes.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/io/base_file.hpp>
#include <plumb/io/table_file.hpp>

namespace plumb::cli {

/// Records the command line as given (main() calls it before parsing), for
/// the outputs' provenance.
void set_command_line(int argc, const char* const* argv);
/// The command line as given, "plumb ARG ...", each argument quoted for a
/// POSIX shell where it needs it (a control character shown as '?', so that
/// the text is one line); "plumb" when none was recorded.
const std::string& command_line();

/// The lab's facts for the certificate (calibrate, report): --lab,
/// --operator, --instrument, --serial, --customer, --date, --temperature,
/// or --lab-file FACTS.json (read_lab_facts_file) with the flags over it.
struct LabOptions {
  LabFacts flags;
  std::optional<double> temperature_c;
  std::string file;
};
void add_lab_options(CLI::App& cmd, LabOptions& o);
/// The file's facts, each flag given over it. UsageError on a temperature
/// below absolute zero or above 1000 deg C.
LabFacts lab_facts(const LabOptions& o);

/// "A,B,C" -> three finite numbers; UsageError naming `option` otherwise.
Vec3<double> parse_triple(const std::string& option, const std::string& text);

/// A CLI11 check for a whole-number option (a count, a seed): the text must
/// be a whole number from 0 to `max` (digits only: no sign, no exponent),
/// else "expected a whole number from 0 to MAX, got '-1'". CLI11 itself would
/// read "-1" into an unsigned option as its largest value. A count's lower
/// bound (at least 1, at least 2, ...) stays the library's (ParameterError,
/// named by its flag).
CLI::Validator whole_number(std::uint64_t max = UINT64_MAX);

/// Marks an option or a positional as a file plumb reads ("-": standard
/// input): an empty name is a usage error, "--noise: '': an empty file
/// name", never taken for "-" or for the option left out; two inputs of a
/// command line that are both "-" are a usage error (check_file_options).
CLI::Option* input_file(CLI::Option* option);
/// The same for a file (or the demo's directory) plumb writes ("-": standard
/// output).
CLI::Option* output_file(CLI::Option* option);
/// An input that the command's output may replace by design (`limits TABLE
/// -o TABLE` stores the limits in the table it read): input_file(), and
/// exempt from the overlap check.
CLI::Option* updated_input_file(CLI::Option* option);
/// The check of the command line's file options across options: two inputs
/// that both read standard input, an output that is one of the inputs (by
/// name or through a link: it would replace its own input); made the root's
/// parse-complete callback by add_commands, so that it runs before any
/// command. UsageError.
void check_file_options(CLI::App& app);
/// An empty value of any option given (`--axes ''`, `--method ''`; a file
/// option's own check names it first) is a usage error, never taken for the
/// option left out: a script's unset variable is caught. Beside
/// check_file_options in the root's parse-complete callback. UsageError.
void refuse_empty_values(CLI::App& app);

/// With `-o -` a command's output is all that standard output carries (the
/// caller leaves its text summary out); --json with it is a UsageError.
void refuse_json_beside_stdout_output(bool json, const std::string& output);
/// Adds --accept-edited-table to a command that reads a table.
void add_accept_edited_table(CLI::App& cmd, bool& accept);
/// Adds --axes MAP (the text form of plumb::AxisMap, parsed by the command)
/// to a command that reads a stand or a check file.
void add_axes(CLI::App& cmd, std::string& axes);

/// The readings' noise as the command line gives it: --noise NOISE.json
/// (with --row-samples N) or --sigma SX,SY,SZ (with --mag-sigma), evaluate's
/// and correct's alike.
struct NoiseFlags {
  std::string noise, sigma, mag_sigma;
  std::optional<std::size_t> row_samples;
  bool any() const { return !noise.empty() || !sigma.empty(); }
};
/// The help of each, as the command means it.
struct NoiseHelp {
  std::string noise, sigma, mag_sigma, row_samples;
};
/// Adds --noise, --sigma, --mag-sigma and --row-samples.
void add_noise_options(CLI::App& cmd, NoiseFlags& flags, const NoiseHelp& help);
/// At most one of --noise and --sigma; --mag-sigma goes with --sigma,
/// --row-samples with --noise. UsageError.
void check_noise_pairs(const NoiseFlags& flags);

/// Adds --base BASE.json (plumb base's file) to a command that reads readings.
void add_base_option(CLI::App& cmd, std::string& base);
/// Reads BASE.json for a command whose readings are mapped by `axes`:
/// a UsageError when it was fitted under another mapping (the calibration is
/// in the mapped tool frame: the same --axes must be given to both).
BaseFile load_base(const std::string& path, const AxisMap& axes);
/// The header line that says which base calibration was applied.
std::string base_note(const BaseFile& base);
/// For a command that uses a table recording a base calibration: the
/// command's axis mapping must be the base's, and a --base given beside it
/// (`given`, nullptr: none) must be the same file content. UsageError.
void check_table_base(const TableBase& base, const std::string& table_file, const AxisMap& axes, const BaseFile* given);
/// The header line of a table's base calibration applied.
std::string table_base_note(const TableBase& base, const std::string& table_file);

/// The correction methods for a --method help text, from the method table:
/// "spline (...), triangulation (...), linear (...) or model (...)".
std::string method_help();

/// Reads and validates a calibration table file and its content digest
/// (plumb::read_table_file): an edited table is refused unless
/// `accept_edited` (--accept-edited-table); an accepted edit and a table
/// without a digest are warned of on stderr once the command has succeeded
/// (defer_message).
CalibrationTable load_table(const std::string& path, bool accept_edited);

/// A line for stderr ("plumb: warning: ...") printed when the command has
/// succeeded, after its own messages: an error stays one line.
void defer_message(std::string line);
/// Prints the deferred lines (main, after a command has succeeded).
void print_deferred_messages();

}  // namespace plumb::cli
