// Spline surface over a NodeGrid; see plumb/spline_surface.hpp.
// Departure from a tensor-product spline: the grid is not rectangular (the
// toolface nodes differ between rows), so rows are splined in phi first and
// the across-row spline is rebuilt at every query phi from the rows' values.
#include "plumb/spline_surface.hpp"

#include <algorithm>
#include <array>
#include <numbers>
#include <span>

namespace plumb {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

SplineSurface::SplineSurface(const NodeGrid& grid, SplineOptions options)
    : limit_(options.limit), rows_(grid, options.below) {
  const std::size_t n_cols = rows_.column_count();
  su_.reserve(rows_.row_count() * n_cols);
  sv_.reserve(rows_.row_count() * n_cols);
  for (std::size_t i = 0; i < rows_.row_count(); ++i) {
    // The nodes come sorted by phi in [0, 2 pi): the splines keep that order.
    // The u spline is always Hyman-limited: it stays in the row's u-range.
    const PeriodicMakimaSpline value_spline(rows_.phi(i), rows_.v(i), kTwoPi, limit_);
    const PeriodicMakimaSpline u_spline(rows_.phi(i), rows_.u(i), kTwoPi, SlopeLimit::hyman);
    su_.insert(su_.end(), u_spline.slopes().begin(), u_spline.slopes().end());
    sv_.insert(sv_.end(), value_spline.slopes().begin(), value_spline.slopes().end());
  }
}

RowPoint SplineSurface::row_at(std::size_t i, double phi) const noexcept {
  const RowPiece c = rows_.piece(i, phi);
  const double* u = rows_.u(i).data();
  const double* v = rows_.v(i).data();
  const double* su = su_.data() + i * rows_.column_count();
  const double* sv = sv_.data() + i * rows_.column_count();
  // Hermite basis (plumb/hermite.hpp, hermite_piece), shared by u and v.
  const double t2 = c.t * c.t;
  const double t3 = t2 * c.t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
  const double h01 = 3.0 * t2 - 2.0 * t3;
  const double h10 = c.h * (t3 - 2.0 * t2 + c.t);
  const double h11 = c.h * (t3 - t2);
  return {u[c.k0] * h00 + u[c.k1] * h01 + (su[c.k0] * h10 + su[c.k1] * h11),
          v[c.k0] * h00 + v[c.k1] * h01 + (sv[c.k0] * h10 + sv[c.k1] * h11)};
}

// Inline: evaluate, below, is its one caller.
inline double SplineSurface::across_rows(std::size_t lo, double u, double phi, std::size_t known_row,
                                         RowPoint known) const noexcept {
  // The makima stencil of interval [k, k+1] is rows k-2..k+3 (hermite.hpp,
  // makima_slope_at): evaluate only those, clipped at the true ends.
  const std::size_t first = lo >= 2 ? lo - 2 : 0;
  const std::size_t last = std::min(rows_.row_count() - 1, lo + 3);
  const std::size_t m = last - first + 1;
  std::array<double, 6> uu{};
  std::array<double, 6> vv{};
  for (std::size_t r = 0; r < m; ++r) {
    const RowPoint pt = first + r == known_row ? known : row_at(first + r, phi);
    uu[r] = pt.u;
    vv[r] = pt.v;
  }
  const std::span<const double> xs(uu.data(), m);
  const std::span<const double> ys(vv.data(), m);
  const std::size_t k = lo - first;
  const PieceSlopes sl = makima_piece_slopes(xs, ys, k, limit_);
  return hermite_piece(uu[k], uu[k + 1], vv[k], vv[k + 1], sl.left, sl.right, u);
}

Interpolated SplineSurface::evaluate(double theta_rad, double phi_rad) const {
  return rows_.evaluate(
      RowLocator::query("SplineSurface::evaluate", theta_rad, phi_rad),
      [this](std::size_t i, double phi) { return row_at(i, phi); },
      [this](std::size_t lo, const GridQuery& q, std::size_t known_row, RowPoint known) {
        return across_rows(lo, q.u, q.phi_rad, known_row, known);
      });
}

}  // namespace plumb
