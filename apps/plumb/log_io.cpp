#include "log_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/log_columns.hpp>

#include "cli_options.hpp"

namespace plumb::cli {

namespace {
// Why `text` is no --average (empty when it is one).
std::string average_error(const std::string& text) {
  if (text == "auto") return {};
  std::string copy = text;
  if (whole_number()(copy).empty()) return {};
  return fmt::format("expected 'auto' or a whole number, got '{}'", text);
}
}  // namespace

void add_log_options(CLI::App& cmd, LogOptions& o) {
  input_file(cmd.add_option("input", o.input,
                            "samples CSV or LAS well log (gx,gy,gz required; bx,by,bz for azimuth); - for stdin"))
      ->required();
  output_file(cmd.add_option("-o,--output", o.output, "output CSV or LAS; - for stdout"))->capture_default_str();
  cmd.add_option("--input-format", o.input_format,
                 "las or csv (default: by the input's extension, .las or .csv; else by its content)")
      ->check(CLI::IsMember({"las", "csv"}));
  cmd.add_option("--format", o.format,
                 "output format, las or csv (default: by the output's extension, else the input's)")
      ->check(CLI::IsMember({"las", "csv"}));
  cmd.add_option("--curves", o.curves,
                 "which columns / LAS curves hold the triads, e.g. gx=ACCX,gy=ACCY,gz=ACCZ,bx=MAGX,by=MAGY,bz=MAGZ "
                 "(a sign allowed: gx=-ACCY); LAS default: GX..BZ or the common vendor mnemonics (docs/logging.md)");
  cmd.add_option("--axes", o.axes, "axis mapping, e.g. gx=-Ay,gy=Ax,gz=Az (the same mapping as --curves)");
  add_base_option(cmd, o.base);
  cmd.add_option("--digits", o.digits,
                 fmt::format("decimals of the angles written (resolution 10^-D deg), 0 to {}; |G| and |B| have {} "
                             "significant digits",
                             csv::max_fixed_decimals, magnitude_digits))
      ->check(CLI::Range(0, csv::max_fixed_decimals))
      ->capture_default_str();
  cmd.add_option("--threads", o.threads,
                 "threads for a CSV read and written row by row (no --average, no --smooth); default: the "
                 "machine's; the output is the same for any number")
      ->check(CLI::Range(1u, 64u));
  cmd.add_option("--g-total", o.g_total,
                 "expected |G| in the accelerometer's unit: frames outside --g-tol of it are flagged gtotal_off; "
                 "correct: 'stand' for the table's stand |G| (in the stand file's unit)");
  cmd.add_option("--b-total", o.qc.b_total,
                 "expected |B| in the magnetometer's unit (the site's field): frames outside --b-tol are flagged "
                 "btotal_off");
  cmd.add_option("--dip", o.qc.dip_deg,
                 "expected magnetic dip, deg, positive down (the site's): frames outside --dip-tol are flagged "
                 "dip_off");
  cmd.add_option("--g-tol", o.qc.g_tol, "relative tolerance of |G| (0.006: 0.6 %)")->capture_default_str();
  cmd.add_option("--b-tol", o.qc.b_tol, "relative tolerance of |B|")->capture_default_str();
  cmd.add_option("--dip-tol", o.qc.dip_tol_deg, "tolerance of the dip, deg")->capture_default_str();
  cmd.add_option("--suffix", o.suffix,
                 "LAS output: append this to the mnemonic of every curve plumb writes (INC_PL with _PL), for an input "
                 "that already holds curves of those names");
  cmd.add_option("--average", o.average,
                 "average N consecutive rows into one frame (never across a station or a LAS row with a NULL triad "
                 "value); auto: 100 below 7 deg inclination, 50 from 7 deg (the paper's advice; docs/method.md, "
                 "section 6)")
      ->check(CLI::Validator([](std::string& text) { return average_error(text); }, ""))
      ->capture_default_str();
  cmd.add_option("--tf-switch", o.tf_switch_deg,
                 "tf_ref_deg (TFREF) is the magnetic toolface below this inclination and the high-side gravity "
                 "toolface at and above it, deg (docs/conventions.md)")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  add_site_flags(cmd, o.site, false);
  cmd.add_flag("--follow", o.follow,
               "the input is a file still being written (a live log): at its end wait for more, until SIGINT, "
               "SIGTERM or SIGHUP, or --until-idle; each row is written as soon as it is complete (docs/logging.md)");
  cmd.add_option("--until-idle", o.until_idle_s,
                 "with --follow: end the input once no byte has come for this many seconds")
      ->check(CLI::PositiveNumber);
}

namespace {

// --average: "auto" (nullopt: AutoAverage) or a whole number (0 is refused
// by the frame reader, which names the least count).
std::optional<std::size_t> parse_average(const std::string& text) {
  if (text == "auto") return std::nullopt;
  if (const std::string e = average_error(text); !e.empty()) throw UsageError("--average: " + e);
  return std::stoull(text);
}

std::optional<LogFormat> format_option(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return parse_log_format(text);
}

void check_suffix(const std::string& suffix) {
  if (suffix.find_first_of(" \t.:\r\n") != std::string::npos ||
      std::any_of(suffix.begin(), suffix.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    throw UsageError(fmt::format(
        "--suffix: '{}' cannot be part of a LAS mnemonic (no blank, '.', ':' or control character)", suffix));
}

AxisMap axis_map(const LogOptions& o) {
  if (!o.axes.empty() && !o.curves.empty())
    throw UsageError("--curves and --axes are one mapping (channel=[-]column): give one of them");
  try {
    return AxisMap::parse(o.curves.empty() ? o.axes : o.curves);
  } catch (const ParameterError& e) {
    if (o.curves.empty()) throw;
    throw UsageError(fmt::format("--curves: {}", e.what()));
  }
}

// --g-total: a number into job.qc, or `stand`: the table's.
void set_g_total(const LogOptions& o, const CalibrationTable* table, const std::string& table_file, LogJob& job) {
  if (o.g_total == "stand") {
    if (!table) throw UsageError("--g-total stand: only correct has a table whose stand gives |G|; give a number");
    job.g_total_stand = StandGTotal{table, table_file};
  } else if (!o.g_total.empty()) {
    const auto g = csv::parse_number(o.g_total);
    if (!g) throw UsageError(fmt::format("--g-total: expected a number or 'stand', got '{}'", o.g_total));
    job.qc.g_total = *g;
  }
}

}  // namespace

LogJob log_job(const LogOptions& o, const CalibrationTable* table, const std::string& table_file) {
  LogJob job;
  job.axes = axis_map(o);
  job.axes_option = o.curves.empty() ? "--axes" : "--curves";
  job.input = o.input;
  if (o.until_idle_s && !o.follow)
    throw UsageError("--until-idle: only with --follow (the input a file still being written)");
  if (o.until_idle_s && !(*o.until_idle_s <= 1e9)) throw UsageError("--until-idle: at most 1e9 seconds");
  job.follow = {o.follow, o.until_idle_s};
  job.input_format = format_option(o.input_format);
  job.output = o.output;
  job.output_format = format_option(o.format);
  check_suffix(o.suffix);
  job.suffix = o.suffix;
  job.digits = o.digits;
  job.threads = o.threads;
  job.average = parse_average(o.average);
  job.qc = o.qc;
  job.tf_switch_deg = o.tf_switch_deg;
  const std::optional<BaseFile> given =
      o.base.empty() ? std::nullopt : std::optional<BaseFile>(load_base(o.base, job.axes));
  if (table && table->base) {  // correct: the table's base calibration, applied without being told
    check_table_base(*table->base, table_file, job.axes, given ? &*given : nullptr);
    job.base = table->base->calibration;
    job.notes.push_back(table_base_note(*table->base, table_file));
  } else if (given) {
    job.base = given->calibration;
    job.notes.push_back(base_note(*given));
  }
  set_g_total(o, table, table_file, job);
  if (o.site.given()) {
    const SiteField s = site_field(o.site);
    job.site = WellSite{s.where, s.year, s.field};
  }
  return job;
}

std::string column_help(bool corrected) {
  std::string out = "Output: the input's columns, then";
  for (const OutputColumn& c : output_columns) {
    if (!corrected && c.when != ColumnWhen::always && c.when != ColumnWhen::averaged && c.when != ColumnWhen::located)
      continue;
    std::string when;
    switch (c.when) {
      case ColumnWhen::always:
      case ColumnWhen::corrected:
        break;
      case ColumnWhen::averaged:
        when = ", with --average N > 1 or auto";
        break;
      case ColumnWhen::uncertainty:
        when = ", with --noise or --sigma";
        break;
      case ColumnWhen::smoothed:
        when = ", with --smooth M > 1";
        break;
      case ColumnWhen::located:
      case ColumnWhen::located_corrected:
        when = ", with --lat, --lon and --date";
        break;
    }
    const std::string unit = column_unit_text(c.unit, "accelerometer's unit", "magnetometer's unit");
    const std::string what = c.smooths ? fmt::format(fmt::runtime(c.description), "M") : std::string(c.description);
    out += fmt::format("\n  {} (LAS {}{}{}{}): {}", c.csv_name, c.mnemonic, unit.empty() ? "" : ", ", unit, when, what);
  }
  return out;
}

}  // namespace plumb::cli
