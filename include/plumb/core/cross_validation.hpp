// plumb/core/cross_validation.hpp - how well each correction method predicts the
// table from the table itself, without extra check positions, and the method
// `calibrate` records as the tool's default (docs/method.md, sections 3 and 6).
//
// A node grid needs the same roll positions in every row, so single nodes
// cannot be left out; two leave-out schemes keep the grid whole:
//  * roll out: drop roll position j from every row, predict the dropped nodes
//    of the non-reference rows from the rest (tests interpolation in toolface
//    at twice the roll spacing: a pessimistic bound);
//  * row out: drop an interior row i (0 < i < R-1), predict its nodes from
//    the rows around it (tests interpolation in inclination at twice the
//    spacing). The lowest and the reference rows are kept: leaving them out
//    would test extrapolation.
// What is predicted is the table's own quantity, dphi_ij = wrap(phi_ref_j -
// phi_ij) (eq. 5): for the interpolators their value at the left-out node;
// for the model method (model + its residual, plumb/core/residual_model.hpp) and
// the model alone, the model refitted to the kept nodes, e_model(ref_j) -
// e_model(ij) (+ the residual's interpolation).
//
// The methods are ranked by one score: the rms, over both schemes, of the
// prediction error times sin(theta_ij). A node's toolface noise goes as
// sigma / sin(theta) (eq. 4 through eq. 1), so without the factor the lowest
// row's noise (about 0.5 deg at 0.25 deg for a 100-frame stand) would decide
// alone; with it every row counts on the one scale of the transverse noise.
//
// The default. A cross-validation of dphi cannot see what the model adds: its
// correction also removes the reference row's own error (eq. 5 takes the
// toolface read at the reference inclination as true), and dphi is relative to
// that row. So the model is preferred whenever it DESCRIBES the table - its
// prediction alone, without the residual, within model_adequacy_ratio of the
// best interpolator's - even where its score ties or trails by that much.
// Where it predicts worse than that, it lacks a term the data have, its
// estimate of the reference row's error cannot be trusted, and the default
// falls back to the interpolator with the best score. A table too small to
// leave anything out (fewer than 4 rolls and 3 rows), or one the model cannot
// be fitted to, keeps the best interpolator (spline when nothing can be
// cross-validated), and the reason says so.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>

namespace plumb {

struct LeaveOutStats {
  std::size_t n = 0;          ///< predicted nodes
  double rms_deg = 0;         ///< RMS of predicted - tabulated dphi
  double max_abs_deg = 0;     ///< largest |predicted - tabulated|
  double rms_scaled_deg = 0;  ///< RMS of (predicted - tabulated) x sin(theta_ij), deg
};

struct CrossValidation {
  LeaveOutStats roll_out, row_out;
  /// The score that ranks methods: RMS of (predicted - tabulated) x
  /// sin(theta_ij) over the predictions of both schemes together, deg.
  double score_deg() const;
};

/// Both schemes for one method (extrapolation rule `below`). For the model
/// method the model is refitted to every reduced table; empty when a reduced
/// table cannot be interpolated or fitted, with the reason in `why_not` when
/// given.
std::optional<CrossValidation> cross_validate(const CalibrationTable& table, InterpolationMethod method,
                                              Extrapolation below, std::string* why_not = nullptr);

/// Both schemes for the physical model alone (plumb/core/residual_model.hpp),
/// fitted to the kept nodes, without the interpolation of its residual: the
/// test whether the model describes the data. Empty, with the reason in
/// `why_not`, when a table cannot be fitted.
std::optional<CrossValidation> cross_validate_model_only(const CalibrationTable& table, std::string* why_not = nullptr);

/// The model describes the table when its prediction alone scores at most
/// this times the best interpolator's score. Measured (docs/accuracy.md,
/// 22 simulated tables each): 0.50-0.90 for sensors within the model, 100-frame
/// and one-frame stands; 1.30-1.50 for a transverse nonlinearity it lacks with
/// 100-frame stands (0.94-1.19 with one-frame stands, whose node noise hides it).
inline constexpr double model_adequacy_ratio = 1.1;

/// Every method's cross-validation and the default chosen from them.
struct MethodComparison {
  std::vector<std::pair<InterpolationMethod, CrossValidation>> methods;  ///< those that could be built
  std::optional<CrossValidation> model_only;                             ///< empty: the model cannot be fitted
  std::string model_note;                                                ///< why not, when empty
  DefaultMethod default_method;                                          ///< the choice and its reason
};

/// Runs every method of the method table (plumb/core/method.hpp) and the model alone, and chooses
/// the default as the file comment says.
MethodComparison compare_methods(const CalibrationTable& table, Extrapolation below);

/// The method to correct with when none is asked for: the table's recorded
/// default (`calibrate`), or spline - the default before tables recorded one -
/// for a table without it.
InterpolationMethod recorded_default_method(const CalibrationTable& table);

}  // namespace plumb
