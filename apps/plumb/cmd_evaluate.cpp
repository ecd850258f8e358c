// plumb evaluate TABLE.json CHECK.csv [--method M[,M...]] [--noise NOISE.json | --sigma SX,SY,SZ]
//   [--row-samples N] [--json] [-o POSITIONS.csv]
// Per inclination band: n, mean and max |dphi| and |dalpha| against the set
// values, raw and corrected, their ratio, and the noise limit - the error a
// perfect correction would leave - from the check file's clean readings
// (simulated files) and from the noise model (paper Figs. 6-7;
// docs/method.md, "7. Validation").
#include <fmt/format.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>

#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/io/check_file.hpp>
#include <plumb/io/check_results_file.hpp>
#include <plumb/io/evaluation_file.hpp>
#include <plumb/io/noise_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {
struct EvaluateOptions {
  std::string table, input, axes, extrapolate = "inverse_sine", positions, base;
  std::vector<std::string> methods;  // empty: the table's recorded default
  NoiseFlags noise;
  bool json = false, accept_edited_table = false;
};

std::string opt_text(const std::optional<double>& v, const char* fmt_spec) {
  return v ? fmt::format(fmt::runtime(fmt_spec), *v) : std::string("-");
}

// The mean of a limit from the clean readings, or "-".
std::string mean_text(const std::optional<ErrorStats>& s) { return s ? fmt::format("{:.4f}", s->mean) : "-"; }

void check_option_pairs(const EvaluateOptions& o) {
  refuse_json_beside_stdout_output(o.json, o.positions);
  check_noise_pairs(o.noise);
}

// --method, none twice; without it the table's recorded default.
std::vector<InterpolationMethod> methods_of(const EvaluateOptions& o, const CalibrationTable& table) {
  const std::vector<std::string> names =
      o.methods.empty() ? std::vector<std::string>{method_name(recorded_default_method(table))} : o.methods;
  std::vector<InterpolationMethod> parsed;
  for (std::size_t i = 0; i < names.size(); ++i) {
    parsed.push_back(parse_method(names[i]));
    for (std::size_t k = 0; k < i; ++k)
      if (parsed[i] == parsed[k]) throw UsageError(fmt::format("--method: '{}' is given twice", names[i]));
  }
  return parsed;
}

// The noise model of --sigma (with --mag-sigma) or --noise (with --row-samples); none without either.
std::optional<CheckNoiseModel> noise_model_of(const EvaluateOptions& o) {
  std::optional<CheckNoiseModel> noise;
  if (!o.noise.sigma.empty()) {
    noise = CheckNoiseModel{};
    noise->sigma = parse_triple("--sigma", o.noise.sigma);
    if (!o.noise.mag_sigma.empty()) noise->mag_sigma = parse_triple("--mag-sigma", o.noise.mag_sigma);
  } else if (!o.noise.noise.empty()) {
    noise = CheckNoiseModel{};
    noise->record = read_noise_file(o.noise.noise);
    noise->row_samples = o.noise.row_samples;
  }
  return noise;
}

// One block per angle (inclination, toolface, azimuth): per band the raw and
// the first method's corrected |error|, their ratio and the noise limit.
void print_bands(const Evaluation& ev) {
  for (const EvaluatedAngle& a : evaluated_angles) {
    std::cout << fmt::format("{}:\n", a.name);
    std::cout << "  band              n   inc_deg | raw mean/max      corr mean/max      ratio  limit clean/model  "
                 "corr/lim\n";
    for (const auto& b : ev.bands) {
      const MethodBand& m0 = b.first();
      std::cout << fmt::format(
          "  {:<14} {:>4} {:>9.3f} | {:>8.4f} {:>8.4f}  {:>8.4f} {:>8.4f}  {:>6.2f}  {:>7} {:>7}  {:>7}\n", b.band, b.n,
          b.inc_mean_deg, b.*a.raw_mean, b.*a.raw_max, (m0.*a.corrected).mean, (m0.*a.corrected).max, m0.*a.ratio,
          mean_text(b.*a.limit_clean), opt_text(b.*a.limit_model_mean, "{:.4f}"), opt_text(m0.*a.to_limit, "{:.2f}x"));
    }
  }
}

