// plumb calibrate STAND.csv -o TABLE.json [--average N] [--reference-inc DEG]
//   [--sensor-id ID] [--axes MAP] [--sigma SX,SY,SZ --inc-accuracy DEG] [--json]
// Builds the table of toolface errors (paper eq. 5; docs/method.md), reports
// P_max per row and a leave-out cross-validation of every correction method,
// and records the default method the cross-validation chooses.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include <plumb/core/calibration.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/stand_file.hpp>
#include <plumb/io/table_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {
struct CalibrateOptions {
  std::string input, output;
  std::size_t average = 0;
  double reference_inc_deg = paper::reference_inc_deg;
  std::string sensor_id, axes, sigma, mu = "0,0,0", extrapolate = "inverse_sine", base;
  std::optional<double> inc_accuracy_deg;
  LabOptions lab;
  bool json = false;
};

// The calibration of the stand file (plumb/core/calibration.hpp), with
// --base the base calibration applied to its positions first and recorded,
// and the stand file's digest.
Calibration calibrated_table(const CalibrateOptions& o) {
  CalibrationOptions c;
  c.below = parse_extrapolation(o.extrapolate);
  const AxisMap axes = AxisMap::parse(o.axes);
  const std::string bytes = read_whole(o.input, SIZE_MAX, max_line_bytes);
  std::istringstream in(bytes);
  const auto positions = read_stand_positions(in, o.input, o.average, axes);
  if (!o.base.empty()) {
    const BaseFile file = load_base(o.base, axes);
    c.base = TableBase{file.file, file.sha256, file.info.axes, file.calibration};
  }
  c.table.reference_inc_deg = o.reference_inc_deg;
  c.table.average = o.average;
  c.table.sensor_id = o.sensor_id;
  if (!o.sigma.empty())
    c.limits = CalibrationNoise{parse_triple("--sigma", o.sigma), parse_triple("--mu", o.mu), *o.inc_accuracy_deg};
  Calibration out = calibrate(positions, c, o.input);
  out.table.source_sha256 = sha256_hex(bytes);
  out.table.lab = lab_facts(o.lab);
  return out;
}

void print_json(const CalibrateOptions& o, const CalibrationTable& table, const MethodComparison& cmp) {
  nlohmann::json cv_json;
  auto stats = [](const LeaveOutStats& s) {
    return nlohmann::json{
        {"n", s.n}, {"rms_deg", s.rms_deg}, {"max_abs_deg", s.max_abs_deg}, {"rms_scaled_deg", s.rms_scaled_deg}};
  };
  auto cv_entry = [&](const CrossValidation& cv) {
    return nlohmann::json{
        {"roll_out", stats(cv.roll_out)}, {"row_out", stats(cv.row_out)}, {"score_deg", cv.score_deg()}};
  };
  for (const auto& [m, cv] : cmp.methods) cv_json[method_name(m)] = cv_entry(cv);
  if (cmp.model_only) cv_json["model_only"] = cv_entry(*cmp.model_only);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : table.rows)
    rows.push_back({{"tilt", r.tilt}, {"inc_deg", r.inc_deg}, {"p_max_deg", r.p_max_deg}, {"rolls", r.nodes.size()}});
  nlohmann::json j{{"table", o.output},
                   {"rows", rows},
                   {"reference_inc_deg", table.reference_inc_deg},
                   {"source_sha256", table.source_sha256},
                   {"cross_validation", cv_json},
                   {"default_method", {{"method", cmp.default_method.method}, {"reason", cmp.default_method.reason}}}};
  if (table.limits)
    j["limits"] = {{"inc_lim_deg", table.limits->inc_lim_deg},
                   {"inc_min_deg",
                    table.limits->inc_min_deg ? nlohmann::json(*table.limits->inc_min_deg) : nlohmann::json(nullptr)}};
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

