// plumb correct TABLE.json IN.csv [--method spline|triangulation|linear|model] [--average N|auto]
//   [--smooth M] [--axes MAP] [--extrapolate RULE] [--max-inc DEG] -o OUT
// Corrects toolface by the table and recomputes azimuth from it
// (Corrector::correct_reading; docs/method.md, "6. Correction").
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <deque>
#include <iostream>
#include <memory>

#include "cli_options.hpp"
#include "commands.hpp"
#include "plumb/correction.hpp"
#include "plumb/cross_validation.hpp"
#include "plumb/csv.hpp"
#include "plumb/error.hpp"
#include "plumb/frames.hpp"
#include "plumb/smoothing.hpp"
#include "station_columns.hpp"

namespace plumb::cli {

namespace {
struct CorrectOptions {
  // method empty: the table's recorded default
  std::string table, input, output = "-", method, axes, extrapolate = "inverse_sine";
  std::string average = "1";  // a whole number, or "auto" (AutoAverage)
  std::size_t smooth = 1;
  std::optional<double> max_inc_deg;
};

// --average: "auto" (nullopt) or a whole number.
std::optional<std::size_t> parse_average(const std::string& text) {
  if (text == "auto") return std::nullopt;
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw UsageError(fmt::format("--average: expected a whole number >= 1 or 'auto', got '{}'", text));
  return value;
}

void run_correct(const CorrectOptions& o) {
  const CalibrationTable loaded = load_table(o.table);
  const InterpolationMethod method = o.method.empty() ? recorded_default_method(loaded) : parse_method(o.method);
  const CorrectorOptions copt{method, parse_extrapolation(o.extrapolate), o.max_inc_deg};
  const AxisMap axes = AxisMap::parse(o.axes);
  const Corrector corrector(loaded, copt, o.table);
  refuse_las(o.input);
  csv::Input in(o.input);
  csv::Reader reader(in.stream(), in.name());
  const std::optional<std::size_t> average = parse_average(o.average);
  const AutoAverage auto_rule;
  FrameReader frames = average ? FrameReader(reader, axes, *average) : FrameReader(reader, axes, auto_rule);
  MovingCircularMean smoother(o.smooth, 2);  // tf_corr, azi_corr; ParameterError "smooth" unless odd >= 1
  const bool smoothing = o.smooth > 1;
  const bool with_count = !average || *average > 1;
  const std::optional<std::size_t> station_col = reader.find("station");
  csv::AtomicOutput out(o.output);
  auto& os = out.stream();
  write_preamble(os, reader, axes);
  const auto& table = corrector.table();
  os << fmt::format("# plumb correct: table {} (sensor '{}', source sha256 {}), method {}, below the lowest row {}\n",
                    o.table, table.sensor_id, table.source_sha256, method_name(method), o.extrapolate);
  if (const ResidualModel* m = corrector.residual_model())
    os << fmt::format(
        "# model (docs/model.md): d0 = ({:.4e}, {:.4e}) +- ({:.1e}, {:.1e}), {}; the residual added in {} of "
        "{} rows; below the lowest row the model extrapolates itself\n",
        m->d0[0], m->d0[1], m->sd(0), m->sd(1),
        m->tilt_fitted
            ? fmt::format("mu = ({:.4e}, {:.4e}) +- ({:.1e}, {:.1e}) rad", m->mu[0], m->mu[1], m->sd(2), m->sd(3))
            : fmt::format("mu not fitted (Wald statistic {:.2f} < 5.99)", m->tilt_wald),
        std::count_if(m->rows.begin(), m->rows.end(), [](const ResidualModelRow& r) { return r.gate > 0; }),
        m->rows.size());
  if (table.limits) {
    os << fmt::format("# dead zone below {:.4f} deg (eq. 7); correction meaningful from {} (eq. 9)\n",
                      table.limits->inc_lim_deg,
                      table.limits->inc_min_deg ? fmt::format("{:.4f} deg", *table.limits->inc_min_deg)
                                                : std::string("- (") + table.limits->inc_min_note + ")");
  } else {
    os << "# no dead-zone bound is known: the table has no limits (run plumb limits); no row is flagged dead_zone\n";
    std::cerr << "plumb: note: " << o.table << " has no limits: no dead-zone bound is known, rows are not flagged\n";
  }
  if (!average) {
    const std::string rule = fmt::format(
        "--average auto: {} raw rows per frame where the mean of the first {} is below {} deg inclination, {} from "
        "there up (paper, \"Problem statement\": 100 points are advisable only at small theta, at theta >= 7 deg "
        "frames may come much more often; more than 50 points filter the high-frequency noise)",
        auto_rule.near_vertical, auto_rule.inclined, auto_rule.switch_inc_deg, auto_rule.inclined);
    os << "# " << rule << "\n";
    std::cerr << "plumb: note: " << rule << "\n";
  }
  if (smoothing)
    os << fmt::format(
        "# tf_corr_smooth_deg, azi_corr_smooth_deg: moving circular mean of tf_corr_deg, azi_corr_deg over {} "
        "frames (centred, truncated at a change of station and at an empty value; paper, \"Problem statement\": "
        "filter the corrected curves)\n",
        o.smooth);
  std::vector<std::string> header = reader.header();
  if (with_count) header.push_back("n_avg");
  header.insert(header.end(), station_column_names.begin(), station_column_names.end());
  // With the model: the standard uncertainty of the corrected toolface that
  // its parameters' covariance gives (it grows as 1 / sin(theta) below the
  // lowest row, where the model extrapolates itself).
  const bool with_sd = corrector.residual_model() != nullptr;
  for (const char* c : {"tf_corr_deg", "azi_corr_deg", "flags"}) header.emplace_back(c);
  if (with_sd) header.emplace_back("tf_corr_sd_deg");
  if (smoothing)
    for (const char* c : {"tf_corr_smooth_deg", "azi_corr_smooth_deg"}) header.emplace_back(c);
  csv::write_row(os, header);
  // With --smooth: rows wait (at most M / 2 + 1 of them) until their window is complete.
  std::deque<std::vector<std::string>> pending;
  std::vector<std::optional<double>> smoothed;
  const auto write_ready = [&] {
    while (smoother.pop(smoothed)) {
      auto& fields = pending.front();
      for (const auto& a : smoothed) fields.push_back(degrees_field(a));
      csv::write_row(os, fields);
      pending.pop_front();
    }
  };
  std::string last_station;
  Frame frame;
  std::size_t n_frames = 0;
  while (frames.next(frame)) {
    const auto r = corrector.correct_reading(frame.G, frame.B);
    if (!r) reader.fail(frame.line, "gravity reading is not finite: no direction");  // FrameReader refused zero
    if (with_count) frame.fields.push_back(std::to_string(frame.count));
    append_station_fields(frame.fields, r->angles);
    frame.fields.push_back(degrees_field(r->tf_corr_rad));
    frame.fields.push_back(degrees_field(r->azi_corr_rad));
    frame.fields.push_back(correction_flag_words(r->flags));
    if (with_sd) {
      const bool corrected = r->flags & (unsigned(CorrectionFlag::corrected) | unsigned(CorrectionFlag::extrapolated));
      const auto sd_deg = corrected ? corrector.correction_sd_deg(r->angles.inc_rad, *r->angles.tf_rad) : std::nullopt;
      frame.fields.push_back(sd_deg ? csv::format_number(*sd_deg) : std::string());
    }
    if (smoothing) {
      const bool new_station = station_col && (n_frames == 0 || frame.fields[*station_col] != last_station);
      if (station_col) last_station = frame.fields[*station_col];
      const std::optional<double> angles[2] = {r->tf_corr_rad, r->azi_corr_rad};
      smoother.push(angles, n_frames == 0 || new_station);
      pending.push_back(frame.fields);
      write_ready();
    } else {
      csv::write_row(os, frame.fields);
    }
    ++n_frames;
  }
  smoother.finish();
  write_ready();
  if (n_frames == 0) reader.fail(reader.header_line(), "header only: the file has no data rows");
  out.commit();
}
}  // namespace

void add_correct(CLI::App& app) {
  auto o = std::make_shared<CorrectOptions>();
  auto* cmd = app.add_subcommand("correct", "Correct toolface by the table, then azimuth from it (eq. 3)");
  cmd->add_option("table", o->table, "table JSON from plumb calibrate")->required();
  cmd->add_option("input", o->input, "samples CSV (gx,gy,gz; bx,by,bz for azimuth); - for stdin")->required();
  cmd->add_option("-o,--output", o->output, "output CSV; - for stdout")->capture_default_str();
  cmd->add_option("--method", o->method,
                  "interpolation: spline (Hyman-limited Akima), triangulation, linear, or model (the residual-error "
                  "model's absolute correction, docs/model.md); default: the table's recorded default "
                  "(calibrate's cross-validation), spline for a table without one");
  cmd->add_option("--average", o->average,
                  "average N consecutive rows into one frame (never across a station); auto: 100 below 7 deg "
                  "inclination, 50 from 7 deg (the paper's advice; docs/method.md, section 6)")
      ->check(
          CLI::Validator([](std::string& text) { return text == "auto" ? std::string() : whole_number()(text); }, ""))
      ->capture_default_str();
  cmd->add_option("--smooth", o->smooth,
                  "moving circular mean of tf_corr and azi_corr over M frames (odd; centred; never across a station "
                  "or an empty value), added as tf_corr_smooth_deg, azi_corr_smooth_deg; 1: none")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--axes", o->axes, "axis mapping, e.g. gx=-Ay,gy=Ax,gz=Az");
  cmd->add_option("--extrapolate", o->extrapolate, "rule below the lowest row: inverse_sine, linear_log or hold")
      ->capture_default_str();
  cmd->add_option("--max-inc", o->max_inc_deg,
                  "pass toolface through above this inclination, deg (default: the reference row)");
  cmd->footer(
      "Output: the input columns, inc_deg,tf_deg,azi_deg,gtotal,btotal,dip_deg, then tf_corr_deg,azi_corr_deg,flags;\n"
      "with --method model also tf_corr_sd_deg (the model's standard uncertainty of tf_corr; empty where not "
      "corrected).\n"
      "flags: corrected | extrapolated (below the lowest row) | passed_through (above the reference or --max-inc),\n"
      "plus dead_zone (below theta_lim, eq. 7) and below_min (below theta_min, eq. 9) when the table has limits,\n"
      "vertical (no toolface) and no_magnetic (no azimuth).\n"
      "With --smooth M > 1 also tf_corr_smooth_deg,azi_corr_smooth_deg; with --average N > 1 or auto, n_avg (rows per "
      "frame) after the input columns.");
  cmd->callback([o] { run_correct(*o); });
}

}  // namespace plumb::cli
