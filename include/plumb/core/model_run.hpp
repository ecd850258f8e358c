// plumb/core/model_run.hpp - one run of the noise model over inclinations, in
// degrees (what `plumb model` prints and writes, and what the report's
// Figs. 1, 2 and 4 draw), and its JSON document, `plumb model --json`
// (written and read only here; docs/formats.md, "Noise model outputs").
//
// Each row holds, for one inclination, the spreads of toolface, inclination
// and azimuth averaged over the toolface grid (the paper's <sigma_phi>,
// <sigma_theta>; plumb/core/noise_model.hpp defines them). The primary columns
// come from the Monte Carlo (methods monte_carlo and both) or from the
// analytic model (method analytic); further columns depend on the method.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <plumb/core/noise_model.hpp>

namespace plumb {

/// Which models a run uses.
enum class ModelMethod {
  monte_carlo,  ///< "mc": the Monte Carlo fills the primary columns
  analytic,     ///< "analytic": the analytic model fills them, plus its closed form and first order
  both,         ///< "both": Monte Carlo primary columns, the analytic ones beside them
};

/// "mc", "analytic" or "both".
const char* model_method_name(ModelMethod method);
/// The method named `name`; ParameterError("method") for any other name.
ModelMethod parse_model_method(const std::string& name);

/// One inclination of a run, deg. A value that is not finite (first order at
/// inclination 0, which is infinite) is empty.
struct ModelRunRow {
  double inc_deg = 0;
  // Primary columns, every method.
  std::optional<double> sigma_tf_deg;    ///< RMS wrapped toolface deviation from its circular mean
  std::optional<double> sigma_inc_deg;   ///< sd of the inclination
  std::optional<double> sigma_azi_deg;   ///< as sigma_tf, for the azimuth
  std::optional<double> circ_sd_tf_deg;  ///< sqrt(-2 ln R) of the toolface
  // Method both: the analytic model's toolface beside the Monte Carlo.
  std::optional<double> sigma_tf_analytic_deg, circ_sd_tf_analytic_deg;
  // Methods analytic and both.
  std::optional<double> circ_sd_tf_closed_deg, sigma_tf_first_order_deg;
  // Method both.
  std::optional<double> sigma_inc_first_order_deg, sigma_azi_first_order_deg;
  bool operator==(const ModelRunRow&) const = default;
};

struct ModelRun {
  ModelMethod method = ModelMethod::monte_carlo;
  /// As run; `threads` does not change the result and is not stored in the file.
  ModelOptions options;
  std::vector<ModelRunRow> rows;  ///< in the order of the inclinations asked for
  /// Mean of sigma_inc_deg over the rows (paper Fig. 2: 7.07e-3 deg); empty
  /// when a row's sigma_inc_deg is.
  std::optional<double> mean_sigma_inc_deg;
};

/// Runs the model with `options` at every inclination of `inc_deg` (deg, in
/// [0, 180]). ParameterError or UsageError on bad options (validate()).
ModelRun run_model(const ModelOptions& options, ModelMethod method, const std::vector<double>& inc_deg);

/// A value column of a run's rows (inc_deg comes first and is not one).
struct ModelColumn {
  const char* name;  ///< CSV header and JSON key, e.g. "sigma_tf_deg"
  std::optional<double> ModelRunRow::*value;
};
/// The value columns a method writes, in their order (docs/formats.md).
std::vector<ModelColumn> model_columns(ModelMethod method);

}  // namespace plumb
