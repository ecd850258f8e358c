// plumb report TABLE.json --noise NOISE.json --stand STAND.csv --check CHECK.csv
//   [--model MODEL.json] [--evaluation EVALUATION.json --positions POSITIONS.csv]
//   [--axes MAP] [--method ...] [--extrapolate ...] [--seed N] -o report.html
// The calibration report from a lab's own artifacts, the same as plumb demo's
// (docs/report.md).
#include <iostream>
#include <memory>

#include <plumb/core/error.hpp>
#include <plumb/report/calibration_report.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {
struct ReportOptions {
  CalibrationReportFiles files;
  CalibrationReportOptions report;
  std::string axes, method, extrapolate = "inverse_sine", output = "report.html";
  std::vector<std::string> spec;
  LabOptions lab;
};

void run_report(ReportOptions& o, OutputScope& outputs) {
  if (o.files.evaluation_path.empty() != o.files.positions_path.empty())
    throw UsageError(
        "--evaluation and --positions go together: the bands of every method and the positions of the report's");
  o.files.axes = AxisMap::parse(o.axes);
  if (!o.method.empty()) o.report.method = parse_method(o.method);
  o.report.below = parse_extrapolation(o.extrapolate);
  const CalibrationReportData data = load_calibration_report_data(o.files);
  if (!data.table_warning.empty()) defer_message("plumb: warning: " + data.table_warning);
  o.report.made_by = command_line();
  o.report.lab = lab_facts(o.lab);
  for (const std::string& item : o.spec) {
    const auto items = parse_spec(item);
    o.report.spec.insert(o.report.spec.end(), items.begin(), items.end());
  }
  const auto rep = build_calibration_report(data, o.report);
  report::render_html(rep.report, o.output, {}, outputs);
  std::cerr << "plumb: wrote " << one_line(o.output) << "\n";
}
}  // namespace

void add_report(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = app.add_subcommand("report", "The calibration report (paper Figs. 1-7) from your own artifacts, as HTML");
  input_file(
      cmd->add_option("table", o->files.table_path, "table JSON (plumb calibrate; with limits from plumb limits -o)"))
      ->required();
  input_file(cmd->add_option("--noise", o->files.noise_path, "NOISE.json from plumb noise -o"))->required();
  input_file(cmd->add_option("--stand", o->files.stand_path,
                             "the stand CSV the table was built from (its SHA-256 must be the table's source_sha256)"))
      ->required();
  input_file(cmd->add_option("--check", o->files.check_path, "check CSV with set_inc,set_tf,set_azi"))->required();
  input_file(cmd->add_option("--model", o->files.model_path, "plumb model --json output; default: run the model here"));
  input_file(cmd->add_option("--evaluation", o->files.evaluation_path,
                             "plumb evaluate --json output on the check file (with --noise; the report's method among "
                             "its methods), shown as it is; with --positions. Default: the report evaluates the check "
                             "positions here, by every method (the noise limit from --noise, --seed)"));
  input_file(cmd->add_option("--positions", o->files.positions_path,
                             "plumb evaluate -o output on the check file by the report's method (Figs. 6-7); with "
                             "--evaluation"));
  add_axes(*cmd, o->axes);
  add_lab_options(*cmd, o->lab);
  cmd->add_option("--spec", o->spec,
                  "certificate: the accuracy to hold, ANGLE=DEG[@FROM:TO] per inclination range FROM to TO deg "
                  "(ANGLE inc, tf or azi; either end may be left out), e.g. --spec tf=0.5@1:,tf=2@0.25:1,inc=0.1; "
                  "PASS when every check position in the range is within it")
      ->delimiter(';');
  cmd->add_option("--method", o->method,
                  "correction method of Figs. 5-7 (every method is compared beside it): " + method_help() +
                      "; default: the table's recorded default, spline for a table without one");
  cmd->add_option("--extrapolate", o->extrapolate, "rule below the lowest row")->capture_default_str();
  cmd->add_option("--seed", o->report.seed,
                  "Monte Carlo seed: of the model run (without --model), of Fig. 3's model and of the evaluation's "
                  "noise limit (without --evaluation)")
      ->check(whole_number())
      ->capture_default_str();
  output_file(cmd->add_option("-o,--output", o->output, "report HTML to write"))->capture_default_str();
  add_accept_edited_table(*cmd, o->files.accept_edited_table);
  // The input read last (--check, then --model and --positions when given) is the one worked on.
  cmd->callback([o, &outputs] {
    const CalibrationReportFiles& f = o->files;
    const std::string& last =
        !f.positions_path.empty() ? f.positions_path : (f.model_path.empty() ? f.check_path : f.model_path);
    naming_input_on_bad_alloc(last, [&] { run_report(*o, outputs); });
  });
}

}  // namespace plumb::cli
