// src/core/linear_surface.hpp - piecewise-linear interpolation of a NodeGrid:
// linear in toolface along each row, linear across rows in a chosen
// inclination variable (docs/interpolation.md, "Linear surface").
//
// Query (theta, phi), rows found by the core shared with the other two
// methods (core/row_locator.hpp), the row curves being the polylines
// through each row's nodes sorted by phi, linear in phi on each piece both
// in the value and in the across-row variable (for ln theta:
// RowLocator::polyline, the triangulation's row curves):
//  * the two rows lo, lo + 1 that enclose the query give their polyline
//    points (u_lo(phi), v_lo(phi)) and (u_hi(phi), v_hi(phi));
//  * the value is the straight line through them in the across-row
//    variable w(theta): w = ln theta (AcrossRows::log_theta) or
//    w = 1 / sin theta (AcrossRows::inverse_sine).
// The triangulation is linear on triangles of the (phi, ln theta) plane; this
// surface is linear along the query's own toolface between the two rows'
// curves, so it has no diagonal to choose. It reproduces the node values, is
// continuous across phi = 0/2 pi and across rows, and reproduces exactly
//  * v = a + b w(theta) everywhere inside (both rows' points lie on the line);
//  * v = a + c phi + b w(theta) wherever neither row's polyline piece spans
//    the seam phi = 0/2 pi.
// The 1 / sin theta variable is the one in which a residual transverse
// accelerometer bias is linear (its toolface error at fixed phi is
// a + c / sin theta; docs/interpolation.md, "Regions and extrapolation").
//
// Construction allocates; evaluate() does not.
#pragma once

#include <cstddef>
#include <vector>

#include <plumb/core/node_grid.hpp>

#include "core/row_locator.hpp"

namespace plumb {

/// The inclination variable in which a method interpolates across rows.
enum class AcrossRows {
  log_theta,     ///< w = ln theta: the rows' geometric spacing
  inverse_sine,  ///< w = 1 / sin theta: the shape of a residual bias's toolface error
};

struct LinearOptions {
  /// Rule below the lowest row (the two lowest polylines give v_0, v_1 at phi).
  Extrapolation below = Extrapolation::inverse_sine;
  AcrossRows across = AcrossRows::log_theta;
};

class LinearSurface {
 public:
  /// Sorts the rows (cannot fail on a validated NodeGrid).
  explicit LinearSurface(const NodeGrid& grid, LinearOptions options = {});

  /// Value at inclination theta_rad (finite, > 0) and toolface phi_rad (any
  /// finite value, reduced mod 2 pi), with the region rules of the shared
  /// core: Region::inside between the lowest and highest row polylines (on
  /// them included), Region::below under the lowest (options.below applies),
  /// Region::above over the highest (its value at phi, held). Throws
  /// std::domain_error for a non-finite phi or a theta that is not finite and
  /// > 0. No heap allocation.
  Interpolated evaluate(double theta_rad, double phi_rad) const;

  std::size_t row_count() const noexcept { return rows_.row_count(); }
  AcrossRows across() const noexcept { return across_; }

 private:
  struct Point {
    double u, w, v;  // ln theta, the across-row variable, value
  };
  Point row_at(std::size_t i, double phi) const noexcept;  // row i's curve, phi in [0, 2 pi)

  AcrossRows across_;
  RowLocator rows_;
  std::vector<double> w_;  // 1 / sin theta at the locator's nodes (inverse_sine only)
};

}  // namespace plumb
