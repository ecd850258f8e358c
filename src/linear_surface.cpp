// Piecewise-linear surface over a NodeGrid; see plumb/linear_surface.hpp.
#include "plumb/linear_surface.hpp"

#include <cmath>

namespace plumb {

LinearSurface::LinearSurface(const NodeGrid& grid, LinearOptions options)
    : across_(options.across), rows_(grid, options.below) {}

Interpolated LinearSurface::evaluate(double theta_rad, double phi_rad) const {
  const GridQuery q = RowLocator::query("LinearSurface::evaluate", theta_rad, phi_rad);
  return rows_.evaluate(
      q, [this](std::size_t i, double phi) { return rows_.polyline(i, phi); },
      [this](std::size_t lo, const GridQuery& g) {
        const RowPoint a = rows_.polyline(lo, g.phi_rad);
        const RowPoint b = rows_.polyline(lo + 1, g.phi_rad);
        double t;
        if (across_ == AcrossRows::log_theta) {
          t = (g.u - a.u) / (b.u - a.u);
        } else {
          const double wa = 1.0 / std::sin(std::exp(a.u));
          const double wb = 1.0 / std::sin(std::exp(b.u));
          t = (1.0 / std::sin(g.theta_rad) - wa) / (wb - wa);
        }
        return a.v + t * (b.v - a.v);
      });
}

}  // namespace plumb
