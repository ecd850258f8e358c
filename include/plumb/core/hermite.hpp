// plumb/core/hermite.hpp - 1-D piecewise cubic Hermite interpolation with
// "modified Akima" (makima) slopes and Hyman's monotonicity limit, in a
// non-periodic and a periodic flavour. The building block of the spline
// surface (core/spline_surface.hpp; docs/interpolation.md).
//
// Sources:
//  * Hermite cubic on [x_k, x_k+1] with end values y and end slopes s: the
//    standard basis h00 = 2t^3 - 3t^2 + 1, h10 = t^3 - 2t^2 + t,
//    h01 = -2t^3 + 3t^2, h11 = t^3 - t^2, t = (x - x_k) / h_k.
//  * Slopes: H. Akima, "A new method of interpolation and smooth curve fitting
//    based on local procedures", J. ACM 17(4):589-602, 1970 - the slope at x_i
//    is the weighted mean (w1 d_(i-1) + w2 d_i) / (w1 + w2) of the secants
//    d_k = (y_k+1 - y_k) / (x_k+1 - x_k) either side, with the weights
//    modified as in C. Moler, "Makima piecewise cubic interpolation" (MathWorks
//    blog, 2019-04-29):
//      w1 = |d_(i+1) - d_i| + |d_(i+1) + d_i| / 2,
//      w2 = |d_(i-1) - d_(i-2)| + |d_(i-1) + d_(i-2)| / 2.
//    When w1 + w2 = 0 (all four secants zero) the slope is 0.
//    Non-periodic ends: the missing secants are extrapolated as in Akima 1970
//    (end point and its neighbours on a parabola): d_-1 = 2 d_0 - d_1,
//    d_-2 = 2 d_-1 - d_0, and likewise at the right end. This is exactly what
//    boost::math::interpolators::makima does without given end derivatives,
//    and tests/test_hermite.cpp checks the two agree. Two nodes: the line.
//  * Limit: J. M. Hyman, "Accurate monotonicity preserving cubic
//    interpolation", SIAM J. Sci. Stat. Comput. 4(4):645-654, 1983, sec. 2:
//    with the secants d_l, d_r either side of node i,
//      if d_l d_r > 0:  s_i = sign(d) min(max(0, sign(d) s_i), 3 min(|d_l|, |d_r|))
//      else:            s_i = 0   (local extremum or flat secant)
//    Every slope then lies in the Fritsch-Carlson box (s / d in [0, 3] on both
//    ends of every interval), so each cubic piece is monotone between its end
//    values: monotone data give a monotone curve and no piece overshoots.
//    At a non-periodic end, which has one secant d_0, the limit is taken with
//    d_l = d_r = d_0. The "extended" variants that keep a nonzero slope at an
//    extremum (Dougherty, Edelman, Hyman, Math. Comp. 52, 1989) are NOT
//    implemented: the limit flattens the curve at its data extrema, as the
//    paper's choice does.
//
// Accuracy: second order on smooth data (error O(h^2), as Akima's method; on
// a periodic unit sinusoid with 12 nodes the maximum error is 8e-3 plain and
// 2.6e-2 Hyman-limited, the limit flattening the peaks; tests/test_hermite.cpp).
// Both reproduce linear data exactly (to rounding).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace plumb {

/// Which limit is applied to the makima slopes.
enum class SlopeLimit {
  none,   ///< plain makima (Akima 1970 / Moler 2019): smooth, may overshoot
  hyman,  ///< Hyman 1983 sec. 2 limit: monotone pieces, zero slope at data extrema
};

/// The cubic Hermite piece on [x0, x1] (x1 > x0) with end values y0, y1 and
/// end slopes s0, s1, at x (any x; outside [x0, x1] it is the cubic extended).
/// Returns y0 exactly at x = x0 and y1 exactly at x = x1.
inline double hermite_piece(double x0, double x1, double y0, double y1, double s0, double s1, double x) noexcept {
  const double h = x1 - x0;
  const double t = (x - x0) / h;
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
  const double h01 = 3.0 * t2 - 2.0 * t3;
  const double h10 = t3 - 2.0 * t2 + t;
  const double h11 = t3 - t2;
  return y0 * h00 + y1 * h01 + h * (s0 * h10 + s1 * h11);
}

