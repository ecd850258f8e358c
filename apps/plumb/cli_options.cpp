#include "cli_options.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <vector>

#include "plumb/csv.hpp"
#include "plumb/error.hpp"

namespace plumb::cli {

void refuse_output_over_input(const std::string& input, const std::string& output, const char* what) {
  std::error_code ec;
  if (input != "-" && output != "-" && !input.empty() && !output.empty() &&
      std::filesystem::equivalent(input, output, ec))
    throw UsageError(fmt::format("-o {} is the input: the output would replace the {} it is made from", output, what));
}

Vec3<double> parse_triple(const std::string& option, const std::string& text) {
  const auto fields = csv::split_line(text);
  if (!fields || fields->size() != 3)
    throw UsageError(fmt::format("{}: expected three comma-separated numbers, got '{}'", option, text));
  double v[3];
  for (int i = 0; i < 3; ++i) {
    const auto x = csv::parse_number((*fields)[i]);
    if (!x) throw UsageError(fmt::format("{}: '{}' is not a finite number", option, (*fields)[i]));
    v[i] = *x;
  }
  return {v[0], v[1], v[2]};
}

CLI::Validator whole_number(std::uint64_t max) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end || value > max)
          return fmt::format("expected a whole number from 0 to {}, got '{}'", max, text);
        return {};
      },
      "");
}

namespace {
// The names of the validators that mark a file option (check_file_options finds them by it).
constexpr const char* input_file_mark = "plumb input file";
constexpr const char* output_file_mark = "plumb output file";

CLI::Option* file_option(CLI::Option* option, const char* mark) {
  return option->check(CLI::Validator(
      [](std::string& name) -> std::string { return name.empty() ? "'': an empty file name" : std::string(); }, "",
      mark));
}

bool has_mark(CLI::Option* option, const char* mark) {
  try {
    return option->get_validator(mark) != nullptr;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

// The given input options of `app` and of its subcommands on the command line, with "-" as a value.
void standard_input_options(CLI::App& app, std::vector<std::string>& names) {
  for (CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || !has_mark(option, input_file_mark)) continue;
    for (const std::string& value : option->results())
      if (value == "-") names.push_back(option->get_name());
  }
  for (CLI::App* sub : app.get_subcommands()) standard_input_options(*sub, names);
}
}  // namespace

CLI::Option* input_file(CLI::Option* option) { return file_option(option, input_file_mark); }

CLI::Option* output_file(CLI::Option* option) { return file_option(option, output_file_mark); }

void check_file_options(CLI::App& app) {
  std::vector<std::string> names;
  standard_input_options(app, names);
  if (names.size() >= 2)
    throw UsageError(
        fmt::format("{} and {} both read standard input ('-'): at most one input can", names[0], names[1]));
}

void add_accept_edited_table(CLI::App& cmd, bool& accept) {
  cmd.add_flag("--accept-edited-table", accept,
               "use a table whose content digest does not match (edited since plumb wrote it); the outputs record it");
}

namespace {
std::vector<std::string>& deferred() {
  static std::vector<std::string> lines;
  return lines;
}
}  // namespace

void defer_message(std::string line) { deferred().push_back(std::move(line)); }

void print_deferred_messages() {
  for (const std::string& line : deferred()) std::cerr << line << '\n';
  deferred().clear();
}

CalibrationTable load_table(const std::string& path, bool accept_edited) {
  TableFile f = read_table_file(path, TableReadOptions{accept_edited});
  if (!f.warning.empty()) defer_message("plumb: warning: " + f.warning);
  return std::move(f.table);
}

}  // namespace plumb::cli
