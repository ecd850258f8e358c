// plumb/report/calibration_report.hpp - the calibration report of one tool
// (docs/report.md): the paper's Figs. 1-7 redrawn from the lab's own data -
// the table (plumb calibrate + limits), the noise (plumb noise), the stand
// file, the check file and the noise model (plumb model, or a seeded Monte
// Carlo run here) - with tables of the noise figures, the limits, the table
// itself and the evaluation; beyond the paper, the residual-error model the
// table stores against the table row by row with its parameters, the
// cross-validation of every method with the default, and every method
// against the noise limit. `plumb demo` and
// `plumb report` both make it, so a real stand gets the same report as the
// virtual one.
//
// Two steps: load_calibration_report_data reads the files into objects;
// build_calibration_report makes the report of those objects. The builder
// calls one function per figure and per table (declared below), each given
// what it shows.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <plumb/core/axes.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/model_run.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/core/specification.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/report/report.hpp>

namespace plumb {

/// Spread of the raw-sample toolface at one stand position, with the
/// position's mean orientation (Fig. 3, "measured").
struct StandSpread {
  double inc_deg = 0, tf_deg = 0;  ///< of the position's mean reading
  double sigma_tf_deg = 0;         ///< RMS toolface deviation of its rows from their circular mean
  std::size_t samples = 0;         ///< rows of the position
};

struct StandSpreads {
  std::vector<StandSpread> positions;  ///< stations with at least 8 rows, in order of first appearance
  std::optional<double> row_step_s;    ///< median time step between rows of a station (from `t`)
};

/// Reads a stand file (read_stand_rows: the stand reader of plumb calibrate,
/// with `axes`) into the toolface spread per station. DataError naming the
/// file and the line.
StandSpreads read_stand_spreads(std::istream& in, const std::string& name, const AxisMap& axes = {});

// ---- Loading

/// The files a report is made from.
struct CalibrationReportFiles {
  std::string table_path;            ///< table JSON (with limits, ideally)
  std::string noise_path;            ///< NOISE.json of plumb noise
  std::string stand_path;            ///< the stand CSV the table came from (Fig. 3)
  std::string check_path;            ///< check CSV with set values (Figs. 6-7)
  std::string model_path;            ///< plumb model --json output (Figs. 1, 2, 4); empty: the builder runs the model
  bool accept_edited_table = false;  ///< read a table whose content digest does not match (TableReadOptions)
  AxisMap axes;                      ///< the axis mapping of the stand and the check file (--axes)
  /// plumb evaluate --json output on the check file (its methods, the
  /// report's among them), shown instead of evaluating here; with
  /// positions_path. Empty: the builder evaluates the check positions.
  std::string evaluation_path;
  /// plumb evaluate -o output on the check file by the report's method (Figs. 6-7); with evaluation_path.
  std::string positions_path;
};

/// What a report shows, loaded; each with the name of the file it came from,
/// for the report's text and errors.
struct CalibrationReportData {
  CalibrationTable table;
  std::string table_file;
  std::string table_warning;  ///< TableFile::warning: an accepted edit, or no content digest
  NoiseReport noise;
  std::string noise_file;
  StandSpreads stand;
  std::vector<CheckPosition> checks;
  std::string check_file;
  std::optional<ModelRun> model;  ///< none: the builder runs the model
  std::string model_file;
  /// The evaluation evaluate wrote: the bands of every method of the
  /// evaluation file, the positions of the positions file (each with the one
  /// method that file has). None: the builder evaluates the check positions.
  std::optional<Evaluation> evaluation;
  std::string evaluation_file, positions_file;
};

/// Reads every file (DataError naming the file on bad data), the table with
/// its content digest checked (read_table_file) and the stand file against
/// the table's made.source_sha256 (check_table_source). With an evaluation
/// file, the positions file must hold the check file's positions (the same
/// stations with the same set values, in its order) and as many as the
/// evaluation's bands (DataError naming the positions file, or the
/// evaluation file); ParameterError "positions_path" (or "evaluation_path")
/// when one of the two is given without the other.
CalibrationReportData load_calibration_report_data(const CalibrationReportFiles& files);

// ---- Building

struct CalibrationReportOptions {
  /// The method of Figs. 5-7 and the band table; empty: the table's recorded
  /// default (recorded_default_method: calibrate's cross-validation, spline
  /// for a table without one). Every other method is evaluated beside it.
  std::optional<InterpolationMethod> method;
  Extrapolation below = Extrapolation::inverse_sine;
  std::uint64_t seed = 1;                       ///< Monte Carlo seed of the noise model figures
  std::size_t mc_samples = paper::model_draws;  ///< draws per (inc, tf) point
  std::string made_by;                          ///< the command line that made the artifacts, shown in the report
  /// The lab's facts for the certificate, each given one over the table's own (CalibrationTable::lab).
  LabFacts lab;
  /// The specification the certificate checks the check positions against (empty: none).
  std::vector<SpecItem> spec;
};

struct CalibrationReport {
  report::Report report;
  /// The evaluation shown (Figs. 6-7, band table): the report's method first,
  /// then every other method of the method table that can be built (or, from
  /// an evaluation file, every other method it has, in its order).
  Evaluation evaluation;
  InterpolationMethod method = InterpolationMethod::spline;  ///< the report's method (options or the table's default)
};

/// The report of `data`: the noise section (Figs. 1-3, noise table), the
/// table section (Figs. 4-5, limits, table), the model section (the fitted
/// residual-error model against the table row by row, its parameters, the
/// cross-validation of every method and the default; or the sentence "no
/// model in this table"), the validation section (Figs. 6-7, band table,
/// every method against the noise limit). DataError when the data cannot make it
/// (a model with fewer than two inclinations, a noise sweep without the
/// stand rows' N, a table that cannot be interpolated, an evaluation read
/// without the report's method, or whose positions are not of that method,
/// ...).
CalibrationReport build_calibration_report(const CalibrationReportData& data, const CalibrationReportOptions& options);

// ---- The parts, one function per figure and per table

/// The noise model's curves over inclination (Figs. 1, 2 and 4).
struct NoiseCurves {
  std::vector<double> inc_deg;        ///< > 0, increasing
  std::vector<double> sigma_tf_deg;   ///< the model (Monte Carlo, or plumb model's primary column)
  std::vector<double> sigma_inc_deg;  ///< likewise
  std::vector<double> first_order_tf_deg, first_order_inc_deg;  ///< first order at the same inclinations
  /// The exact projected-normal toolface spread where the toolface is poorly
  /// defined (sin(theta)/sigma < 50; above, it equals first order).
  std::vector<double> exact_inc_deg, exact_tf_deg;
  double mean_sigma_inc_deg = 0;  ///< mean of sigma_inc_deg
  std::string source;             ///< how the model curve was made, for the text
  /// sigma_tf at any inclination: log-log interpolation, held beyond the ends.
  double sigma_tf_at(double inc_deg) const;
};

/// The curves of a model run with the noise `model` (its sigma and toolface
/// grid give the first-order and exact curves). DataError naming `file`
/// when the run has fewer than two inclinations, inclinations that are not
/// > 0 and increasing, or an empty or non-positive sigma_tf_deg or
/// sigma_inc_deg.
NoiseCurves noise_curves(const ModelRun& run, const ModelOptions& model, const std::string& file, std::string source);

/// Fig. 1: toolface noise against inclination (Monte Carlo, first order, exact).
report::Figure toolface_noise_figure(const NoiseCurves& curves);
/// Fig. 2: inclination noise against inclination, with the paper's
/// <sigma_theta> (paper::mean_sigma_inc_deg).
report::Figure inclination_noise_figure(const NoiseCurves& curves);

/// Fig. 3's data: the measured toolface spread of each stand position and
/// the Monte Carlo model's at the same inclination and toolface, with the
/// sigmas the noise record gives for frames of the stand rows' N.
struct StandSpreadComparison {
  std::size_t rows_average = 0;  ///< N of the stand's rows
  Vec3<double> sigma{};          ///< the noise sigmas for that N
  std::vector<double> inc_deg, measured_deg, model_deg;
  double mean_ratio = 0;  ///< mean of measured / model
};
/// N of the stand rows from their time step and the record's sample period
/// (else the noise file's own N); the sigmas from the noise record's sweep
/// (DataError naming `noise_file` when it has no entry for that N).
StandSpreadComparison compare_stand_spreads(const StandSpreads& stand, const NoiseReport& noise,
                                            const ModelOptions& model, const std::string& noise_file);
/// Fig. 3: measured against model toolface spread per stand position.
report::Figure stand_spread_figure(const StandSpreadComparison& comparison);

/// The accelerometer's noise figures, one row per axis.
report::Table noise_table(const TriadNoise& accelerometer);

/// Fig. 4: P_max of the table (rows, and interpolated) against 4 sigma_tf of
/// the model, theta_lim and theta_min marked when the table has limits.
report::Figure pmax_figure(const CalibrationTable& table, const NoiseCurves& curves);
/// Fig. 5: the interpolant's toolface error surface dphi(inc, tf) with the nodes.
report::SurfaceFigure error_surface_figure(const CalibrationTable& table, const Corrector& corrector,
                                           InterpolationMethod method);
/// The limits of the method (or a row saying they are not known).
report::Table limits_table(const std::optional<MethodLimits>& limits);
/// The table itself: dphi per roll position, P_max per row.
report::Table table_table(const CalibrationTable& table);
/// Leave-out cross-validation of every method and of the model alone
/// (compare_methods), with the score that ranks them; `default_method` is
/// marked.
report::Table cross_validation_table(const MethodComparison& comparison, const std::string& default_method);

// ---- The model section (plumb/core/residual_model.hpp, docs/model.md)

/// The fitted model against the table, one panel per table row in the
/// table's order: the nodes' dphi_ij against their toolface, and the model's
/// prediction e_model(ref) - e_model(row) as a curve over toolface at the
/// row's inclination (the reference reading taken at the same true toolface
/// as the model gives it). The reference row's panel draws its own error
/// e_model(ref), which eq. (5) copies into every row and the model removes.
report::Figure model_rows_figure(const CalibrationTable& table, const ResidualModel& model);
/// Per row: the table's rms dphi, the fit's rms and assumed sigma, the
/// residual rms after the model, its leave-out rms and its gate.
report::Table model_rows_table(const CalibrationTable& table, const ResidualModel& model);
/// The parameters d0, mu, b = d0 - mu with standard uncertainties, in
/// normalized units and as the toolface harmonic they make at the reference
/// inclination (deg).
report::Table model_parameters_table(const CalibrationTable& table, const ResidualModel& model);
/// The fit: correlation of d0 and mu, condition numbers, dof, weighting,
/// whether mu was kept by its test, and the reference row's own error the
/// model removes (mean and largest |e_model| over toolface, deg).
report::Table model_fit_table(const CalibrationTable& table, const ResidualModel& model);
/// The reference row's own error by the model: mean and largest |e_model|
/// over a 1-deg grid of toolface at the reference inclination, deg.
struct ReferenceError {
  double mean_deg = 0, max_deg = 0;
};
ReferenceError reference_row_error(const CalibrationTable& table, const ResidualModel& model);

/// Fig. 6: |dphi| raw and corrected against the set toolface, one panel per band.
report::Figure toolface_gain_figure(const Evaluation& evaluation);
/// Fig. 7: mean |dalpha| raw and corrected against inclination, one panel per set azimuth.
report::Figure azimuth_gain_figure(const Evaluation& evaluation);
/// The errors of one angle per band of `method` (id tab-eval-PREFIX).
report::Table band_table(const Evaluation& evaluation, InterpolationMethod method, const EvaluatedAngle& angle);
/// Every evaluated method's corrected mean error of one angle per band
/// against the noise limit (id tab-methods-PREFIX); the first method of the
/// evaluation is the report's.
report::Table methods_table(const Evaluation& evaluation, const std::string& default_method,
                            const EvaluatedAngle& angle);
/// The same as a figure: for each angle, mean |error| per band, raw, every
/// method and the noise limit, against inclination, and each method's
/// corrected / limit.
report::Figure methods_figure(const Evaluation& evaluation, const std::string& default_method);

}  // namespace plumb