/// Makima slope at a node from its four secants d_(i-2), d_(i-1), d_i,
/// d_(i+1) (Akima 1970 with Moler 2019 weights, above). 0 when all are 0.
double makima_slope(double d_im2, double d_im1, double d_i, double d_ip1) noexcept;

/// Hyman 1983 sec. 2 limit of a slope s at a node with secants d_left and
/// d_right either side (formula above).
double hyman_limit(double s, double d_left, double d_right) noexcept;

/// Slope at node i of the non-periodic makima spline through (x_k, y_k),
/// k = 0..n-1, n >= 2, x strictly increasing (not checked here: the caller
/// validated). Reads only nodes i-2..i+2 (clipped to the ends), so the window
/// of nodes k-2..k+3 around interval [x_k, x_k+1] gives the same two slopes
/// there as the whole set, provided the window is clipped only at true ends.
double makima_slope_at(std::span<const double> x, std::span<const double> y, std::size_t i, SlopeLimit limit) noexcept;

/// Slopes at both ends of the piece [x_k, x_k+1] (k + 1 < n) of the same
/// non-periodic spline: equal to makima_slope_at(x, y, k, limit) and
/// makima_slope_at(x, y, k + 1, limit), each secant computed once.
struct PieceSlopes {
  double left, right;
};
PieceSlopes makima_piece_slopes(std::span<const double> x, std::span<const double> y, std::size_t k,
                                SlopeLimit limit) noexcept;

/// All slopes of the non-periodic makima spline (validated as MakimaSpline).
std::vector<double> makima_slopes(std::span<const double> x, std::span<const double> y, SlopeLimit limit);

/// Non-periodic cubic Hermite interpolant with makima slopes, optionally
/// Hyman-limited. Throws plumb::DataError (file "", line 0) when n < 2, sizes
/// differ, a value is not finite, or x is not strictly increasing (the message
/// names the index and value).
class MakimaSpline {
 public:
  MakimaSpline(std::span<const double> x, std::span<const double> y, SlopeLimit limit = SlopeLimit::hyman);

  /// Value at x in [x_front, x_back]; throws std::domain_error outside (no
  /// silent extrapolation) or for NaN.
  double operator()(double x) const;
  /// Slopes at the nodes.
  std::span<const double> slopes() const noexcept { return s_; }
  std::span<const double> x() const noexcept { return x_; }
  std::span<const double> y() const noexcept { return y_; }

 private:
  std::vector<double> x_, y_, s_;
};

/// Periodic cubic Hermite interpolant with makima slopes (secants taken
/// cyclically; no end conditions), optionally Hyman-limited. The nodes may be
/// given in any order and any range: they are reduced to [0, period) and
/// sorted. Throws plumb::DataError (file "", line 0) when n < 3, sizes differ,
/// a value is not finite, period is not finite and > 0, or two abscissae
/// coincide modulo the period (the message names both indices).
class PeriodicMakimaSpline {
 public:
  PeriodicMakimaSpline(std::span<const double> x, std::span<const double> y, double period,
                       SlopeLimit limit = SlopeLimit::hyman);

  /// Value at any finite x (reduced modulo the period). Exact at the nodes.
  /// Throws std::domain_error for a non-finite x.
  double operator()(double x) const;
  /// Node abscissae in [0, period), increasing; values and slopes in that order.
  std::span<const double> x() const noexcept { return x_; }
  std::span<const double> y() const noexcept { return y_; }
  std::span<const double> slopes() const noexcept { return s_; }
  double period() const noexcept { return period_; }

 private:
  std::vector<double> x_, y_, s_;
  double period_;
};

}  // namespace plumb
