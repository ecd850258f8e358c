// plumb/core/evaluation.hpp - validation on check positions between the nodes
// (paper Figs. 6-7; docs/method.md, "7. Validation"): per inclination band,
// the mean and max |dtheta|, |dphi| and |dalpha| against the set values, raw
// and corrected (by one or several methods), their ratio raw / corrected (> 1:
// the correction helps), and the noise limit: the error a perfect correction
// would leave.
//
// The noise limit. A perfect correction removes the tool's systematic error
// and nothing else, so what it leaves at a check position is the toolface
// (azimuth) of the noisy mean reading minus that of the noise-free reading
// at the same position, which carries every systematic error:
//   dtf_limit = wrap(tf(noisy reading) - tf(clean reading)), and so for the
//   inclination and the azimuth.
// Two estimates:
//  * exact, from the clean readings, for simulated check files (the
//    simulator writes the noise-free reading of each position in the
//    columns gx_clean..bz_clean): the same noise draws as the raw and
//    corrected errors, so corrected / limit compares like with like;
//  * expected, from the noise model (eq. (4)), for any check file: at each
//    position's measured inclination and toolface, with the sigma of a mean
//    of that position's raw samples (CheckNoiseModel). Toolface: the mean
//    absolute deviation of the exact projected normal distribution of
//    atan2(x, y) from its noise-free value (plumb/core/noise_model.hpp,
//    projected_normal_spread), valid at any inclination. Inclination: the
//    mean absolute value sqrt(2/pi) sigma_theta of a normal deviate, with
//    sigma_theta^2 = (sx^2 sin^2 phi + sy^2 cos^2 phi) cos^2 theta +
//    sz^2 sin^2 theta to first order (right where theta >> sigma). Azimuth: the
//    Monte Carlo RMS of the model (monte_carlo_point) times sqrt(2/pi),
//    the mean absolute value of a normal deviate - right where the
//    azimuth's noise is normal, sin(theta) / sigma >> 1 (above ~0.05 deg at
//    the paper's sigma; below it this underestimates).
// Band values are the means over the band's positions.
#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/axes.hpp>
#include <plumb/core/base_calibration.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/core/paper.hpp>

