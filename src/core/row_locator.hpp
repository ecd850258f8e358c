// src/core/row_locator.hpp - the core shared by the table interpolators,
// core/triangulation.hpp, core/spline_surface.hpp and
// core/linear_surface.hpp: a NodeGrid's rows in
// the interpolation coordinates (phi, u = ln theta), the piece of a row that
// holds a toolface, the pair of rows that encloses a query, and the region
// rules (below the lowest row: an Extrapolation rule; inside; above the top
// row: the top row held). See docs/interpolation.md, "Regions and
// extrapolation".
//
// The methods differ only where they must, as Boost.Math's cubic_hermite,
// makima and pchip share one core (boost/math/interpolators/detail/
// cubic_hermite_detail.hpp) and differ only in their slopes. Here a method
// supplies
//  * its row curve, phi -> (u_i(phi), v_i(phi)): the polyline through row i's
//    nodes (RowLocator::polyline: triangulation, linear surface) or row i's
//    Hermite splines (spline surface), all built on RowLocator::piece; a curve stays inside its row's node u-range
//    (NodeGrid makes those ranges disjoint), which is what lets the locator
//    find the row pair from the ranges and at most one curve evaluation;
//  * its value between rows lo and lo + 1 (a triangle's plane, a makima
//    spline across rows, or a straight line across rows).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/node_grid.hpp>

namespace plumb {

/// A point of a row's curve at some toolface: u = ln(theta_rad), value v.
struct RowPoint {
  double u, v;
};

/// The piece of a row's periodic node sequence that holds a toolface: nodes
/// k0 and k1 (sorted positions; k1 = k0 + 1, or k0 = J - 1 and k1 = 0 across
/// the seam phi = 0/2 pi), the piece's length h in phi (rad) and the position
/// t = (phi - phi_k0) / h in [0, 1) (phi unrolled across the seam).
struct RowPiece {
  std::size_t k0, k1;
  double h, t;
};

/// A validated query: theta_rad finite and > 0, u = ln(theta_rad), phi_rad
/// reduced to [0, 2 pi).
struct GridQuery {
  double theta_rad, u, phi_rad;
};

/// The rows of a NodeGrid sorted by toolface, and the region rules.
class RowLocator {
 public:
  /// RowLocator::evaluate's `between`: no row curve known.
  static constexpr std::size_t kNoRow = static_cast<std::size_t>(-1);

  /// Sorts every row by phi reduced to [0, 2 pi) and records its node
  /// u-range; `below` is the rule under the lowest row. Cannot fail on a
  /// validated NodeGrid.
  RowLocator(const NodeGrid& grid, Extrapolation below);

  std::size_t row_count() const noexcept { return rows_; }     ///< R >= 2
  std::size_t column_count() const noexcept { return cols_; }  ///< J >= 3
  Extrapolation below() const noexcept { return below_; }

  /// Row i's nodes in increasing phi: phi in [0, 2 pi), u = ln(theta), value.
  std::span<const double> phi(std::size_t i) const noexcept { return {phi_.data() + i * cols_, cols_}; }
  std::span<const double> u(std::size_t i) const noexcept { return {u_.data() + i * cols_, cols_}; }
  std::span<const double> v(std::size_t i) const noexcept { return {v_.data() + i * cols_, cols_}; }
  /// Roll position j (NodeGrid::node(i, j)) of row i's k-th node by phi.
  std::size_t position(std::size_t i, std::size_t k) const noexcept { return position_[i * cols_ + k]; }
  /// Length in phi (rad) of row i's piece k (from its node k to the next;
  /// k = J - 1: across the seam) and its inverse, as piece() uses them.
  double piece_length(std::size_t i, std::size_t k) const noexcept { return h_[i * cols_ + k]; }
  double piece_inverse_length(std::size_t i, std::size_t k) const noexcept { return inv_h_[i * cols_ + k]; }
  /// Row i's node u-range (its curve stays inside it), as evaluate() uses it.
  double u_min(std::size_t i) const noexcept { return u_min_[i]; }
  double u_max(std::size_t i) const noexcept { return u_max_[i]; }

  /// The piece of row i that holds phi_rad in [0, 2 pi). No heap. The node
  /// below phi comes from a table of kBuckets equal toolface buckets per row
  /// (a lower bound of it, set at construction) and at most a step or two
  /// forward: the same piece as a binary search of the row, without its
  /// unpredictable branches.
  RowPiece piece(std::size_t i, double phi_rad) const noexcept {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    const double* p = phi_.data() + i * cols_;
    const double* pad = phi_pad_.data() + i * (cols_ + 1);  // row i's phi, then +inf
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(cols_) - 1;
    std::size_t b = static_cast<std::size_t>(phi_rad * kBucketsPerRad);
    b = b < kBuckets ? b : kBuckets - 1;
    std::ptrdiff_t k = bucket_[i * kBuckets + b];  // <= the last node with p[k] <= phi_rad (-1: none)
    // two branch-free steps forward (enough where the nodes are more than a
    // bucket apart), then any further ones (nodes closer than that)
    k += pad[k + 1] <= phi_rad;
    k += pad[k + 1] <= phi_rad;
    while (pad[k + 1] <= phi_rad) ++k;
    const bool seam = (k < 0) | (k == last);  // the piece across the seam
    const auto k0 = static_cast<std::size_t>(seam ? last : k);
    const std::size_t k1 = seam ? 0 : k0 + 1;
    const double x = k < 0 ? phi_rad + kTwoPi : phi_rad;
    return {k0, k1, h_[i * cols_ + k0], (x - p[k0]) * inv_h_[i * cols_ + k0]};
  }

