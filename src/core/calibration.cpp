#include <plumb/core/calibration.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/residual_fit.hpp>

namespace plumb {

Calibration calibrate(const std::vector<StandPosition>& positions, const CalibrationOptions& options,
                      const std::string& file) {
  std::vector<StandPosition> calibrated;
  if (options.base) {
    calibrated = positions;
    apply_base(options.base->calibration, calibrated);
  }
  CalibrationTable table = build_table(options.base ? calibrated : positions, options.table, file);
  table.base = options.base;
  // A table every command can use: the interpolators correct, evaluate and
  // export build (a triangle folded by the stand's toolfaces, ...).
  check_interpolable(table, file);
  table.model = fit_residual_model(table);  // the residual-error model (docs/model.md); empty when undetermined
  if (options.limits)
    table.limits = noise_limits(table, options.limits->sigma, options.limits->mu, options.limits->inc_accuracy_deg);
  // Every method's leave-out cross-validation, and the default it gives (plumb/core/cross_validation.hpp).
  MethodComparison comparison = compare_methods(table, options.below);
  table.default_method = comparison.default_method;
  return {std::move(table), std::move(comparison)};
}

}  // namespace plumb