namespace plumb {

/// One averaged check position with its set (true) values.
struct CheckPosition {
  std::string station;
  std::size_t line = 0;
  std::optional<long long> tilt;  ///< band index, when the file has a `tilt` column
  Vec3<double> G, B;
  double set_inc_deg = 0, set_tf_deg = 0, set_azi_deg = 0;
  std::size_t rows = 0;                          ///< rows of the file averaged into G, B
  std::optional<double> row_step_s;              ///< the file's median time step between rows of a station (`t`)
  std::optional<Vec3<double>> G_clean, B_clean;  ///< noise-free reading, when the file has the *_clean columns
};

/// Base-calibrates the positions' readings in place, the noise-free ones
/// too (the mean readings: exact for the linear model).
void apply_base(const BaseCalibration& base, std::vector<CheckPosition>& positions);

/// Where the noise of the check readings comes from for the model-based
/// noise limit. Exactly one of `sigma` and `record`.
struct CheckNoiseModel {
  /// Accelerometer sigma per axis of a check position's mean reading
  /// (normalised units, after the positions' own averaging), as --sigma.
  std::optional<Vec3<double>> sigma;
  std::optional<Vec3<double>> mag_sigma;  ///< with `sigma`: the magnetometer's; none = noise-free
  /// A stationary record's characterization (NOISE.json): the sigma of a mean
  /// of N raw samples is its sweep's at N (log-log interpolation between
  /// sweep points; above the last point white noise, sigma ~ 1/sqrt(N), is
  /// assumed - optimistic when the record shows low-frequency noise).
  std::optional<NoiseReport> record;
  /// Raw samples averaged into each row of the check file; unset: the rows'
  /// time step over the record's sample period, else the record's frame N.
  std::optional<std::size_t> row_samples;
  std::size_t mc_samples = paper::model_draws;  ///< Monte Carlo draws per position (azimuth)
  std::uint64_t seed = 1;                       ///< Monte Carlo seed (azimuth)
};

/// The sigma of a mean of `n` >= 1 consecutive raw samples from a triad's
/// sweep, as CheckNoiseModel::record describes; `how` says which rule gave it.
struct AveragedSigma {
  Vec3<double> sigma{};
  std::string how;  ///< "sweep", "interpolated in the sweep" or "white-noise extrapolation from N = ..."
};
/// ParameterError "n" for n = 0; DataError naming `file` for an empty sweep.
AveragedSigma sigma_for_average(const TriadNoise& triad, std::size_t n, const std::string& file);

/// One method's correction of one position.
struct MethodResult {
  double inc_corr_deg = 0, tf_corr_deg = 0, azi_corr_deg = 0;
  double dinc_corr_deg = 0, dtf_corr_deg = 0, dazi_corr_deg = 0;  ///< computed - set (tf, azi wrapped)
  unsigned flags = 0;                                             ///< CorrectionFlag bits
  /// With a CheckNoiseModel: the total standard uncertainty of each
  /// corrected angle (plumb/core/uncertainty.hpp) at the position's sigma, deg.
  std::optional<double> inc_corr_sd_deg, tf_corr_sd_deg, azi_corr_sd_deg;
};

struct CheckResult {
  std::string station;
  double inc_deg = 0, set_inc_deg = 0, set_tf_deg = 0, set_azi_deg = 0;
  double tf_deg = 0, azi_deg = 0;                              ///< computed, raw
  double dinc_raw_deg = 0, dtf_raw_deg = 0, dazi_raw_deg = 0;  ///< computed - set (tf, azi wrapped)
  /// Every method evaluated, in the order given; at least one.
  std::vector<MethodResult> methods;
  /// The first method's correction (the main one).
  const MethodResult& first() const { return methods.front(); }
  /// The noise: noisy minus clean reading, wrapped, deg (clean columns only).
  std::optional<double> dinc_clean_deg, dtf_clean_deg, dazi_clean_deg;
  /// Expected |error| of a perfect correction from the noise model, deg (with a CheckNoiseModel).
  std::optional<double> inc_limit_model_deg, tf_limit_model_deg, azi_limit_model_deg;
  std::size_t samples = 0;  ///< raw samples averaged into the position (with a record)
};

/// Mean and largest |error| of a band, deg.
struct ErrorStats {
  double mean = 0, max = 0;
};

/// One method in one band.
struct MethodBand {
  std::string method;
  ErrorStats inc, tf, azi;                            ///< |corrected - set|
  double inc_ratio = 0, tf_ratio = 0, azi_ratio = 0;  ///< raw mean / corrected mean
  /// corrected mean / noise limit (BandStats::inc_limit_mean, ...)
  std::optional<double> inc_to_limit, tf_to_limit, azi_to_limit;
  /// With a CheckNoiseModel: the fraction of the band's positions whose
  /// |corrected - set| is within one total standard uncertainty (about 0.68
  /// for an honest one), [0, 1].
  std::optional<double> inc_sd_coverage, tf_sd_coverage, azi_sd_coverage;
};

struct BandStats {
  std::string band;  ///< "tilt N" or the inclination range
  std::size_t n = 0;
  double inc_mean_deg = 0;
  double inc_raw_mean = 0, inc_raw_max = 0;  ///< |dtheta| raw, deg
  double tf_raw_mean = 0, tf_raw_max = 0;    ///< |dphi| raw, deg
  double azi_raw_mean = 0, azi_raw_max = 0;  ///< |dalpha| raw, deg
  std::vector<MethodBand> methods;           ///< every method, in the evaluation's order; at least one
  /// The first method's errors (the main one).
  const MethodBand& first() const { return methods.front(); }
  /// The noise limit from the clean readings (|dinc_clean|, |dtf_clean|, |dazi_clean|).
  std::optional<ErrorStats> inc_limit_clean, tf_limit_clean, azi_limit_clean;
  /// The noise limit from the noise model: mean expected |error|.
  std::optional<double> inc_limit_model_mean, tf_limit_model_mean, azi_limit_model_mean;
  /// The limit the ratios use: the clean readings' when known, else the model's.
  std::optional<double> inc_limit_mean, tf_limit_mean, azi_limit_mean;
};

/// The three angles a band and each of its methods hold alike, for code that
/// treats them in turn (the evaluation JSON, the report's tables): the
/// inclination ("inc"), the toolface ("tf") and the azimuth ("azi").
struct EvaluatedAngle {
  const char* prefix;  ///< "inc", "tf", "azi": the keys and columns PREFIX_...
  const char* name;    ///< "inclination", "toolface", "azimuth"
  const char* error;   ///< the error's symbol: "dtheta", "dphi", "dalpha"
  double BandStats::*raw_mean;
  double BandStats::*raw_max;
  std::optional<ErrorStats> BandStats::*limit_clean;
  std::optional<double> BandStats::*limit_model_mean;
  std::optional<double> BandStats::*limit_mean;
  ErrorStats MethodBand::*corrected;
  double MethodBand::*ratio;
  std::optional<double> MethodBand::*to_limit;
  std::optional<double> MethodBand::*sd_coverage;
  double MethodResult::*d_corr_deg;                  ///< a position's corrected - set
  std::optional<double> MethodResult::*corr_sd_deg;  ///< its total standard uncertainty
};
inline constexpr std::array<EvaluatedAngle, 3> evaluated_angles{{
    {"inc", "inclination", "dtheta", &BandStats::inc_raw_mean, &BandStats::inc_raw_max, &BandStats::inc_limit_clean,
     &BandStats::inc_limit_model_mean, &BandStats::inc_limit_mean, &MethodBand::inc, &MethodBand::inc_ratio,
     &MethodBand::inc_to_limit, &MethodBand::inc_sd_coverage, &MethodResult::dinc_corr_deg,
     &MethodResult::inc_corr_sd_deg},
    {"tf", "toolface", "dphi", &BandStats::tf_raw_mean, &BandStats::tf_raw_max, &BandStats::tf_limit_clean,
     &BandStats::tf_limit_model_mean, &BandStats::tf_limit_mean, &MethodBand::tf, &MethodBand::tf_ratio,
     &MethodBand::tf_to_limit, &MethodBand::tf_sd_coverage, &MethodResult::dtf_corr_deg, &MethodResult::tf_corr_sd_deg},
    {"azi", "azimuth", "dalpha", &BandStats::azi_raw_mean, &BandStats::azi_raw_max, &BandStats::azi_limit_clean,
     &BandStats::azi_limit_model_mean, &BandStats::azi_limit_mean, &MethodBand::azi, &MethodBand::azi_ratio,
     &MethodBand::azi_to_limit, &MethodBand::azi_sd_coverage, &MethodResult::dazi_corr_deg,
     &MethodResult::azi_corr_sd_deg},
}};

struct Evaluation {
  std::vector<CheckResult> positions;
  std::vector<BandStats> bands;      ///< descending inclination, as the paper's panels
  std::vector<std::string> methods;  ///< names of the methods, in order
  bool has_clean = false;            ///< the check file had clean readings
  /// How the model's sigma was obtained, e.g. "100 raw samples per position
  /// (100 rows x 1, row step 0.016 s / period 0.016 s); sigma from the sweep
  /// at N = 100: 1.27e-4, ...". Empty without a CheckNoiseModel.
  std::string noise_model_note;
};

/// A corrector and the name it is reported under.
struct NamedCorrector {
  std::string method;
  const Corrector* corrector = nullptr;
};

/// Corrects every check position by each corrector and gathers the band
/// statistics. Bands are the `tilt` values when given; otherwise positions
/// are sorted by computed inclination and a new band starts where the
/// inclination exceeds the band's first by more than 25 %. Each position is
/// corrected by Corrector::correct_reading. A reading without toolface
/// (vertical) or azimuth is a DataError naming `file` and its line; where
/// eq. (3) has no azimuth at the corrected toolface alone, azi_corr is the
/// raw azimuth. The noise limit from the clean readings when the positions
/// have them; from the model with `noise`. ParameterError "correctors" when
/// none is given.
Evaluation evaluate_checks(const std::vector<CheckPosition>& checks, const std::vector<NamedCorrector>& correctors,
                           const std::string& file, const std::optional<CheckNoiseModel>& noise = std::nullopt);
/// One corrector, named by its method.
Evaluation evaluate_checks(const std::vector<CheckPosition>& checks, const Corrector& corrector,
                           const std::string& file, const std::optional<CheckNoiseModel>& noise = std::nullopt);

/// What evaluate_methods needs besides the table, the methods and the checks.
struct MethodEvaluationOptions {
  Extrapolation below = Extrapolation::inverse_sine;  ///< every method's rule below the lowest row
  std::string table_file;                             ///< named when a method cannot be built
  std::string check_file;                             ///< named when a check position cannot be evaluated
  std::optional<CheckNoiseModel> noise;               ///< the noise limit from the noise model
  /// A method after the first that cannot be built on the table (the model
  /// on a table it cannot be fitted to) is left out and said in
  /// MethodEvaluation::not_built; without it, and always for the first
  /// method, that is the DataError of the Corrector.
  bool skip_unbuildable = false;
};

/// A method left out of an evaluation, and why.
struct UnbuiltMethod {
  std::string method;
  std::string why;  ///< the Corrector's DataError message
};

struct MethodEvaluation {
  Evaluation evaluation;
  std::vector<UnbuiltMethod> not_built;
};

/// Builds a Corrector for each method of `which` (the first is the main one) and
/// evaluates the checks with all of them (evaluate_checks). It owns the
/// correctors: nothing the caller must keep alive.
MethodEvaluation evaluate_methods(const CalibrationTable& table, const std::vector<InterpolationMethod>& which,
                                  const std::vector<CheckPosition>& checks, const MethodEvaluationOptions& options);

}  // namespace plumb
