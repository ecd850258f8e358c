// plumb/core/limits.hpp - how far down the correction holds (paper eq. 7-9;
// docs/method.md).
//
//  * Dead zone, eq. (7): theta_lim = |dtheta_abs| + 2 sigma_theta, with
//    dtheta_abs the tool's permitted absolute inclination error (passport)
//    and sigma_theta the noise of the computed inclination (noise model).
//  * Applicability, eq. (8)-(9): the correction is meaningful while
//    P_max(theta) >= 4 sigma_phi(theta); theta_min solves equality. P_max is
//    interpolated over the table's rows; sigma_phi comes from the noise model.
//
// P_max between rows: Hyman-limited makima spline in ln(theta) through the
// rows' (theta_i, P_max_i) (monotone data stay monotone, no overshoot).
// Below the lowest row (the paper's theta_min = 0.106 deg lies below its
// lowest row, 0.25 deg): P = a + c / sin(theta) through the two lowest rows,
// the form of the toolface error of a residual transverse bias; capped at
// 180 deg, the largest possible wrapped error. Above the reference row P = 0.
//
// With a residual-error model in the table (plumb/core/residual_model.hpp,
// docs/model.md) the same noise curve sigma_phi(theta) also gives
//  * eq. (9) from the model: theta where the model's largest correction
//    P_model(theta) = max over toolface |e_model| equals 4 sigma_phi;
//  * how far below the lowest row the model's extrapolation holds: the
//    inclination where its uncertainty (largest over toolface, from the
//    parameters' covariance) reaches sigma_phi;
//  * the residual the model misses, max_j |r_ij| / (4 sigma_phi(theta_i)),
//    largest over the rows.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/hermite.hpp>

namespace plumb {

/// P_max(theta) of a table, deg, as described above.
class PmaxCurve {
 public:
  explicit PmaxCurve(const CalibrationTable& table);
  double operator()(double inc_deg) const;

 private:
  MakimaSpline spline_;   // P_max over u = ln(inc_deg), rows' nodes
  double a_ = 0, c_ = 0;  // P = a + c / sin(theta) below the lowest row
  double u_low_ = 0, u_high_ = 0;
};

struct LimitsResult {
  double inc_lim_deg = 0;               ///< eq. (7)
  std::optional<double> inc_min_deg;    ///< eq. (9), the lower crossing
  std::optional<double> inc_upper_deg;  ///< where P_max falls below 4 sigma_phi again (eq. 8 fails above)
  std::string note;                     ///< how inc_min was found, or why there is none
};

/// The limits of a model's correction (above) with the noise curve
/// `sigma_tf_deg(inc_deg)`, searched on a log grid from `search_from_deg` up
/// to the reference inclination (eq. 9) or the lowest row (extrapolation)
/// and refined by bisection to 1e-6 relative.
ModelLimits model_limits(const CalibrationTable& table, const ResidualModel& model,
                         const std::function<double(double)>& sigma_tf_deg, double search_from_deg = 0.01);

/// Eq. (7): |inc_accuracy_deg| + 2 sigma_inc_deg.
double dead_zone_deg(double inc_accuracy_deg, double sigma_inc_deg);

/// Eq. (7) and (9). `sigma_tf_deg(inc_deg)` is the noise model's toolface
/// spread (deg) averaged over toolface. The crossing is searched on a log
/// grid from `search_from_deg` up to the reference inclination and refined by
/// bisection to 1e-6 relative. ParameterError("inc_accuracy_deg") when
/// inc_accuracy_deg is not in [0, 10] deg.
/// ParameterError "inc_accuracy_deg" unless the permitted inclination error
/// is in [0, 10] deg (method_limits' check, for a caller that checks first).
void validate_inc_accuracy(double inc_accuracy_deg);

LimitsResult method_limits(const CalibrationTable& table, double inc_accuracy_deg, double sigma_inc_deg,
                           const std::function<double(double)>& sigma_tf_deg, double search_from_deg = 0.01);

/// Eq. (7) and (9) from per-axis noise figures (normalised units, after the
/// averaging used in the field) with the analytic noise model
/// (noise_model.hpp: exact projected-normal toolface spread, averaged over
/// toolface every 10 deg; first order where sin(theta)/sigma > 50, where the
/// two agree to < 0.05 %). sigma_theta of eq. (7) is the model's first-order
/// inclination spread averaged over 20 inclinations spread evenly from the
/// lowest to the reference row (it is flat there: paper Fig. 2). sigma_phi
/// for eq. (9) is tabulated on 121 log-spaced inclinations from
/// `search_from_deg` to the reference and interpolated log-log. With a model
/// in the table, its limits too (model_limits, the same sigma_phi).
MethodLimits noise_limits(const CalibrationTable& table, const Vec3<double>& sigma, const Vec3<double>& mu,
                          double inc_accuracy_deg, double search_from_deg = 0.01);

/// What the correction does over a range of inclination, in plain words.
enum class Verdict {
  dead_zone,     ///< below theta_lim: the inclination is within its own error; no angle to trust
  below_noise,   ///< the table's largest error is below a frame's noise: the correction changes little
  helps,         ///< the table's error is above a frame's noise: the correction removes it
  beyond_stand,  ///< above the stand's top row: the stand measured nothing there
};
/// "dead zone", "correction within the noise", "correction helps", "beyond the stand".
const char* verdict_label(Verdict v);

/// One range of inclination and its verdict.
struct InclinationVerdict {
  double from_deg = 0;           ///< lower end (0 for the first range)
  std::optional<double> to_deg;  ///< upper end; none for the last range (up to horizontal)
  Verdict verdict = Verdict::dead_zone;
  std::string meaning;  ///< one plain sentence: what a user does with the angles there
};

/// The limits as one verdict per inclination range, in increasing
/// inclination, ranges that touch and do not overlap: below theta_lim the
/// dead zone; above it the correction helps where P_max >= 4 sigma_phi
/// (from theta_min when that lies above theta_lim, up to where eq. (8)
/// fails again, else to the stand's top row `reference_inc_deg`), is within
/// the noise where P_max < 4 sigma_phi, and above `reference_inc_deg` the
/// range is beyond the stand.
std::vector<InclinationVerdict> limit_verdicts(const MethodLimits& limits, double reference_inc_deg);
/// A verdict's range: "below 0.1643 deg", "0.1643 to 5.121 deg", "above 15.98 deg" (4 significant digits).
std::string verdict_range_text(const InclinationVerdict& v);

}  // namespace plumb
