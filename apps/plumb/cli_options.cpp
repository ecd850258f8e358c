#include "cli_options.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/method.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/table_file.hpp>

#include "core/text_escape.hpp"

namespace plumb::cli {

namespace {
std::string& recorded_command_line() {
  static std::string text = "plumb";
  return text;
}

// `arg` as a POSIX shell reads it back: bare when it holds only safe
// characters, else in single quotes ('\'' for a quote inside).
std::string shell_word(std::string_view arg) {
  const auto safe = [](unsigned char c) { return std::isalnum(c) || std::strchr("_./:=,@%+-", c) != nullptr; };
  if (!arg.empty() && std::all_of(arg.begin(), arg.end(), [&](char c) { return safe(static_cast<unsigned char>(c)); }))
    return std::string(arg);
  std::string out = "'";
  for (const char c : arg) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\'')
      out += "'\\''";
    else
      out += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  return out + "'";
}
}  // namespace

void set_command_line(int argc, const char* const* argv) {
  std::string text = "plumb";
  for (int i = 1; i < argc; ++i) text += " " + shell_word(argv[i]);
  recorded_command_line() = std::move(text);
}

const std::string& command_line() { return recorded_command_line(); }

void add_lab_options(CLI::App& cmd, LabOptions& o) {
  cmd.add_option("--lab", o.flags.laboratory, "certificate: the calibration laboratory");
  cmd.add_option("--operator", o.flags.operator_name, "certificate: who calibrated");
  cmd.add_option("--instrument", o.flags.instrument, "certificate: the instrument (make and model)");
  cmd.add_option("--serial", o.flags.serial, "certificate: its serial number (default: the table's sensor id)");
  cmd.add_option("--customer", o.flags.customer, "certificate: for whom");
  cmd.add_option("--date", o.flags.date, "certificate: the date of calibration, e.g. 2026-12-25");
  cmd.add_option("--temperature", o.temperature_c, "certificate: the stand's temperature, deg C");
  input_file(cmd.add_option("--lab-file", o.file,
                            "certificate: a JSON object of laboratory, operator, instrument, serial, customer, date, "
                            "temperature_c (the flags above override it)"));
}

LabFacts lab_facts(const LabOptions& o) {
  LabFacts l = o.file.empty() ? LabFacts{} : read_lab_facts_file(o.file);
  for (const auto& [to, from] : {std::pair<std::string*, const std::string*>{&l.laboratory, &o.flags.laboratory},
                                 {&l.operator_name, &o.flags.operator_name},
                                 {&l.instrument, &o.flags.instrument},
                                 {&l.serial, &o.flags.serial},
                                 {&l.customer, &o.flags.customer},
                                 {&l.date, &o.flags.date}})
    if (!from->empty()) *to = *from;
  if (o.temperature_c) {
    if (!(*o.temperature_c >= -273.15 && *o.temperature_c <= 1000))
      throw UsageError(
          fmt::format("--temperature: {} is not a temperature in deg C in [-273.15, 1000]", *o.temperature_c));
    l.temperature_c = o.temperature_c;
  }
  return l;
}

std::string method_help() {
  std::string out;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    if (k > 0) out += k + 1 == methods.size() ? " or " : ", ";
    out += fmt::format("{} ({})", methods[k].name, methods[k].description);
  }
  return out;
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
constexpr const char* updated_in_place_mark = "plumb input updated in place";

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

struct GivenFile {
  bool updated_in_place;  ///< may be the output too (updated_input_file)
  std::string name;       ///< the option's name ("--noise", "table")
  std::string words;      ///< how the overlap message names it ("-o", "--noise", "the table")
  std::string value;
};

std::string option_words(const CLI::Option* option) {
  if (option->get_lnames().empty() && option->get_snames().empty()) return "the " + option->get_name();
  const auto& s = option->get_snames();
  if (std::find(s.begin(), s.end(), "o") != s.end()) return "-o";
  return option->get_name();
}

// The file options of `app` and of its subcommands given on the command
// line that carry `mark`, each value with its option's name.
void given_files(CLI::App& app, const char* mark, std::vector<GivenFile>& files) {
  for (CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || !has_mark(option, mark)) continue;
    for (const std::string& value : option->results())
      files.push_back({has_mark(option, updated_in_place_mark), option->get_name(), option_words(option), value});
  }
  for (CLI::App* sub : app.get_subcommands()) given_files(*sub, mark, files);
}
}  // namespace

CLI::Option* input_file(CLI::Option* option) { return file_option(option, input_file_mark); }

CLI::Option* output_file(CLI::Option* option) { return file_option(option, output_file_mark); }

CLI::Option* updated_input_file(CLI::Option* option) {
  return input_file(option)->check(
      CLI::Validator([](std::string&) { return std::string(); }, "", updated_in_place_mark));
}

