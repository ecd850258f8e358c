// Cubic Hermite interpolation with makima slopes and Hyman's limit; see
// plumb/core/hermite.hpp for the sources. Departures from them:
//  * Hyman 1983 limits an initial slope estimate of the user's choice; ours is
//    makima (Akima 1970 with Moler's 2019 weights): the paper's Fig. 5 is "a
//    modification of Akima's spline" with Hyman's limit (its ref. [4]).
//  * At a non-periodic end node there is one secant d_0; the limit is taken
//    with d_left = d_right = d_0 (keeps the end piece monotone).
#include "plumb/core/hermite.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <plumb/core/error.hpp>

namespace plumb {

namespace {

[[noreturn]] void fail(const std::string& message) { throw DataError("", 0, message); }

void check_sizes(std::span<const double> x, std::span<const double> y, std::size_t min_n, const char* what) {
  if (x.size() != y.size()) fail(fmt::format("{}: {} abscissae but {} values", what, x.size(), y.size()));
  if (x.size() < min_n) fail(fmt::format("{}: {} node(s); at least {} are needed", what, x.size(), min_n));
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k])) fail(fmt::format("{}: x[{}] = {} is not finite", what, k, x[k]));
    if (!std::isfinite(y[k])) fail(fmt::format("{}: y[{}] = {} is not finite", what, k, y[k]));
  }
}

// Reduction to [0, period), the same arithmetic as plumb::wrap_2pi, so that a
// node given as phi and a query given as the same phi reduce identically.
double reduce(double x, double period) noexcept {
  double r = std::fmod(x, period);
  if (r < 0.0) r += period;
  if (r >= period) r = 0.0;
  return r;
}

}  // namespace

double makima_slope(double d_im2, double d_im1, double d_i, double d_ip1) noexcept {
  // Moler 2019: the Akima 1970 weights |d_(i+1) - d_i| and |d_(i-1) - d_(i-2)|
  // plus half the absolute means, which removes Akima's overshoot when two
  // secants are equal and makes flat stretches stay flat.
  const double w1 = std::fabs(d_ip1 - d_i) + std::fabs(d_ip1 + d_i) / 2.0;
  const double w2 = std::fabs(d_im1 - d_im2) + std::fabs(d_im1 + d_im2) / 2.0;
  const double w = w1 + w2;
  if (w == 0.0) return 0.0;  // all four secants are zero
  return (w1 * d_im1 + w2 * d_i) / w;
}

double hyman_limit(double s, double d_left, double d_right) noexcept {
  // Hyman 1983 sec. 2: keep the slope inside [0, 3 min(|d|)] with the data's
  // sign where the data are locally monotone; zero at an extremum or beside a
  // flat secant. (Sign tests instead of d_left * d_right > 0: no underflow.)
  if (d_left > 0.0 && d_right > 0.0) return std::min(std::max(0.0, s), 3.0 * std::min(d_left, d_right));
  if (d_left < 0.0 && d_right < 0.0) return std::max(std::min(0.0, s), 3.0 * std::max(d_left, d_right));
  return 0.0;
}

namespace {

// Secants d_j, j in [lo - 2, hi + 1], of the non-periodic spline through
// (x, y), from the real secants with indices in [max(0, lo - 2), min(n - 2,
// hi + 1)] (computed once); outside [0, n - 2] by Akima's parabolic end
// extrapolation (d_-1 = 2 d_0 - d_1, d_-2 = 2 d_-1 - d_0, mirrored at the
// right end). Two nodes: every secant is the one real secant (a line).
class Secants {
 public:
  Secants(std::span<const double> x, std::span<const double> y, std::ptrdiff_t lo, std::ptrdiff_t hi) noexcept
      : n_(static_cast<std::ptrdiff_t>(x.size())), first_(std::max<std::ptrdiff_t>(0, lo - 2)) {
    const std::ptrdiff_t last = std::min(n_ - 2, hi + 1);
    for (std::ptrdiff_t j = first_; j <= last; ++j) {
      const auto a = static_cast<std::size_t>(j);
      d_[static_cast<std::size_t>(j - first_)] = (y[a + 1] - y[a]) / (x[a + 1] - x[a]);
    }
  }
  double real(std::ptrdiff_t j) const noexcept { return d_[static_cast<std::size_t>(j - first_)]; }
  double operator()(std::ptrdiff_t j) const noexcept {
    if (n_ == 2) return real(0);
    if (j >= 0 && j <= n_ - 2) return real(j);
    if (j == -1) return 2.0 * real(0) - real(1);
    if (j == -2) return 2.0 * (2.0 * real(0) - real(1)) - real(0);
    const double d_nm1 = 2.0 * real(n_ - 2) - real(n_ - 3);
    if (j == n_ - 1) return d_nm1;
    return 2.0 * d_nm1 - real(n_ - 2);  // j == n
  }
  // Slope at node i (its four secants are in range when lo <= i <= hi).
  double slope(std::ptrdiff_t i, SlopeLimit limit) const noexcept {
    const Secants& d = *this;
    const double s = makima_slope(d(i - 2), d(i - 1), d(i), d(i + 1));
    if (limit == SlopeLimit::none) return s;
    if (i == 0) return hyman_limit(s, real(0), real(0));
    if (i == n_ - 1) return hyman_limit(s, real(n_ - 2), real(n_ - 2));
    return hyman_limit(s, real(i - 1), real(i));
  }