void print_methods(const Evaluation& ev) {
  std::cout << "per method: corrected mean |error| (raw / corrected; corrected / noise limit)\n";
  std::cout << "  band           method         inc mean   ratio  corr/lim |  tf mean   ratio  corr/lim |  azi mean   "
               "ratio  corr/lim\n";
  for (const auto& b : ev.bands)
    for (const auto& m : b.methods)
      std::cout << fmt::format(
          "  {:<14} {:<14} {:>8.4f}  {:>6.2f}  {:>8} | {:>8.4f}  {:>6.2f}  {:>8} | {:>8.4f}  {:>6.2f}  {:>8}\n", b.band,
          m.method, m.inc.mean, m.inc_ratio, opt_text(m.inc_to_limit, "{:.2f}x"), m.tf.mean, m.tf_ratio,
          opt_text(m.tf_to_limit, "{:.2f}x"), m.azi.mean, m.azi_ratio, opt_text(m.azi_to_limit, "{:.2f}x"));
}

// The uncertainties' coverage per band and method, when the noise model gave them.
void print_coverage(const Evaluation& ev) {
  const auto has = [](const MethodBand& m) { return m.inc_sd_coverage || m.tf_sd_coverage || m.azi_sd_coverage; };
  if (!std::any_of(ev.bands.begin(), ev.bands.end(),
                   [&](const BandStats& b) { return std::any_of(b.methods.begin(), b.methods.end(), has); }))
    return;
  std::cout << "per method: fraction of |corrected - set| within one total standard uncertainty (about 0.68 when "
               "the uncertainty is right; docs/model.md)\n";
  std::cout << "  band           method           inc     tf    azi\n";
  for (const auto& b : ev.bands)
    for (const auto& m : b.methods)
      std::cout << fmt::format("  {:<14} {:<14} {:>5} {:>6} {:>6}\n", b.band, m.method,
                               opt_text(m.inc_sd_coverage, "{:.2f}"), opt_text(m.tf_sd_coverage, "{:.2f}"),
                               opt_text(m.azi_sd_coverage, "{:.2f}"));
}

void print_text(const EvaluateOptions& o, const CalibrationTable& table, const Evaluation& ev, bool with_noise) {
  const std::string limit_source = ev.has_clean ? "clean readings"
                                   : with_noise ? "noise model"
                                                : "none (no clean readings; give --noise or --sigma)";
  std::cout << fmt::format("evaluate {} on {} ({}): |error| against the set values, deg\n", one_line(o.table),
                           one_line(o.input), ev.methods.front());
  if (!table.accepted_edit.empty()) std::cout << "warning: " << one_line(table.accepted_edit) << "\n";
  std::cout << fmt::format("noise limit (the error a perfect correction would leave): {}\n", one_line(limit_source));
  if (!ev.noise_model_note.empty()) std::cout << "  model: " << ev.noise_model_note << "\n";
  print_bands(ev);
  if (ev.methods.size() > 1) print_methods(ev);
  print_coverage(ev);
}

