// plumb correct TABLE.json IN.csv|IN.las [--method spline|triangulation|linear|model] [--average N|auto]
//   [--smooth M] [--curves MAP] [--format las|csv] [--extrapolate RULE] [--max-inc DEG] -o OUT
// Corrects toolface by the table and recomputes azimuth from it
// (Corrector::correct_reading; docs/method.md, "6. Correction").
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <iostream>
#include <memory>

#include <plumb/core/correction.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/smoothing.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "log_io.hpp"

namespace plumb::cli {

namespace {
struct CorrectOptions {
  LogOptions log;
  // method empty: the table's recorded default
  std::string table, method, extrapolate = "inverse_sine";
  std::string average = "1";  // a whole number, or "auto" (AutoAverage)
  std::size_t smooth = 1;
  std::optional<double> max_inc_deg;
  bool accept_edited_table = false;
};

// An output row waiting for its smoothed values (--smooth).
struct PendingRow {
  std::vector<std::string> fields;
  LogValues values;
};

void run_correct(const CorrectOptions& o, OutputScope& outputs) {
  const CalibrationTable loaded = load_table(o.table, o.accept_edited_table);
  const InterpolationMethod method = o.method.empty() ? recorded_default_method(loaded) : parse_method(o.method);
  const CorrectorOptions copt{method, parse_extrapolation(o.extrapolate), o.max_inc_deg};
  // The table is the input worked on until the log is opened.
  const Corrector corrector = naming_input_on_bad_alloc(o.table, [&] { return Corrector(loaded, copt, o.table); });
  LogInput in = open_log(o.log);
  RowSource& rows = *in.rows;
  const std::optional<std::size_t> average = parse_average(o.average);
  FrameReader frames = open_frames(rows, in.axes, average);
  MovingCircularMean smoother(o.smooth, 2);  // tf_corr, azi_corr; ParameterError "smooth" unless odd >= 1
  const bool smoothing = o.smooth > 1;
  const bool with_count = !average || *average > 1;
  const std::optional<std::size_t> station_col = rows.find("station");
  // With the model: the standard uncertainty of the corrected toolface that
  // its parameters' covariance gives (it grows as 1 / sin(theta) below the
  // lowest row, where the model extrapolates itself).
  const bool with_sd = corrector.residual_model() != nullptr;
  std::vector<LogColumn> inserted;
  if (with_count) inserted.push_back({"n_avg", "NAVG", "", "raw rows averaged into the frame", {}});
  std::vector<LogColumn> computed = station_columns(in.units);
  computed.push_back({"tf_corr_deg", "TF_C", "deg", "toolface corrected by the calibration table", {}});
  computed.push_back({"azi_corr_deg", "AZI_C", "deg", "azimuth from the corrected toolface (eq. 3)", {}});
  computed.push_back(flags_column(""));
  if (with_sd)
    computed.push_back({"tf_corr_sd_deg", "TF_C_SD", "deg", "standard uncertainty of TF_C (residual-error model)", {}});
  const std::size_t smooth_at = computed.size();
  if (smoothing) {
    computed.push_back({"tf_corr_smooth_deg",
                        "TF_C_SM",
                        "deg",
                        fmt::format("TF_C, moving circular mean over {} frames", o.smooth),
                        {}});
    computed.push_back({"azi_corr_smooth_deg",
                        "AZI_C_SM",
                        "deg",
                        fmt::format("AZI_C, moving circular mean over {} frames", o.smooth),
                        {}});
  }
  AtomicOutput out(o.log.output, outputs);
  const auto writer = open_log_writer(o.log, in, out.stream(), inserted, computed, !with_count);
  note_axes(in, *writer);
  const auto& table = corrector.table();
  writer->note(
      fmt::format("plumb correct: table {} (sensor '{}', source sha256 {}), method {}, below the lowest row {}",
                  o.table, table.sensor_id, table.source_sha256, method_name(method), o.extrapolate));
  if (!table.accepted_edit.empty()) writer->note("warning: " + table.accepted_edit);
  if (const ResidualModel* m = corrector.residual_model())
    writer->note(fmt::format(
        "model (docs/model.md): d0 = ({:.4e}, {:.4e}) +- ({:.1e}, {:.1e}), {}; the residual added in {} of "
        "{} rows; below the lowest row the model extrapolates itself",
        m->d0[0], m->d0[1], m->sd(0), m->sd(1),
        m->tilt_fitted
            ? fmt::format("mu = ({:.4e}, {:.4e}) +- ({:.1e}, {:.1e}) rad", m->mu[0], m->mu[1], m->sd(2), m->sd(3))
            : fmt::format("mu not fitted (Wald statistic {:.2f} < 5.99)", m->tilt_wald),
        std::count_if(m->rows.begin(), m->rows.end(), [](const ResidualModelRow& r) { return r.gate > 0; }),
        m->rows.size()));
  if (table.limits) {
    writer->note(fmt::format("dead zone below {:.4f} deg (eq. 7); correction meaningful from {} (eq. 9)",
                             table.limits->inc_lim_deg,
                             table.limits->inc_min_deg ? fmt::format("{:.4f} deg", *table.limits->inc_min_deg)
                                                       : std::string("- (") + table.limits->inc_min_note + ")"));
  } else {
    writer->note(
        "no dead-zone bound is known: the table has no limits (run plumb limits); no row is flagged dead_zone");
    in.messages.push_back("plumb: note: " + o.table +
                          " has no limits: no dead-zone bound is known, rows are not flagged");
  }
  if (!average) note_auto_average(in, *writer);
  if (smoothing)
    writer->note(fmt::format(
        "tf_corr_smooth_deg, azi_corr_smooth_deg (LAS: TF_C_SM, AZI_C_SM): moving circular mean of the corrected "
        "toolface and azimuth over {} frames (centred, truncated at a change of station and at an empty or NULL "
        "value; paper, \"Problem statement\": filter the corrected curves)",
        o.smooth));
  const FrameQc qc = resolve_qc(o.log, &table, o.table, in, *writer);
  const FrameTextFormat format{o.log.digits, true, with_sd};
  const FlagWords words("");
  if (block_path(o.log, in, average, o.smooth)) {
    write_csv_blocks(o.log, in, *writer, out, frames, &corrector, qc, format, words);
    out.commit();
    print_messages(in);
    return;
  }
  // With --smooth: rows wait (at most M / 2 + 1 of them) until their window is complete.
  std::deque<PendingRow> pending;
  std::vector<std::optional<double>> smoothed;
  const auto write_ready = [&] {
    while (smoother.pop(smoothed)) {
      PendingRow& p = pending.front();
      for (std::size_t i = 0; i < smoothed.size(); ++i)
        p.values.text[smooth_at + i] = angle_field(smoothed[i], o.log.digits);
      writer->row(p.fields, p.values);
      pending.pop_front();
    }
  };
  MagnitudeCheck magnitudes;
  std::string last_station;
  bool last_null = false;
  LogValues values;
  Frame frame;
  TriadBlock block;
  AnglesBlock results;
  std::size_t n_frames = 0;
  const auto rad = [](double deg) { return std::isnan(deg) ? std::nullopt : std::optional<double>(deg_to_rad(deg)); };
  while (frames.next(frame)) {
    values.text.clear();
    values.flags = frame.null_input ? unsigned(CorrectionFlag::null_input) : 0u;
    values.line = frame.line;
    std::optional<double> corrected[2];  // tf_corr, azi_corr, rad
    if (frame.has_gravity) {
      compute_frame(frame, &corrector, qc, frames, block, results);
      append_frame_text(values.text, results, 0, format, words);
      values.flags |= results.flags[0];
      corrected[0] = rad(results.tf_corr_deg[0]);
      corrected[1] = rad(results.azi_corr_deg[0]);
      magnitudes.add(results.g_total[0], results.b_total[0], in, *writer);
    }
    values.text.resize(computed.size());  // a NULL gravity reading: nothing computed
    if (with_count) frame.fields.push_back(std::to_string(frame.count));
    if (smoothing) {
      const bool new_station = station_col && (n_frames == 0 || frame.fields[*station_col] != last_station);
      if (station_col) last_station = frame.fields[*station_col];
      // A row with a NULL triad value is a segment of its own: the window never crosses it.
      smoother.push(corrected, n_frames == 0 || new_station || frame.null_input || last_null);
      last_null = frame.null_input;
      pending.push_back({frame.fields, values});
      write_ready();
    } else {
      writer->row(frame.fields, values);
    }
    ++n_frames;
  }
  smoother.finish();
  write_ready();
  if (n_frames == 0) rows.fail(rows.header_line(), "header only: the file has no data rows");
  magnitudes.finish(in, *writer);
  writer->finish();
  out.commit();
  print_messages(in);
}
}  // namespace

void add_correct(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<CorrectOptions>();
  auto* cmd = app.add_subcommand("correct", "Correct toolface by the table, then azimuth from it (eq. 3)");
  input_file(cmd->add_option("table", o->table, "table JSON from plumb calibrate"))->required();
  add_log_options(*cmd, o->log);
  add_accept_edited_table(*cmd, o->accept_edited_table);
  cmd->add_option("--method", o->method,
                  method_help() +
                      "; default: the table's recorded default (calibrate's cross-validation), spline "
                      "for a table without one");
  add_average_option(*cmd, o->average);
  cmd->add_option("--smooth", o->smooth,
                  "moving circular mean of tf_corr and azi_corr over M frames (odd; centred; never across a station "
                  "or an empty value), added as tf_corr_smooth_deg, azi_corr_smooth_deg; 1: none")
      ->check(whole_number())
      ->capture_default_str();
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
      "vertical (no toolface), no_magnetic (no azimuth) and null_input (a NULL triad value in a LAS row).\n"
      "With --smooth M > 1 also tf_corr_smooth_deg,azi_corr_smooth_deg; with --average N > 1 or auto, n_avg (rows per "
      "frame) after the input columns.\n"
      "LAS output: the input's curves, NAVG, then INC,TF,AZI,GTOT,BTOT,DIP,TF_C,AZI_C,FLAG (TF_C_SD, TF_C_SM,\n"
      "AZI_C_SM); FLAG is the sum of the bits listed in ~O (docs/logging.md).");
  // The log, opened after the table, is the input worked on.
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->log.input, [&] { run_correct(*o, outputs); }); });
}

}  // namespace plumb::cli
