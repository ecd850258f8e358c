// plumb correct TABLE.json IN.csv|IN.las [--method spline|triangulation|linear|model] [--average N|auto]
//   [--smooth M] [--curves MAP] [--format las|csv] [--extrapolate RULE] [--max-inc DEG] [--tf-switch DEG]
//   [--noise NOISE.json [--row-samples N] | --sigma SX,SY,SZ [--mag-sigma MX,MY,MZ]] -o OUT
// Corrects inclination and toolface by the table and recomputes azimuth
// from them (Corrector::correct_reading; docs/method.md, "6. Correction"):
// the log pipeline (src/io/log_pipeline.hpp) with the table's corrector.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <plumb/core/correction.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/method.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/io/noise_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "io/input_file.hpp"
#include "log_io.hpp"

namespace plumb::cli {

namespace {
struct CorrectOptions {
  LogOptions log;
  // method empty: the table's recorded default
  std::string table, method, extrapolate = "inverse_sine";
  std::size_t smooth = 1;
  std::optional<double> max_inc_deg;
  NoiseFlags noise;
  bool accept_edited_table = false;
};

// The noise of a frame of k input rows from --sigma (the sd of one row,
// divided by sqrt(k): white between rows) or --noise (the record's sweep at
// k x the row's raw samples), and the output's note saying which; an
// empty FrameNoise without either.
FrameNoise frame_noise_of(const NoiseFlags& f, std::vector<std::string>& notes) {
  if (!f.sigma.empty()) {
    ReadingNoise row{parse_triple("--sigma", f.sigma), std::nullopt};
    if (!f.mag_sigma.empty()) row.mag = parse_triple("--mag-sigma", f.mag_sigma);
    validate(row);
    notes.push_back(fmt::format(
        "standard uncertainties (docs/model.md): the noise of one row sd {:.4g}, {:.4g}, {:.4g} (normalised){}; a "
        "frame of k rows: sd / sqrt(k)",
        row.accel.x, row.accel.y, row.accel.z,
        row.mag ? fmt::format(", magnetometer {:.4g}, {:.4g}, {:.4g}", row.mag->x, row.mag->y, row.mag->z)
                : std::string(", magnetometer noise-free")));
    return [row](std::size_t rows) {
      const double k = 1.0 / std::sqrt(static_cast<double>(std::max<std::size_t>(rows, 1)));
      const auto scaled = [k](const Vec3<double>& v) { return Vec3<double>{v.x * k, v.y * k, v.z * k}; };
      return ReadingNoise{scaled(row.accel), row.mag ? std::optional<Vec3<double>>(scaled(*row.mag)) : std::nullopt};
    };
  }
  if (f.noise.empty()) return {};
  auto record = std::make_shared<const NoiseReport>(read_noise_file(f.noise));
  const std::size_t per_row = f.row_samples ? *f.row_samples : record->average;
  if (per_row == 0) throw ParameterError("row_samples", "at least 1 raw sample per row, not 0");
  const auto noise_of = [record, per_row, file = f.noise](std::size_t rows) {
    rows = std::max<std::size_t>(rows, 1);
    // A frame's raw samples, at most 10^12 (about 500 years at 62.5 Hz).
    constexpr std::size_t kMostSamples = 1'000'000'000'000;
    if (per_row > kMostSamples / rows)
      throw ParameterError("row_samples", fmt::format("{} raw samples per row x {} rows in a frame is more than 10^12 "
                                                      "raw samples",
                                                      per_row, rows));
    const std::size_t n = per_row * rows;
    ReadingNoise r{sigma_for_average(record->accel, n, file).sigma, std::nullopt};
    if (record->mag) r.mag = sigma_for_average(*record->mag, n, file).sigma;
    return r;
  };
  const ReadingNoise one = noise_of(1);
  validate(one);
  notes.push_back(fmt::format(
      "standard uncertainties (docs/model.md): the noise of {} ({} raw samples per row{}): one row sd {:.4g}, "
      "{:.4g}, {:.4g} (normalised); a frame of k rows: the record's sweep at k x {}",
      f.noise, per_row, f.row_samples ? "" : ", the record's N: --row-samples to say otherwise", one.accel.x,
      one.accel.y, one.accel.z, per_row));
  return noise_of;
}

// The table's notes in the output: which table, method and rule; an
// accepted edit; the model's parameters; the limits.
std::vector<std::string> table_notes(const CorrectOptions& o, const Corrector& corrector, InterpolationMethod method) {
  const CalibrationTable& table = corrector.table();
  std::vector<std::string> notes{
      fmt::format("plumb correct: table {} (sensor '{}', source sha256 {}), method {}, below the lowest row {}",
                  o.table, table.sensor_id, table.source_sha256, method_name(method), o.extrapolate)};
  if (!table.accepted_edit.empty()) notes.push_back("warning: " + table.accepted_edit);
  if (const ResidualModel* m = corrector.residual_model())
    notes.push_back(fmt::format(
        "model (docs/model.md): d0 = ({:.4e}, {:.4e}) +- ({:.1e}, {:.1e}), {}; the residual added in {} of "
        "{} rows; below the lowest row the model extrapolates itself",
        m->d0[0], m->d0[1], m->sd(0), m->sd(1),
        m->tilt_fitted
            ? fmt::format("mu = ({:.4e}, {:.4e}) +- ({:.1e}, {:.1e}) rad", m->mu[0], m->mu[1], m->sd(2), m->sd(3))
            : fmt::format("mu not fitted (its test statistic {:.2f} < 5.99, chi-square of 2 degrees of freedom at 5 %)",
                          m->tilt_wald),
        std::count_if(m->rows.begin(), m->rows.end(), [](const ResidualModelRow& r) { return r.gate > 0; }),
        m->rows.size()));
  if (const StandReach* reach = corrector.stand_reach())
    notes.push_back(fmt::format(
        "inclination corrected by the model's offset (every method): in full to the stand's highest row, {:.2f} deg, "
        "{} (docs/method.md, section 6)",
        reach->top_inc_deg(),
        reach->beyond_inc_deg()
            ? fmt::format("fading to none at {:.2f} deg; rows above it are beyond_stand, every angle uncorrected",
                          *reach->beyond_inc_deg())
            : std::string("fading above it, never to none")));
  else
    notes.push_back(corrector.offset_note());
  if (table.limits)
    for (const InclinationVerdict& v : limit_verdicts(*table.limits, table.reference_inc_deg))
      notes.push_back(fmt::format("{}: {} ({})", verdict_range_text(v), verdict_label(v.verdict), v.meaning));
  else
    notes.push_back(
        "no dead-zone bound is known: the table has no limits (run plumb limits); no row is flagged dead_zone");
  return notes;
}

void run_correct(const CorrectOptions& o, OutputScope& outputs) {
  check_noise_pairs(o.noise);
  // The table is the input worked on until the log is opened.
  const CalibrationTable loaded =
      naming_input_on_bad_alloc(o.table, [&] { return load_table(o.table, o.accept_edited_table); });
  const InterpolationMethod method = o.method.empty() ? recorded_default_method(loaded) : parse_method(o.method);
  const CorrectorOptions copt{method, parse_extrapolation(o.extrapolate), o.max_inc_deg};
  const Corrector corrector = naming_input_on_bad_alloc(o.table, [&] { return Corrector(loaded, copt, o.table); });
  LogJob job = log_job(o.log, &corrector.table(), o.table);
  job.corrector = &corrector;
  job.smooth = o.smooth;
  for (std::string& n : table_notes(o, corrector, method)) job.notes.push_back(std::move(n));
  if (o.noise.any() && !corrector.offset_model())
    throw UsageError(
        fmt::format("--noise, --sigma: the calibration's part of the uncertainty is not known without "
                    "the table's residual-error model: {} ({})",
                    corrector.offset_note(), o.table));
  job.noise = frame_noise_of(o.noise, job.notes);
  if (!corrector.table().limits)
    job.messages.push_back("plumb: note: " + o.table +
                           " has no limits: no dead-zone bound is known, rows are not flagged");
  naming_input_on_bad_alloc(o.log.input, [&] { run_log(job, outputs, std::cerr); });
}
}  // namespace

void add_correct(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<CorrectOptions>();
  auto* cmd =
      app.add_subcommand("correct", "Correct inclination and toolface by the table, then azimuth from them (eq. 3)");
  input_file(cmd->add_option("table", o->table, "table JSON from plumb calibrate"))->required();
  add_log_options(*cmd, o->log);
  add_accept_edited_table(*cmd, o->accept_edited_table);
  cmd->add_option("--method", o->method,
                  method_help() +
                      "; default: the table's recorded default (calibrate's cross-validation), spline "
                      "for a table without one");
  cmd->add_option("--smooth", o->smooth,
                  "moving circular mean of tf_corr and azi_corr over M frames (odd; centred; never across a station "
                  "or an empty value), added as tf_corr_smooth_deg, azi_corr_smooth_deg; 1: none")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--extrapolate", o->extrapolate, "rule below the lowest row: inverse_sine, linear_log or hold")
      ->capture_default_str();
  add_noise_options(*cmd, o->noise,
                    {"NOISE.json (plumb noise): the readings' noise, for the standard uncertainties "
                     "inc_corr_sd_deg, tf_corr_sd_deg, azi_corr_sd_deg (the sd of a frame from the record's sweep)",
                     "instead of --noise: accelerometer sd SX,SY,SZ of one input row, normalised (|G| = 1)",
                     "with --sigma: magnetometer sd of one input row, normalised (default: noise-free)",
                     "with --noise: raw samples averaged into each input row (default: the record's N)"});
  cmd->add_option("--max-inc", o->max_inc_deg,
                  "pass every angle through above this inclination, deg (default: toolface above the reference "
                  "row, inclination beyond the stand's reach)");
  cmd->footer(column_help(true) +
              "\nflags: corrected | extrapolated (below the lowest row) | passed_through (above the reference or "
              "--max-inc),\n"
              "beyond_stand (above the stand's reach: every angle uncorrected),\n"
              "plus dead_zone (below theta_lim, eq. 7) and below_min (below theta_min, eq. 9) when the table has "
              "limits,\n"
              "vertical (no toolface), no_magnetic (no azimuth) and null_input (a NULL triad value in a LAS row).\n"
              "inc_corr_sd_deg, tf_corr_sd_deg, azi_corr_sd_deg (with --noise or --sigma): the total standard "
              "uncertainty of each corrected angle, the reading's noise and the calibration's (docs/model.md).\n"
              "LAS FLAG is the sum of the bits listed in ~O (docs/logging.md).");
  cmd->callback([o, &outputs] { run_correct(*o, outputs); });
}

}  // namespace plumb::cli
