// Triangulation of the node grid (core/triangulation.hpp): what is its own.
// Independent truth: planes in (u, phi), the defining property that the
// surface is linear along every row edge, and the triangle count of the
// zipper. What it shares with the spline surface (nodes, linear data, seam,
// regions, extrapolation, the node grid's validation) is tested on both in
// test_interpolators.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <plumb/core/error.hpp>

#include "core/triangulation.hpp"
#include "interp_grid.hpp"

namespace {

using plumb::Extrapolation;
using plumb::GridNode;
using plumb::NodeGrid;
using plumb::Region;
using plumb::Triangulation;
using plumb::TriangulationOptions;
using namespace plumb::test;

constexpr double kExact = 1e-12;      // planes reproduced to rounding (values O(1))
constexpr double kContinuity = 1e-9;  // both sides of a seam or row boundary
constexpr double kStep = 1e-12;       // relative / absolute step across a boundary

// A strip of two rows of J nodes has 2 J triangles: 7 rows x 12 positions
// give 6 x 24.
TEST(Triangulation, ZipsEveryStripIntoTwiceAsManyTrianglesAsPositions) {
  const NodeGrid g = make_grid(StandShape{}, linear_in_u);
  EXPECT_EQ(Triangulation(g).triangle_count(), 6u * 24u);
  StandShape eight;
  eight.inc_deg = {0.5, 2.0, 8.0};
  eight.positions = 8;
  EXPECT_EQ(Triangulation(make_grid(eight, linear_in_u)).triangle_count(), 2u * 16u);
}

// Every plane a + b u + c phi (phi the node's toolface in [0, 2 pi)) is
// reproduced in each triangle that does not span the seam; queries at
// 60..300 deg lie in such triangles (the nodes near the seam are within
// about 12 deg of it).
TEST(Triangulation, ReproducesPlanesInTrianglesAwayFromTheSeam) {
  auto f = [](double theta, double phi) { return 0.2 + 0.9 * phi - 0.4 * std::log(theta); };
  const NodeGrid g = make_grid(StandShape{}, f);
  const Triangulation t(g);
  const InsideSampler in(g);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> phi(60.0 * kDeg, 300.0 * kDeg);
  for (int q = 0; q < 20000; ++q) {
    const double th = in.theta(rng);
    const double ph = phi(rng);
    ASSERT_NEAR(t.evaluate(th, ph).value, f(th, ph), kExact * 10.0) << th << " " << ph;
  }
}

// Along a row edge (between two phi-neighbours of a row) the surface is the
// linear interpolation of the two nodes, from the strip below and from the
// strip above alike: the midpoint gives the nodes' mean on both sides.
TEST(Triangulation, ContinuousAcrossEveryRowAndLinearAlongRowEdges) {
  for (Extrapolation below : {Extrapolation::hold, Extrapolation::linear_log, Extrapolation::inverse_sine}) {
    const NodeGrid g = make_grid(StandShape{}, wiggly);
    const Triangulation t(g, TriangulationOptions{below});
    for (std::size_t i = 0; i < g.row_count(); ++i) {
      std::vector<GridNode> row(g.row(i).begin(), g.row(i).end());
      std::sort(row.begin(), row.end(), [](const GridNode& a, const GridNode& b) { return a.phi_rad < b.phi_rad; });
      for (std::size_t k = 0; k < row.size(); ++k) {
        const GridNode& a = row[k];
        const GridNode& b = row[(k + 1) % row.size()];
        const double phi_b = k + 1 < row.size() ? b.phi_rad : b.phi_rad + kTwoPi;
        const double phi_m = 0.5 * (a.phi_rad + phi_b);
        const double u_m = 0.5 * (std::log(a.theta_rad) + std::log(b.theta_rad));
        const double expected = 0.5 * (a.value + b.value);
        const plumb::Interpolated lo = t.evaluate(std::exp(u_m - kStep), phi_m);
        const plumb::Interpolated hi = t.evaluate(std::exp(u_m + kStep), phi_m);
        EXPECT_NEAR(lo.value, expected, kContinuity) << "row " << i << " edge " << k;
        EXPECT_NEAR(hi.value, expected, kContinuity) << "row " << i << " edge " << k;
        EXPECT_EQ(lo.region, i == 0 ? Region::below : Region::inside);
        EXPECT_EQ(hi.region, i + 1 == g.row_count() ? Region::above : Region::inside);
      }
    }
  }
}

TEST(Triangulation, RefusesAStripThatWouldFoldWithTheRowsNamed) {
  // Upper row rises steeply between two close nodes to the right of the
  // lower node: the zipper's triangle (lower 0, upper 0, upper 1) is folded.
  // (The upper row's third node at 4.2 rad leaves no toolface gap above pi,
  // which the node grid refuses.)
  std::vector<std::vector<GridNode>> rows{
      {{std::exp(-1.01), 0.0, 0.0}, {std::exp(-1.5), 2.0, 0.0}, {std::exp(-1.5), 4.0, 0.0}},
      {{std::exp(-0.99), 1.0, 0.0}, {std::exp(-0.5), 1.1, 0.0}, {std::exp(-0.5), 4.2, 0.0}}};
  const NodeGrid g(std::move(rows));
  try {
    const Triangulation t(g);
    FAIL() << "folded strip accepted";
  } catch (const plumb::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("rows 0 and 1"), std::string::npos) << e.what();
  }
}

// Two rows (the smallest table) of three positions: 6 triangles; a plane in
// (u, phi) is reproduced away from the seam, and the seam stays continuous.
TEST(Triangulation, SmallestGridIsSixTrianglesAndReproducesAPlane) {
  auto f = [](double theta, double phi) { return 1.0 + 2.0 * std::log(theta) + 0.5 * phi; };
  std::vector<std::vector<GridNode>> rows(2);
  for (double phi : {0.5, 2.5, 4.5}) rows[0].push_back({0.01, phi, f(0.01, phi)});
  for (double phi : {0.7, 2.6, 4.4}) rows[1].push_back({0.02, phi, f(0.02, phi)});
  const NodeGrid g(std::move(rows));
  const Triangulation t(g);
  EXPECT_EQ(t.triangle_count(), 6u);
  for (double phi : {1.0, 2.0, 3.0, 4.0})
    for (double theta : {0.011, 0.015, 0.019}) EXPECT_NEAR(t.evaluate(theta, phi).value, f(theta, phi), kExact);
  EXPECT_NEAR(t.evaluate(0.014, kTwoPi - kStep).value, t.evaluate(0.014, kStep).value, kContinuity);
}

}  // namespace
