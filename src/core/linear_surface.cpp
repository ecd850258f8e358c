// Piecewise-linear surface over a NodeGrid; see core/linear_surface.hpp.
#include "core/linear_surface.hpp"

#include <cmath>

namespace plumb {

LinearSurface::LinearSurface(const NodeGrid& grid, LinearOptions options)
    : across_(options.across), rows_(grid, options.below) {
  if (across_ != AcrossRows::inverse_sine) return;
  w_.reserve(rows_.row_count() * rows_.column_count());
  for (std::size_t i = 0; i < rows_.row_count(); ++i)
    for (double u : rows_.u(i)) w_.push_back(1.0 / std::sin(std::exp(u)));
}

LinearSurface::Point LinearSurface::row_at(std::size_t i, double phi) const noexcept {
  if (across_ == AcrossRows::log_theta) {
    const RowPoint p = rows_.polyline(i, phi);
    return {p.u, p.u, p.v};
  }
  // The row curve linear in w = 1 / sin theta along the piece, so that
  // a + b w + c phi is linear along it; its u = ln theta stays inside the
  // row's node u-range (w is monotone in theta).
  const RowPiece c = rows_.piece(i, phi);
  const double* w = w_.data() + i * rows_.column_count();
  const double* v = rows_.v(i).data();
  const double wp = w[c.k0] + c.t * (w[c.k1] - w[c.k0]);
  return {std::log(std::asin(1.0 / wp)), wp, v[c.k0] + c.t * (v[c.k1] - v[c.k0])};
}

Interpolated LinearSurface::evaluate(double theta_rad, double phi_rad) const {
  const GridQuery q = RowLocator::query("LinearSurface::evaluate", theta_rad, phi_rad);
  return rows_.evaluate(
      q,
      [this](std::size_t i, double phi) {
        const Point p = row_at(i, phi);
        return RowPoint{p.u, p.v};
      },
      [this](std::size_t lo, const GridQuery& g, std::size_t known_row, RowPoint known) {
        // the row whose curve located the strip, again: w from its u (log_theta) or evaluated anew
        const bool reuse = across_ == AcrossRows::log_theta;
        const Point a = reuse && known_row == lo ? Point{known.u, known.u, known.v} : row_at(lo, g.phi_rad);
        const Point b = reuse && known_row == lo + 1 ? Point{known.u, known.u, known.v} : row_at(lo + 1, g.phi_rad);
        const double w = across_ == AcrossRows::log_theta ? g.u : 1.0 / std::sin(g.theta_rad);
        return a.v + (w - a.w) / (b.w - a.w) * (b.v - a.v);
      });
}

}  // namespace plumb
