// plumb/core/calibration.hpp - the whole calibration of a stand, as
// `plumb calibrate` records it: the table of toolface errors (eq. 5),
// checked for every interpolator, the residual-error model fitted to it
// (docs/model.md), the method's limits when the noise is given (eq. 7, 9)
// and the default method chosen by every method's cross-validation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/method.hpp>

namespace plumb {

/// The noise the limits are computed with (noise_limits, plumb/core/limits.hpp).
struct CalibrationNoise {
  Vec3<double> sigma{};         ///< accelerometer noise sd per axis, normalised
  Vec3<double> mu{};            ///< noise mean per axis, normalised
  double inc_accuracy_deg = 0;  ///< the tool's permitted absolute inclination error, deg
};

struct CalibrationOptions {
  TableOptions table;
  /// The rule below the lowest row for the cross-validation.
  Extrapolation below = Extrapolation::inverse_sine;
  std::optional<CalibrationNoise> limits;  ///< none: the table has no limits
  /// The base calibration of the tool (docs/base.md): applied to the
  /// positions first (apply_base) and recorded in the table, whose users
  /// apply it to every reading; none: the positions as given.
  std::optional<TableBase> base;
};

struct Calibration {
  CalibrationTable table;  ///< with its model (when it can be fitted), limits and default method
  MethodComparison comparison;
};

/// The calibration of `positions` (with options.base, base-calibrated first): build_table, check_interpolable,
/// fit_residual_model, noise_limits (with options.limits) and
/// compare_methods. DataError naming `file` for a set of positions that
/// makes no table every method can use; ParameterError for bad options.
/// The table's source_sha256 is the caller's (the stand file's digest).
Calibration calibrate(const std::vector<StandPosition>& positions, const CalibrationOptions& options,
                      const std::string& file);

}  // namespace plumb
