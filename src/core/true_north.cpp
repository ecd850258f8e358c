#include <fmt/format.h>

#include <cmath>

#include <plumb/core/error.hpp>
#include <plumb/core/true_north.hpp>

namespace plumb {

namespace {
// a + d in [0, 360); NaN stays NaN.
double turned(double azi_deg, double declination_deg) {
  double a = std::fmod(azi_deg + declination_deg, 360.0);
  if (a < 0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;  // a tiny negative + 360 rounds to 360
}
}  // namespace

void true_azimuth_block(double declination_deg, AnglesBlock& out) {
  if (!std::isfinite(declination_deg))
    throw ParameterError("declination_deg", fmt::format("the declination must be finite, got {}", declination_deg));
  const std::size_t n = out.azi_deg.size();
  out.azi_true_deg.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.azi_true_deg[i] = turned(out.azi_deg[i], declination_deg);
  if (out.azi_corr_deg.size() != n || n == 0) {
    out.azi_corr_true_deg.clear();
    return;
  }
  out.azi_corr_true_deg.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.azi_corr_true_deg[i] = turned(out.azi_corr_deg[i], declination_deg);
}

}  // namespace plumb
