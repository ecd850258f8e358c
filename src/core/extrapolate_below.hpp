// Internal: the Extrapolation rules below the lowest row, applied for both
// the triangulation and the spline surface by their shared core
// (RowLocator::evaluate, core/row_locator.hpp; the rules: plumb/core/node_grid.hpp
// and docs/interpolation.md).
#pragma once

#include <cmath>

#include <plumb/core/node_grid.hpp>

namespace plumb::detail {

/// Value at (theta, u = ln theta) below the lowest row from the two lowest
/// rows' points (u0, v0), (u1, v1) at the query phi, u0 < u1. Every rule
/// returns v0 at u = u0 (continuity with the interior).
inline double extrapolate_below(Extrapolation rule, double theta_rad, double u, double u0, double v0, double u1,
                                double v1) noexcept {
  switch (rule) {
    case Extrapolation::hold:
      return v0;
    case Extrapolation::linear_log:
      return v0 + (v1 - v0) * ((u - u0) / (u1 - u0));
    case Extrapolation::inverse_sine: {
      // v = a + c q with q = 1 / sin(theta) through both rows exactly:
      // c = (v0 - v1) / (q0 - q1), v = v0 + c (q - q0).
      const double q0 = 1.0 / std::sin(std::exp(u0));
      const double q1 = 1.0 / std::sin(std::exp(u1));
      const double q = 1.0 / std::sin(theta_rad);
      return v0 + (v0 - v1) * ((q - q0) / (q0 - q1));
    }
  }
  return v0;  // unreachable: every enumerator is handled above
}

}  // namespace plumb::detail
