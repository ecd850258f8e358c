// src/core/spline_surface.hpp - smooth interpolation of a NodeGrid that passes
// exactly through every node, built from modified-Akima cubic Hermite pieces
// with Hyman's 1983 limit: the second of the paper's two interpolation
// methods (its Fig. 5 and ref. [4], Hyman 1983; slopes after Akima 1970;
// docs/interpolation.md). Periodic in phi, u = ln(theta) across rows.
//
// Construction (tensor-like, but the grid is not rectangular):
//  * for each row i, a periodic makima spline in phi through (phi_ij, v_ij)
//    (slope limit: SplineOptions::limit) and one through (phi_ij, u_ij)
//    (always Hyman-limited, so that u_i(phi) stays inside the row's u-range
//    and the rows never cross; NodeGrid guarantees the ranges are disjoint);
// Query (theta, phi):
//  * evaluate every row at the query phi -> points (u_i(phi), v_i(phi)),
//    strictly increasing in u;
//  * a non-periodic makima spline across rows through those R points (same
//    slope limit), evaluated at u = ln(theta).
// At a node (theta_ij, phi_ij) row i returns (u_ij, v_ij) exactly and the
// across-row spline is evaluated at its own node: the value is v_ij to
// rounding. Continuous (C1 within rows and across rows away from where a
// Hyman-limited slope switches) and periodic in phi. Linear data
// v = a + b u are reproduced exactly (both row splines are then the same
// affine map of each other, and makima reproduces lines), and so is
// v = a + c phi on intervals whose makima stencil (two nodes either side)
// does not reach the seam phi = 0/2 pi.
//
// The row interval and the region come from the core shared with the
// triangulation (core/row_locator.hpp), the row curves being the row
// splines (u_i(phi), v_i(phi)): one row curve is evaluated only when u falls
// inside a row's node u-range, then the six rows of the across-row stencil.
// No heap at query time.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <plumb/core/hermite.hpp>
#include <plumb/core/node_grid.hpp>

#include "core/row_locator.hpp"

namespace plumb {

namespace detail {
struct SplineSlabs;  // the row curves by toolface slab (src/core/frame_block_detail.hpp)
}

struct SplineOptions {
  /// Rule below the lowest row (the rows' splines give v_0, v_1 at phi).
  Extrapolation below = Extrapolation::inverse_sine;
  /// Limit on the value slopes, in phi and across rows. Default: Hyman 1983.
  SlopeLimit limit = SlopeLimit::hyman;
};

class SplineSurface {
 public:
  /// Builds the row splines (cannot fail on a validated NodeGrid).
  explicit SplineSurface(const NodeGrid& grid, SplineOptions options = {});

  /// Value at inclination theta_rad (finite, > 0) and toolface phi_rad (any
  /// finite value, reduced mod 2 pi). Region::inside between the lowest and
  /// highest row curves u_0(phi), u_(R-1)(phi) (on them included),
  /// Region::below under the lowest (options.below applies), Region::above
  /// over the highest (the top row's value at phi, held). Throws
  /// std::domain_error for a non-finite phi or a theta that is not finite and
  /// > 0. No heap allocation.
  Interpolated evaluate(double theta_rad, double phi_rad) const;

  /// out[q] = evaluate(theta_rad[q], phi_rad[q]) for q < n, the same
  /// numbers, for many queries at once: every row's curve at a query phi is
  /// one vector loop over the rows (tables by toolface slab, built at
  /// construction for up to 32 rows and 4 MiB; frame by frame beyond). Throws as
  /// evaluate does, at the first bad query.
  void evaluate_block(const double* theta_rad, const double* phi_rad, std::size_t n, Interpolated* out) const;

  std::size_t row_count() const noexcept { return rows_.row_count(); }

 private:
  std::shared_ptr<const detail::SplineSlabs> build_slabs() const;  // after su_, sv_
  RowPoint row_at(std::size_t i, double phi) const noexcept;       // row i's splines, phi in [0, 2 pi)
  // The across-row spline of rows lo-2..lo+3 at phi, on [u_lo(phi), u_(lo+1)(phi)], at u;
  // row known_row's point at phi is `known` (RowLocator::evaluate).
  double across_rows(std::size_t lo, double u, double phi, std::size_t known_row, RowPoint known) const noexcept;

  SlopeLimit limit_;
  RowLocator rows_;  // rows sorted by phi, the below rule
  // Row i's periodic makima slopes of u (Hyman) and of v (limit_), in the
  // locator's node order, row-major: both splines share the nodes, so one
  // piece search and one Hermite basis serve both.
  std::vector<double> su_, sv_;
  std::shared_ptr<const detail::SplineSlabs> slabs_;  // null: more rows than the block form takes
};

}  // namespace plumb
