// plumb/core/residual_fit.hpp - the residual-error model fitted to a
// calibration table, and the table's residual after it (docs/model.md). The
// model itself is plumb/core/residual_model.hpp.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/node_grid.hpp>
#include <plumb/core/residual_model.hpp>

namespace plumb {

struct ModelFitOptions {
  ModelWeighting weighting = ModelWeighting::two_term;
  TiltTerm tilt = TiltTerm::automatic;
  std::size_t max_iterations = 50;  ///< Gauss-Newton steps per weighting pass
  std::size_t weight_passes = 5;    ///< re-estimations of the variance (feasible GLS)
};

/// Fits the model to a table (every row, the reference included). Returns
/// empty, and says why in `why_not` when given, when the table cannot
/// determine it: rows that do not share their roll positions, fewer degrees
/// of freedom than 1, a singular normal matrix, or a fit that does not
/// converge.
std::optional<ResidualModel> fit_residual_model(const CalibrationTable& table, const ModelFitOptions& options = {},
                                                std::string* why_not = nullptr);

/// r_ij = dphi_ij - [e_model(ref_j) - e_model(ij)], deg, row by row as the
/// table (0 on the reference row). A node the model cannot place (its
/// reading at delta) gets r = dphi.
std::vector<std::vector<double>> table_residuals(const CalibrationTable& table, const ResidualModel& model);

/// The node grid of the gated residual, k_i r_ij (deg), for the correction's
/// interpolator. DataError (file "", line 0) as NodeGrid for a table that
/// cannot be interpolated.
NodeGrid residual_grid(const CalibrationTable& table, const ResidualModel& model);

}  // namespace plumb