 private:
  std::ptrdiff_t n_;
  std::ptrdiff_t first_;
  std::array<double, 6> d_{};
};

}  // namespace

double makima_slope_at(std::span<const double> x, std::span<const double> y, std::size_t i, SlopeLimit limit) noexcept {
  const auto ii = static_cast<std::ptrdiff_t>(i);
  return Secants(x, y, ii, ii).slope(ii, limit);
}

PieceSlopes makima_piece_slopes(std::span<const double> x, std::span<const double> y, std::size_t k,
                                SlopeLimit limit) noexcept {
  const auto kk = static_cast<std::ptrdiff_t>(k);
  const Secants d(x, y, kk, kk + 1);
  return {d.slope(kk, limit), d.slope(kk + 1, limit)};
}

std::vector<double> makima_slopes(std::span<const double> x, std::span<const double> y, SlopeLimit limit) {
  check_sizes(x, y, 2, "makima spline");
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if (!(x[k + 1] > x[k]))
      fail(fmt::format("makima spline: x is not strictly increasing at index {}: {} then {}", k + 1, x[k], x[k + 1]));
  std::vector<double> s(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) s[i] = makima_slope_at(x, y, i, limit);
  return s;
}

MakimaSpline::MakimaSpline(std::span<const double> x, std::span<const double> y, SlopeLimit limit)
    : x_(x.begin(), x.end()), y_(y.begin(), y.end()), s_(makima_slopes(x, y, limit)) {}

double MakimaSpline::operator()(double x) const {
  if (!(x >= x_.front() && x <= x_.back()))
    throw std::domain_error(
        fmt::format("MakimaSpline: x = {} is outside the nodes [{}, {}]", x, x_.front(), x_.back()));
  std::size_t k = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  k = std::min(k == 0 ? 0 : k - 1, x_.size() - 2);
  return hermite_piece(x_[k], x_[k + 1], y_[k], y_[k + 1], s_[k], s_[k + 1], x);
}

PeriodicMakimaSpline::PeriodicMakimaSpline(std::span<const double> x, std::span<const double> y, double period,
                                           SlopeLimit limit)
    : period_(period) {
  check_sizes(x, y, 3, "periodic makima spline");
  if (!(std::isfinite(period) && period > 0.0))
    fail(fmt::format("periodic makima spline: period = {} is not finite and > 0", period));
  const std::size_t n = x.size();
  std::vector<std::size_t> order(n);
  std::vector<double> xr(n);
  for (std::size_t k = 0; k < n; ++k) {
    order[k] = k;
    xr[k] = reduce(x[k], period);
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return xr[a] < xr[b] || (xr[a] == xr[b] && a < b); });
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (!(xr[order[k + 1]] > xr[order[k]]))
      fail(fmt::format("periodic makima spline: x[{}] = {} and x[{}] = {} coincide modulo the period {}", order[k],
                       x[order[k]], order[k + 1], x[order[k + 1]], period));
  if (!(xr[order[0]] + period > xr[order[n - 1]]))
    fail(fmt::format("periodic makima spline: x[{}] and x[{}] coincide modulo the period {}", order[0], order[n - 1],
                     period));
  x_.resize(n);
  y_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x_[k] = xr[order[k]];
    y_[k] = y[order[k]];
  }
  // Cyclic secants: d_k on [x_k, x_k+1], d_(n-1) across the seam to x_0 + period.
  std::vector<double> d(n);
  for (std::size_t k = 0; k + 1 < n; ++k) d[k] = (y_[k + 1] - y_[k]) / (x_[k + 1] - x_[k]);
  d[n - 1] = (y_[0] - y_[n - 1]) / (x_[0] + period - x_[n - 1]);
  s_.resize(n);
  auto at = [&](std::size_t i, std::ptrdiff_t off) {
    const std::ptrdiff_t nn = static_cast<std::ptrdiff_t>(n);
    return d[static_cast<std::size_t>(((static_cast<std::ptrdiff_t>(i) + off) % nn + nn) % nn)];
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double s = makima_slope(at(i, -2), at(i, -1), at(i, 0), at(i, 1));
    s_[i] = limit == SlopeLimit::hyman ? hyman_limit(s, at(i, -1), at(i, 0)) : s;
  }
}

double PeriodicMakimaSpline::operator()(double x) const {
  if (!std::isfinite(x)) throw std::domain_error(fmt::format("PeriodicMakimaSpline: x = {} is not finite", x));
  const std::size_t n = x_.size();
  const double x0 = x_[0];
  double xr = x;
  if (!(x >= x0 && x < x0 + period_)) {
    xr = x0 + reduce(x - x0, period_);
    if (!(xr < x0 + period_)) xr = x0;
  }
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), xr) - x_.begin()) - 1;  // xr >= x0
  if (k == n - 1) return hermite_piece(x_[n - 1], x0 + period_, y_[n - 1], y_[0], s_[n - 1], s_[0], xr);
  return hermite_piece(x_[k], x_[k + 1], y_[k], y_[k + 1], s_[k], s_[k + 1], xr);
}

}  // namespace plumb
