// The linear surface's own properties (core/linear_surface.hpp); what it
// shares with the other interpolators is in test_interpolators.cpp. Truth:
// closed forms exactly linear in the interpolation variables (toolface along
// the rows, ln theta or 1 / sin theta across them), and each row's nodes
// sorted here by the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <plumb/core/correction.hpp>

#include "core/linear_surface.hpp"
#include "core/triangulation.hpp"
#include "interp_grid.hpp"

namespace {

using plumb::AcrossRows;
using plumb::Extrapolation;
using plumb::GridNode;
using plumb::LinearOptions;
using plumb::LinearSurface;
using plumb::NodeGrid;
using plumb::Region;
using namespace plumb::test;

constexpr double kExact = 1e-12;

double inverse_sine_plane(double theta, double phi) { return 0.4 - 0.02 / std::sin(theta) + 0.3 * phi; }
double log_plane(double theta, double phi) { return 0.7 - 1.3 * std::log(theta) + 0.3 * phi; }

// v = a + b w(theta) + c phi with w the across-row variable is reproduced to
// rounding wherever neither row's polyline piece spans the seam.
TEST(LinearSurface, ReproducesDataLinearInToolfaceAndInItsAcrossRowVariable) {
  struct Case {
    AcrossRows across;
    double (*f)(double, double);
  };
  for (const Case c : {Case{AcrossRows::log_theta, log_plane}, Case{AcrossRows::inverse_sine, inverse_sine_plane}}) {
    const NodeGrid g = make_grid(StandShape{}, c.f);
    const InsideSampler in(g);
    const LinearSurface s(g, LinearOptions{Extrapolation::inverse_sine, c.across});
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> phi(60.0 * kDeg, 300.0 * kDeg);
    for (int q = 0; q < 20000; ++q) {
      const double th = in.theta(rng);
      const double ph = phi(rng);
      const auto r = s.evaluate(th, ph);
      ASSERT_EQ(r.region, Region::inside);
      ASSERT_NEAR(r.value, c.f(th, ph), kExact * 10.0) << th << " " << ph;
    }
  }
}

// The other variable is not reproduced: the 1 / sin theta shape between rows
// a factor 2 apart in theta is convex in ln theta, so linear in ln theta
// misses it between the rows (and the triangulation, linear in ln theta on its
// triangles, too), while linear in 1 / sin theta has it exactly.
TEST(LinearSurface, OnlyTheInverseSineVariableFollowsA_1OverSinShapeBetweenRows) {
  auto f = [](double theta, double phi) { return 0.05 * std::cos(phi) / std::sin(theta); };
  StandShape shape;
  shape.inc_jitter = 0.0;
  shape.shift_deg_at_lowest = 0.0;
  shape.phi_jitter_deg = 0.0;
  shape.roll_offset_deg = 0.0;  // nodes at phi = 0, 30, ...: query on the nodes' toolfaces
  const NodeGrid g = make_grid(shape, f);
  const LinearSurface by_log(g, LinearOptions{Extrapolation::inverse_sine, AcrossRows::log_theta});
  const LinearSurface by_sine(g, LinearOptions{Extrapolation::inverse_sine, AcrossRows::inverse_sine});
  double worst_log = 0.0, worst_sine = 0.0;
  for (double inc_deg : {0.35, 0.7, 1.4, 2.8, 5.6, 11.3})
    for (int j = 0; j < 12; ++j) {
      const double th = inc_deg * kDeg, ph = 30.0 * j * kDeg;
      worst_log = std::max(worst_log, std::fabs(by_log.evaluate(th, ph).value - f(th, ph)));
      worst_sine = std::max(worst_sine, std::fabs(by_sine.evaluate(th, ph).value - f(th, ph)));
    }
  EXPECT_LT(worst_sine, 1e-12 * 1e3);  // values up to ~8
  // Midway in ln theta between rows theta and 2 theta, linear in ln theta
  // gives (1/theta + 1/(2 theta)) / 2 against 1/(sqrt(2) theta): 6 % too much.
  EXPECT_GT(worst_log, 0.05 * 0.05 / std::sin(0.35 * kDeg));
}

// On every row's curve (linear in phi and in the across-row variable between
// two neighbouring nodes) the value is the straight line between the nodes.
TEST(LinearSurface, AlongEachRowIsLinearBetweenItsNodes) {
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  for (AcrossRows across : {AcrossRows::log_theta, AcrossRows::inverse_sine}) {
    const LinearSurface s(g, LinearOptions{Extrapolation::hold, across});
    for (std::size_t i = 0; i < g.row_count(); ++i) {
      std::vector<GridNode> row(g.row(i).begin(), g.row(i).end());
      for (auto& n : row) n.phi_rad = std::fmod(n.phi_rad + 4.0 * kPi, kTwoPi);
      std::sort(row.begin(), row.end(), [](const GridNode& a, const GridNode& b) { return a.phi_rad < b.phi_rad; });
      for (std::size_t k = 0; k + 1 < row.size(); ++k)
        for (double t : {0.25, 0.5, 0.75}) {
          const GridNode& a = row[k];
          const GridNode& b = row[k + 1];
          const double ph = a.phi_rad + t * (b.phi_rad - a.phi_rad);
          // The row curve: linear in phi and in the across-row variable.
          const double th = across == AcrossRows::log_theta
                                ? std::exp(std::log(a.theta_rad) + t * (std::log(b.theta_rad) - std::log(a.theta_rad)))
                                : std::asin(1.0 / (1.0 / std::sin(a.theta_rad) +
                                                   t * (1.0 / std::sin(b.theta_rad) - 1.0 / std::sin(a.theta_rad))));
          EXPECT_NEAR(s.evaluate(th, ph).value, a.value + t * (b.value - a.value), 1e-9) << "row " << i << " k " << k;
        }
    }
  }
}

// The triangulation and the linear surface share the row polylines but not
// the strips: on data with a toolface-and-inclination cross term they differ
// inside the strips and agree on the rows.
TEST(LinearSurface, DiffersFromTheTriangulationOnlyInsideTheStrips) {
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  const LinearSurface lin(g, LinearOptions{Extrapolation::inverse_sine, AcrossRows::log_theta});
  const plumb::Triangulation tri(g, plumb::TriangulationOptions{Extrapolation::inverse_sine});
  for (std::size_t i = 0; i < g.row_count(); ++i)
    for (const GridNode& n : g.row(i)) EXPECT_NEAR(lin.evaluate(n.theta_rad, n.phi_rad).value, n.value, kExact);
  double worst = 0.0;
  for (double inc_deg : {0.35, 0.7, 1.4, 2.8, 5.6, 11.3})
    for (int j = 0; j < 24; ++j) {
      const double th = inc_deg * kDeg, ph = (7.5 + 15.0 * j) * kDeg;
      worst = std::max(worst, std::fabs(lin.evaluate(th, ph).value - tri.evaluate(th, ph).value));
    }
  EXPECT_GT(worst, 1e-3);
}

// Where the rows share their toolfaces, the surface is bilinear in (phi, w)
// on each cell: a product (a + b u)(c + d phi), a toolface term whose
// amplitude changes across the rows as the residual errors' does, is
// reproduced exactly. A triangulation of the same cells is linear on each
// triangle and misses the cross term b d u phi whichever diagonal it takes.
TEST(LinearSurface, ReproducesACrossTermOfToolfaceAndInclinationOnSharedToolfaces) {
  auto f = [](double theta, double phi) { return (0.7 - 1.3 * std::log(theta)) * (0.2 + 0.9 * phi); };
  StandShape shape;
  shape.inc_jitter = 0.0;
  shape.shift_deg_at_lowest = 0.0;
  shape.phi_jitter_deg = 0.0;
  const NodeGrid g = make_grid(shape, f);
  const InsideSampler in(g);
  const LinearSurface lin(g, LinearOptions{Extrapolation::inverse_sine, AcrossRows::log_theta});
  const plumb::Triangulation tri(g, plumb::TriangulationOptions{Extrapolation::inverse_sine});
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> phi(60.0 * kDeg, 300.0 * kDeg);
  double worst_tri = 0.0;
  for (int q = 0; q < 5000; ++q) {
    const double th = in.theta(rng);
    const double ph = phi(rng);
    ASSERT_NEAR(lin.evaluate(th, ph).value, f(th, ph), kExact * 100.0) << th << " " << ph;
    worst_tri = std::max(worst_tri, std::fabs(tri.evaluate(th, ph).value - f(th, ph)));
  }
  // A cell is ln 2 by 30 deg: the cross term's error reaches b d ln2 (pi/6) / 4.
  EXPECT_GT(worst_tri, 0.5 * 1.3 * 0.9 * std::log(2.0) * (kPi / 6.0) / 4.0);
}

TEST(LinearSurface, IsAMethodOfTheCorrector) {
  EXPECT_EQ(plumb::parse_method("linear"), plumb::InterpolationMethod::linear);
  EXPECT_STREQ(plumb::method_name(plumb::InterpolationMethod::linear), "linear");
}

}  // namespace