void run_evaluate(const EvaluateOptions& o, OutputScope& outputs) {
  check_option_pairs(o);
  const AxisMap axes = AxisMap::parse(o.axes);
  const CalibrationTable table = load_table(o.table, o.accept_edited_table);
  const std::vector<InterpolationMethod> methods = methods_of(o, table);
  MethodEvaluationOptions eval_options;
  eval_options.below = parse_extrapolation(o.extrapolate);
  eval_options.table_file = o.table;
  const std::optional<CheckNoiseModel> noise = noise_model_of(o);
  // The check file read whole: its SHA-256 against the stand file's the table was made from.
  const std::string bytes = read_whole(o.input, SIZE_MAX, max_line_bytes);
  const std::string& check_name = o.input;
  std::istringstream check_text(bytes);
  auto checks = read_check_positions(check_text, check_name, axes);
  if (sha256_hex(bytes) == table.source_sha256)
    std::cerr << fmt::format(
        "plumb: warning: {}: this is the stand file the table was made from (its SHA-256 is the table's "
        "made.source_sha256): the errors below are of the calibration data itself, not an independent check\n",
        one_line(check_name));
  {  // the table's base calibration, else --base: applied to every check reading first
    const std::optional<BaseFile> given =
        o.base.empty() ? std::nullopt : std::optional<BaseFile>(load_base(o.base, axes));
    if (table.base) {
      check_table_base(*table.base, o.table, axes, given ? &*given : nullptr);
      apply_base(table.base->calibration, checks);
    } else if (given) {
      apply_base(given->calibration, checks);
    }
  }
  eval_options.check_file = check_name;
  eval_options.noise = noise;
  const Evaluation ev = evaluate_methods(table, methods, checks, eval_options).evaluation;
  if (noise && noise->record && !o.noise.row_samples && !checks.empty() && !checks.front().row_step_s)
    std::cerr << fmt::format(
        "plumb: note: {} has no t column: each check row is taken as a frame of the noise record's N = {} raw "
        "samples for the model's noise limit (--row-samples to say otherwise)\n",
        one_line(check_name), noise->record->average);
  if (!o.positions.empty()) {
    AtomicOutput out(o.positions, outputs);
    write_check_results(out.stream(), ev.positions, table.accepted_edit);
    out.commit();
    if (o.positions == "-") return;  // the positions are all that standard output carries
  }
  if (o.json)
    std::cout << evaluation_to_json({o.table, o.input, table.accepted_edit, ev});
  else
    print_text(o, table, ev, noise.has_value());
}
}  // namespace

void add_evaluate(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<EvaluateOptions>();
  auto* cmd =
      app.add_subcommand("evaluate", "Raw vs corrected inclination, toolface and azimuth errors on check positions");
  input_file(cmd->add_option("table", o->table, "table JSON"))->required();
  input_file(
      cmd->add_option("check", o->input,
                      "check CSV: station,gx..bz,set_inc,set_tf,set_azi[,tilt][,t][,gx_clean..bz_clean]; - for stdin"))
      ->required();
  cmd->add_option("--method", o->methods,
                  method_help() +
                      "; several, comma separated, are compared (the first is the main one); default: "
                      "the table's recorded default (calibrate's cross-validation), spline for a table without one")
      ->delimiter(',');
  cmd->add_option("--extrapolate", o->extrapolate, "rule below the lowest row: inverse_sine, linear_log, hold")
      ->capture_default_str();
  add_axes(*cmd, o->axes);
  add_base_option(*cmd, o->base);
  add_noise_options(*cmd, o->noise,
                    {"NOISE.json (plumb noise): the noise limit from the noise model, with the sigma of each check "
                     "position's averaging from the record's sweep",
                     "instead of --noise: accelerometer sd SX,SY,SZ of a check position's mean reading, normalised",
                     "with --sigma: magnetometer sd of the mean reading (default: none)",
                     "with --noise: raw samples averaged into each check row (default: t step / the record's period, "
                     "else the record's N)"});
  output_file(
      cmd->add_option("-o,--positions", o->positions, "also write every position's errors to this CSV (first method)"));
  cmd->add_flag("--json", o->json, "print the bands as JSON");
  add_accept_edited_table(*cmd, o->accept_edited_table);
  // The check positions, read after the table and the noise record, are the input worked on.
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->input, [&] { run_evaluate(*o, outputs); }); });
}

}  // namespace plumb::cli