  /// Row i's polyline at phi_rad in [0, 2 pi): u and v linear in phi on
  /// piece(i, phi_rad). The row curve of the triangulation and of the linear
  /// surface. No heap.
  RowPoint polyline(std::size_t i, double phi_rad) const noexcept {
    const RowPiece c = piece(i, phi_rad);
    const double* u = u_.data() + i * cols_;
    const double* v = v_.data() + i * cols_;
    return {u[c.k0] + c.t * (u[c.k1] - u[c.k0]), v[c.k0] + c.t * (v[c.k1] - v[c.k0])};
  }

  /// Validates a query for `who` (named in the message): throws
  /// std::domain_error for a theta_rad that is not finite and > 0 (a vertical
  /// reading has no toolface) or a non-finite phi_rad.
  static GridQuery query(const char* who, double theta_rad, double phi_rad) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    if (!(std::isfinite(theta_rad) && theta_rad > 0.0)) refuse(who, "theta_rad", theta_rad, "finite and > 0");
    if (!std::isfinite(phi_rad)) refuse(who, "phi_rad", phi_rad, "finite");
    const double phi = phi_rad >= 0.0 && phi_rad < kTwoPi ? phi_rad : wrap_2pi(phi_rad);  // wrap_2pi is exact there
    return {theta_rad, std::log(theta_rad), phi};
  }

  /// The value of a method at q, by the region rules:
  ///  * under the lowest row's curve (q.u < u_0(phi)): the rule below()
  ///    through row_at(0, phi) and row_at(1, phi), Region::below;
  ///  * over the top row's curve (q.u > u_(R-1)(phi)): row_at(R - 1, phi).v,
  ///    Region::above (on that curve the same value, Region::inside);
  ///  * otherwise between(lo, q) for the rows lo, lo + 1 with
  ///    u_lo(phi) <= q.u < u_(lo+1)(phi), Region::inside.
  /// row_at(i, phi) -> RowPoint is the method's row curve; it is evaluated for
  /// at most one row (the one whose node u-range holds q.u), plus the two
  /// lowest below the table. between(lo, q, known_row, known) -> double
  /// fills the strip; known = row_at(known_row, phi) when that row's curve
  /// was evaluated to find the strip (known_row = kNoRow otherwise), so that
  /// between need not evaluate it again.
  template <class RowAt, class Between>
  Interpolated evaluate(const GridQuery& q, RowAt&& row_at, Between&& between) const {
    const std::size_t n_rows = rows_;
    // Rows whose node u-range starts at or below q.u: the row curves lie in
    // disjoint u-ranges increasing with the row.
    // (A branch-free count: the upper bound of q.u in the sorted u_min_.)
    std::size_t n_at_or_below = 0;
    for (std::size_t r = 0; r < n_rows; ++r) n_at_or_below += u_min_[r] <= q.u;
    if (n_at_or_below == 0) return extrapolate(q, row_at(0, q.phi_rad), row_at(1, q.phi_rad));
    const std::size_t i = n_at_or_below - 1;  // u_min_[i] <= q.u
    std::size_t lo = i;
    if (q.u <= u_max_[i]) {  // inside row i's range: its curve decides
      const RowPoint p_i = row_at(i, q.phi_rad);
      if (q.u < p_i.u) {
        if (i == 0) return extrapolate(q, p_i, row_at(1, q.phi_rad));
        lo = i - 1;
      } else if (i == n_rows - 1) {
        return {p_i.v, q.u > p_i.u ? Region::above : Region::inside};
      }
      return {between(lo, q, i, p_i), Region::inside};
    } else if (i == n_rows - 1) {
      return {row_at(i, q.phi_rad).v, Region::above};
    }
    return {between(lo, q, kNoRow, RowPoint{0, 0}), Region::inside};
  }

 private:
  [[noreturn]] static void refuse(const char* who, const char* name, double value, const char* what);
  // The Extrapolation rule from the two lowest rows' points at q's phi.
  Interpolated extrapolate(const GridQuery& q, RowPoint p0, RowPoint p1) const noexcept;

  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  Extrapolation below_;
  std::vector<double> phi_, u_, v_;    // rows_ * cols_, each row sorted by phi in [0, 2 pi)
  std::vector<std::size_t> position_;  // rows_ * cols_: sorted slot -> roll position j
  std::vector<double> u_min_, u_max_;  // each row's node u-range (its curve stays inside)
  // piece(): per row and toolface bucket [b, b + 1) / kBucketsPerRad, the
  // number of nodes below the bucket's start (less a margin) minus 1.
  static constexpr std::size_t kBuckets = 256;
  static constexpr double kBucketsPerRad = double(kBuckets) / (2.0 * std::numbers::pi);
  std::vector<std::ptrdiff_t> bucket_;  // rows_ * kBuckets
  std::vector<double> phi_pad_;         // rows_ * (cols_ + 1): row i's phi, then +inf (piece())
  std::vector<double> h_, inv_h_;       // rows_ * cols_: piece k's length in phi (k = J - 1: across the seam), 1 / it
};

}  // namespace plumb
