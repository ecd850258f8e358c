// Spline surface over the node grid (core/spline_surface.hpp): what is its
// own. Independent truth: Boost.Math's makima across rows, and the defining
// property of Hyman's limit (monotone data stay monotone). What it shares with
// the triangulation (nodes, linear data, seam, regions, extrapolation) is
// tested on both in test_interpolators.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/interpolators/makima.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/spline_surface.hpp"
#include "interp_grid.hpp"

namespace {

using plumb::Extrapolation;
using plumb::GridNode;
using plumb::NodeGrid;
using plumb::Region;
using plumb::SlopeLimit;
using plumb::SplineOptions;
using plumb::SplineSurface;
using namespace plumb::test;

constexpr double kExact = 1e-12;  // to rounding, values O(1)

// With toolface-independent data on rows of constant theta the surface is the
// 1-D makima across rows: compare with Boost's (no limit, Akima's end rule).
TEST(SplineSurface, AcrossRowsMatchesBoostMakimaOnToolfaceIndependentData) {
  StandShape flat;
  flat.inc_jitter = 0.0;
  const std::vector<double> g_rows{1.5, -0.3, 0.8, 0.9, -2.0, 0.4, 0.0};
  auto f = [&](double theta, double /*phi*/) {
    for (std::size_t i = 0; i < flat.inc_deg.size(); ++i)
      if (std::fabs(theta - flat.inc_deg[i] * kDeg) < 1e-12) return g_rows[i];
    return 1e300;  // not reached
  };
  const NodeGrid g = make_grid(flat, f);
  const SplineSurface s(g, SplineOptions{Extrapolation::hold, SlopeLimit::none});
  std::vector<double> x, y = g_rows;
  for (double inc : flat.inc_deg) x.push_back(std::log(inc * kDeg));
  const boost::math::interpolators::makima<std::vector<double>> truth(std::move(x), std::move(y));
  const InsideSampler in(g);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> phi(0.0, kTwoPi);
  for (int q = 0; q < 5000; ++q) {
    const double th = in.theta(rng);
    ASSERT_NEAR(s.evaluate(th, phi(rng)).value, truth(std::log(th)), kExact * 10.0) << th;
  }
}

// Hyman's limit across rows: data monotone in theta at every toolface give a
// surface monotone in theta, densely sampled; without the limit these data
// overshoot. All rows share their node toolfaces (theta still varies along a
// row), so every row spline is g_i S(phi) with S > 0 the spline of
// 1.2 + cos(phi): the rows' values are ordered like g_i at every phi.
TEST(SplineSurface, HymanLimitKeepsDataMonotoneInInclinationMonotone) {
  const std::vector<double> g_rows{-6.0, -5.9, -1.0, -0.95, -0.9, 3.0, 3.0};
  StandShape shape;
  shape.shift_deg_at_lowest = 0.0;
  shape.phi_jitter_deg = 0.0;
  auto f = [&](double theta, double phi) {
    std::size_t i = 0;
    while (i + 1 < shape.inc_deg.size() && theta > 1.5 * shape.inc_deg[i] * kDeg) ++i;
    return g_rows[i] * (1.2 + std::cos(phi));  // same sign at every phi: monotone in theta
  };
  const NodeGrid g = make_grid(shape, f);
  const SplineSurface limited(g);
  const SplineSurface plain(g, SplineOptions{Extrapolation::hold, SlopeLimit::none});
  bool plain_overshoots = false;
  for (double phi_deg = 0.0; phi_deg < 360.0; phi_deg += 7.5) {
    // From just above the lowest row to just below the reference row.
    const double lo = std::log(shape.inc_deg.front() * kDeg * 1.05), hi = std::log(shape.inc_deg.back() * kDeg * 0.95);
    double prev = limited.evaluate(std::exp(lo), phi_deg * kDeg).value;
    double prev_plain = plain.evaluate(std::exp(lo), phi_deg * kDeg).value;
    for (int q = 1; q <= 4000; ++q) {
      const double th = std::exp(lo + (hi - lo) * q / 4000.0);
      const double v = limited.evaluate(th, phi_deg * kDeg).value;
      ASSERT_GE(v - prev, -kExact * (1.0 + std::fabs(v))) << phi_deg << " " << th;
      prev = v;
      const double w = plain.evaluate(th, phi_deg * kDeg).value;
      if (w - prev_plain < -1e-9) plain_overshoots = true;
      prev_plain = w;
    }
  }
  EXPECT_TRUE(plain_overshoots) << "the data do not make plain makima overshoot: the test is too weak";
}

}  // namespace