void print_text(const CalibrateOptions& o, const CalibrationTable& table, const MethodComparison& cmp) {
  std::cout << fmt::format("table {}: {} rows x {} roll positions, reference tilt {} at {:.4f} deg\n",
                           one_line(o.output), table.rows.size(), table.rows.front().nodes.size(), table.reference_tilt,
                           table.reference_inc_deg);
  std::cout << "  tilt   inc_deg   P_max_deg\n";
  for (const auto& r : table.rows)
    std::cout << fmt::format("  {:>4}  {:>8.4f}  {:>10.4f}\n", r.tilt, r.inc_deg, r.p_max_deg);
  std::cout << "leave-out cross-validation of dphi (deg): each roll left out (rms / max)   each row left out (rms / "
               "max)   score\n";
  auto cv_line = [](const std::string& name, const CrossValidation& cv) {
    return fmt::format("  {:<14}  {:>7.4f} / {:<7.4f}     {:>7.4f} / {:<7.4f}    {:>7.4f}\n", name, cv.roll_out.rms_deg,
                       cv.roll_out.max_abs_deg, cv.row_out.rms_deg, cv.row_out.max_abs_deg, cv.score_deg());
  };
  for (const auto& [m, cv] : cmp.methods) std::cout << cv_line(method_name(m), cv);
  if (cmp.model_only) std::cout << cv_line("model alone", *cmp.model_only);
  std::cout << "  (score: rms of error x sin(inc) over both schemes, deg)\n";
  std::cout << fmt::format("default method: {}: {}\n", cmp.default_method.method, cmp.default_method.reason);
  if (table.limits)
    std::cout << fmt::format("limits: theta_lim = {:.4f} deg (eq. 7), theta_min = {} (eq. 9)\n",
                             table.limits->inc_lim_deg,
                             table.limits->inc_min_deg ? fmt::format("{:.4f} deg", *table.limits->inc_min_deg)
                                                       : std::string("none: ") + table.limits->inc_min_note);
}

void run_calibrate(const CalibrateOptions& o, OutputScope& outputs) {
  refuse_json_beside_stdout_output(o.json, o.output);
  if (o.inc_accuracy_deg.has_value() != !o.sigma.empty())
    throw UsageError("--sigma and --inc-accuracy go together: both are needed to store the method's limits");
  // The table is JSON: its strings are UTF-8 (a control character is escaped there).
  if (!is_valid_utf8(o.sensor_id)) throw UsageError("--sensor-id: not valid UTF-8 text");
  const Calibration c = calibrated_table(o);
  write_table_file(o.output, c.table, outputs);
  if (o.output == "-") return;  // the table is all that standard output carries
  if (o.json)
    print_json(o, c.table, c.comparison);
  else
    print_text(o, c.table, c.comparison);
}
}  // namespace

void add_calibrate(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* cmd = app.add_subcommand("calibrate", "Build the table of toolface errors from a stand file (paper eq. 5)");
  input_file(cmd->add_option("stand", o->input, "stand CSV: station,tilt,roll,gx,gy,gz (docs/formats.md); - for stdin"))
      ->required();
  output_file(cmd->add_option("-o,--output", o->output, "table JSON to write"))->required();
  cmd->add_option("--average", o->average, "rows per position: the first N of each station (0: all rows)")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--reference-inc", o->reference_inc_deg, "reference inclination, deg: the tilt nearest to it")
      ->capture_default_str();
  cmd->add_option("--sensor-id", o->sensor_id, "identity of the tool, stored in the table");
  add_axes(*cmd, o->axes);
  add_base_option(*cmd, o->base);
  add_lab_options(*cmd, o->lab);
  cmd->add_option("--sigma", o->sigma, "noise sd per axis SX,SY,SZ (normalised) to store the limits too");
  cmd->add_option("--mu", o->mu, "noise mean per axis MX,MY,MZ")->capture_default_str();
  cmd->add_option("--inc-accuracy", o->inc_accuracy_deg, "permitted absolute inclination error of the tool, deg");
  cmd->add_option("--extrapolate", o->extrapolate,
                  "rule below the lowest row for the cross-validation: inverse_sine, linear_log, hold")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the summary as JSON");
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->input, [&] { run_calibrate(*o, outputs); }); });
}

}  // namespace plumb::cli