void check_file_options(CLI::App& app) {
  std::vector<GivenFile> inputs, outputs;
  given_files(app, input_file_mark, inputs);
  given_files(app, output_file_mark, outputs);
  std::vector<std::string> names;
  for (const GivenFile& f : inputs)
    if (f.value == "-") names.push_back(f.name);
  if (names.size() >= 2)
    throw UsageError(
        fmt::format("{} and {} both read standard input ('-'): at most one input can", names[0], names[1]));
  // An output that is one of the inputs would replace what it is made from
  // (every command, every pair of its file options).
  for (const GivenFile& out : outputs)
    for (const GivenFile& in : inputs) {
      std::error_code ec;
      if (!in.updated_in_place && in.value != "-" && out.value != "-" && !in.value.empty() && !out.value.empty() &&
          std::filesystem::equivalent(in.value, out.value, ec))
        throw UsageError(fmt::format("{} {} is also an input ({}): the output would replace its own input", out.words,
                                     one_line(out.value), in.words));
    }
  // An input on standard input is a file too when the shell redirects one
  // (`- < x.csv`): an output that is that file (`-o /dev/stdin`, `-o x.csv`)
  // would replace it. Compared by device and inode, as equivalent() does.
  const auto on_stdin = std::find_if(inputs.begin(), inputs.end(), [](const GivenFile& f) { return f.value == "-"; });
  struct stat in_stat {};
  if (on_stdin == inputs.end() || on_stdin->updated_in_place || fstat(0, &in_stat) != 0 || !S_ISREG(in_stat.st_mode))
    return;
  for (const GivenFile& out : outputs) {
    struct stat out_stat {};
    if (out.value != "-" && !out.value.empty() && stat(out.value.c_str(), &out_stat) == 0 &&
        out_stat.st_dev == in_stat.st_dev && out_stat.st_ino == in_stat.st_ino)
      throw UsageError(
          fmt::format("{} {} is also an input ({}, standard input): the output would replace its own input", out.words,
                      one_line(out.value), on_stdin->words));
  }
}

void refuse_empty_values(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || option->get_type_size_max() == 0) continue;  // not given, or a flag
    for (const std::string& value : option->results())
      if (value.empty())
        throw UsageError(
            fmt::format("{}: an empty value: give one, or leave the option out for its default", option_words(option)));
  }
  for (CLI::App* sub : app.get_subcommands()) refuse_empty_values(*sub);
}

void refuse_json_beside_stdout_output(bool json, const std::string& output) {
  if (json && output == "-")
    throw UsageError(
        "--json and -o - both write standard output: give -o a file (with -o - the output is all "
        "that standard output carries)");
}

void add_accept_edited_table(CLI::App& cmd, bool& accept) {
  cmd.add_flag("--accept-edited-table", accept,
               "use a table whose content digest does not match (edited since plumb wrote it); the outputs record it");
}

void add_axes(CLI::App& cmd, std::string& axes) {
  cmd.add_option("--axes", axes, "axis mapping, e.g. gx=-Ay,gy=Ax,gz=Az");
}

namespace {
// Two mappings' texts name the same columns: ASCII case aside (a LAS file's
// mnemonics are matched so; a CSV's columns of one name in two cases are
// refused as ambiguous by no reader, and no shots file has them).
bool same_mapping(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}
}  // namespace

void add_base_option(CLI::App& cmd, std::string& base) {
  input_file(cmd.add_option("--base", base,
                            "BASE.json of plumb base: the readings are base-calibrated first, every angle and |G|, |B| "
                            "computed from the calibrated readings (give the --axes plumb base was given)"));
}

BaseFile load_base(const std::string& path, const AxisMap& axes) {
  BaseFile base = read_base_file(path);
  const std::string mapping = axes.to_string();
  if (!same_mapping(base.info.axes, mapping))
    throw UsageError(
        fmt::format("--base: {} was fitted with the axis mapping {}, this command maps {}: give the "
                    "same --axes to plumb base and to every command that uses its file",
                    one_line(path), one_line(base.info.axes), mapping));
  return base;
}

std::string base_note(const BaseFile& base) {
  return fmt::format("base calibration {} (sha256 {}, model {}) applied to every reading first", one_line(base.file),
                     base.sha256, base_model_name(base.calibration.model));
}

void check_table_base(const TableBase& base, const std::string& table_file, const AxisMap& axes,
                      const BaseFile* given) {
  const std::string mapping = axes.to_string();
  if (!same_mapping(base.axes, mapping))
    throw UsageError(
        fmt::format("{} records the base calibration {}, fitted with the axis mapping {}; this command "
                    "maps {}: give the same --axes",
                    one_line(table_file), one_line(base.file), one_line(base.axes), mapping));
  if (given && given->sha256 != base.sha256)
    throw UsageError(
        fmt::format("--base {} is not the base calibration {} records ({}, sha256 {}): leave --base "
                    "out, the table applies its own",
                    one_line(given->file), one_line(table_file), one_line(base.file), base.sha256));
}

std::string table_base_note(const TableBase& base, const std::string& table_file) {
  return fmt::format("base calibration {} (sha256 {}, model {}, recorded in {}) applied to every reading first",
                     one_line(base.file), base.sha256, base_model_name(base.calibration.model), one_line(table_file));
}

void add_noise_options(CLI::App& cmd, NoiseFlags& flags, const NoiseHelp& help) {
  input_file(cmd.add_option("--noise", flags.noise, help.noise));
  cmd.add_option("--sigma", flags.sigma, help.sigma);
  cmd.add_option("--mag-sigma", flags.mag_sigma, help.mag_sigma);
  cmd.add_option("--row-samples", flags.row_samples, help.row_samples)->check(whole_number());
}

void check_noise_pairs(const NoiseFlags& flags) {
  if (!flags.noise.empty() && !flags.sigma.empty()) throw UsageError("give at most one of --noise and --sigma");
  if (!flags.mag_sigma.empty() && flags.sigma.empty()) throw UsageError("--mag-sigma goes with --sigma");
  if (flags.row_samples && flags.noise.empty()) throw UsageError("--row-samples goes with --noise");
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
