// What the three table interpolators (core/triangulation.hpp,
// core/spline_surface.hpp, core/linear_surface.hpp) share, as one typed
// suite over all three, and the
// validation of the node grid they share (plumb/core/node_grid.hpp). Independent
// truth: closed-form data (v = a + b ln theta, v = a + c phi, v = a + c /
// sin theta), the node values themselves, each row's theta range, and a
// toolface error computed directly from a biased accelerometer reading.
// Method-specific properties stay in test_triangulation.cpp,
// test_spline_surface.cpp and test_linear_surface.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <plumb/core/error.hpp>

#include "core/linear_surface.hpp"
#include "core/spline_surface.hpp"
#include "core/triangulation.hpp"
#include "interp_grid.hpp"

namespace {

using plumb::Extrapolation;
using plumb::GridNode;
using plumb::Interpolated;
using plumb::NodeGrid;
using plumb::Region;
using namespace plumb::test;

constexpr double kExact = 1e-12;      // to rounding, values O(1)
constexpr double kContinuity = 1e-9;  // both sides of a seam or row boundary
constexpr double kStep = 1e-12;       // step across a boundary (rad, or relative in theta)

constexpr Extrapolation kRules[] = {Extrapolation::hold, Extrapolation::linear_log, Extrapolation::inverse_sine};

// Each method with its default options (make) and with every variant of its
// options that changes the surface (variants); the below rule is the
// test's.
struct TriangulationMethod {
  using Interpolator = plumb::Triangulation;
  static Interpolator make(const NodeGrid& g, Extrapolation below) {
    return Interpolator(g, plumb::TriangulationOptions{below});
  }
  static std::vector<Interpolator> variants(const NodeGrid& g, Extrapolation below) {
    return {Interpolator(g, plumb::TriangulationOptions{below})};
  }
  // Toolfaces whose triangles do not span the seam (the nodes next to it are
  // within about 12 deg of it).
  static constexpr double kLinearPhiFromDeg = 60.0, kLinearPhiToDeg = 300.0;
};
struct SplineMethod {
  using Interpolator = plumb::SplineSurface;
  static Interpolator make(const NodeGrid& g, Extrapolation below) {
    return Interpolator(g, plumb::SplineOptions{below, plumb::SlopeLimit::hyman});
  }
  static std::vector<Interpolator> variants(const NodeGrid& g, Extrapolation below) {
    return {Interpolator(g, plumb::SplineOptions{below, plumb::SlopeLimit::hyman}),
            Interpolator(g, plumb::SplineOptions{below, plumb::SlopeLimit::none})};
  }
  // Toolfaces whose row pieces' makima stencils (two nodes either side) do
  // not reach the seam.
  static constexpr double kLinearPhiFromDeg = 120.0, kLinearPhiToDeg = 240.0;
};

struct LinearMethod {
  using Interpolator = plumb::LinearSurface;
  static Interpolator make(const NodeGrid& g, Extrapolation below) {
    return Interpolator(g, plumb::LinearOptions{below, plumb::AcrossRows::log_theta});
  }
  static std::vector<Interpolator> variants(const NodeGrid& g, Extrapolation below) {
    return {Interpolator(g, plumb::LinearOptions{below, plumb::AcrossRows::log_theta}),
            Interpolator(g, plumb::LinearOptions{below, plumb::AcrossRows::inverse_sine})};
  }
  // Toolfaces where neither row's polyline piece spans the seam (the nodes
  // next to it are within about 12 deg of it).
  static constexpr double kLinearPhiFromDeg = 60.0, kLinearPhiToDeg = 300.0;
};

template <class Method>
class Interpolators : public ::testing::Test {
 protected:
  static auto variants(const NodeGrid& g, Extrapolation below = Extrapolation::inverse_sine) {
    return Method::variants(g, below);
  }
  static auto make(const NodeGrid& g, Extrapolation below = Extrapolation::inverse_sine) {
    return Method::make(g, below);
  }
};

struct MethodName {
  template <class Method>
  static std::string GetName(int /*index*/) {
    if (std::is_same_v<Method, TriangulationMethod>) return "Triangulation";
    return std::is_same_v<Method, SplineMethod> ? "SplineSurface" : "LinearSurface";
  }
};
using Methods = ::testing::Types<TriangulationMethod, SplineMethod, LinearMethod>;
TYPED_TEST_SUITE(Interpolators, Methods, MethodName);

TYPED_TEST(Interpolators, PassesThroughEveryNode) {
  auto inverse_sine = [](double theta, double phi) { return std::sin(3.0 * phi) / std::sin(theta) * 1e-3; };
  for (const std::function<double(double, double)>& f :
       {std::function<double(double, double)>(wiggly), std::function<double(double, double)>(inverse_sine)}) {
    const NodeGrid g = make_grid(StandShape{}, f);
    for (const auto& s : this->variants(g))
      for (std::size_t i = 0; i < g.row_count(); ++i)
        for (const GridNode& n : g.row(i)) {
          const Interpolated r = s.evaluate(n.theta_rad, n.phi_rad);
          EXPECT_EQ(r.region, Region::inside) << "row " << i;
          EXPECT_NEAR(r.value, n.value, kExact * (1.0 + std::fabs(n.value))) << "row " << i;
        }
  }
}

// v = a + b u: the triangulation's planes are this plane; the spline's value
// rows are the same affine map of its u rows (makima and Hyman's limit
// commute with affine maps of the data), so the points across rows are
// collinear and the across-row spline is that line. (The spline without the
// limit on its value rows is not: its u rows are always Hyman-limited.)
TYPED_TEST(Interpolators, ReproducesDataLinearInLogInclinationEverywhereInside) {
  const NodeGrid g = make_grid(StandShape{}, linear_in_u);
  const InsideSampler in(g);
  const auto s = this->make(g);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> phi(0.0, kTwoPi);
  for (int q = 0; q < 20000; ++q) {
    const double th = in.theta(rng);
    const double ph = phi(rng);
    const Interpolated r = s.evaluate(th, ph);
    ASSERT_EQ(r.region, Region::inside);
    ASSERT_NEAR(r.value, linear_in_u(th, ph), kExact * 10.0) << th << " " << ph;
  }
}

// "Linear in toolface" for a periodic coordinate: v = a + c phi with phi the
// node's toolface in [0, 2 pi) is reproduced where the method's pieces do not
// reach across the seam phi = 0/2 pi (there phi itself jumps by 2 pi).
TYPED_TEST(Interpolators, ReproducesDataLinearInToolfaceAwayFromTheSeam) {
  auto f = [](double /*theta*/, double phi) { return 0.2 + 0.9 * phi; };
  const NodeGrid g = make_grid(StandShape{}, f);
  const InsideSampler in(g);
  for (const auto& s : this->variants(g)) {
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> phi(TypeParam::kLinearPhiFromDeg * kDeg, TypeParam::kLinearPhiToDeg * kDeg);
    for (int q = 0; q < 20000; ++q) {
      const double th = in.theta(rng);
      const double ph = phi(rng);
      ASSERT_NEAR(s.evaluate(th, ph).value, f(th, ph), kExact * 10.0) << th << " " << ph;
    }
  }
}

TYPED_TEST(Interpolators, ContinuousAcrossToolfaceZero) {
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  for (Extrapolation below : kRules)
    for (const auto& s : this->variants(g, below)) {
      std::mt19937_64 rng(13);
      std::uniform_real_distribution<double> lu(std::log(0.1 * kDeg), std::log(20.0 * kDeg));
      for (int q = 0; q < 2000; ++q) {
        const double th = std::exp(lu(rng));  // below, inside and above the table
        const Interpolated a = s.evaluate(th, kTwoPi - kStep);
        const Interpolated b = s.evaluate(th, kStep);
        ASSERT_EQ(a.region, b.region) << th;
        ASSERT_NEAR(a.value, b.value, kContinuity) << th;
        ASSERT_NEAR(s.evaluate(th, -kStep).value, b.value, kContinuity) << th;
        ASSERT_NEAR(s.evaluate(th, 0.5 + 4.0 * kTwoPi).value, s.evaluate(th, 0.5).value, kExact) << th;
      }
    }
}

// At the lowest and the highest row the region changes (below / inside /
// above); the value must not jump, whatever the extrapolation rule. At a
// node's toolface the row curve passes through the node, so a relative step
// in theta crosses it.
TYPED_TEST(Interpolators, ContinuousAcrossTheLowestAndHighestRows) {
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  for (Extrapolation below : kRules)
    for (const auto& s : this->variants(g, below))
      for (std::size_t i : {std::size_t{0}, g.row_count() - 1})
        for (const GridNode& n : g.row(i)) {
          const Interpolated lo = s.evaluate(n.theta_rad * (1.0 - kStep), n.phi_rad);
          const Interpolated hi = s.evaluate(n.theta_rad * (1.0 + kStep), n.phi_rad);
          EXPECT_NEAR(lo.value, n.value, kContinuity);
          EXPECT_NEAR(hi.value, n.value, kContinuity);
          EXPECT_EQ(lo.region, i == 0 ? Region::below : Region::inside);
          EXPECT_EQ(hi.region, i == 0 ? Region::inside : Region::above);
        }
}

// Below the lowest row's smallest theta every query is below, above the top
// row's largest one it is above, between the lowest row's largest and the
// top row's smallest it is inside, whatever the toolface; and the nodes of
// every row, the lowest and top included, are inside.
TYPED_TEST(Interpolators, RegionOfAQueryIsBelowInsideOrAboveTheRows) {
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  const auto [low_min, low_max] = row_theta_range(g, 0);
  const auto [top_min, top_max] = row_theta_range(g, g.row_count() - 1);
  for (const auto& s : this->variants(g)) {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> phi(-kTwoPi, 2.0 * kTwoPi);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int q = 0; q < 5000; ++q) {
      const double ph = phi(rng);
      const double below = low_min * std::exp(-6.0 * unit(rng)) * (1.0 - kStep);
      const double inside = low_max * std::pow(top_min / low_max, unit(rng));
      const double above = top_max * std::exp(1.5 * unit(rng)) * (1.0 + kStep);
      ASSERT_EQ(s.evaluate(below, ph).region, Region::below) << below << " " << ph;
      ASSERT_EQ(s.evaluate(inside, ph).region, Region::inside) << inside << " " << ph;
      ASSERT_EQ(s.evaluate(above, ph).region, Region::above) << above << " " << ph;
    }
  }
}

// Above the top row the top row's value at that phi is held: a calibration
// table's top row is the reference, with values 0; with other values, at the
// top row's node toolfaces the held value is the node's.
TYPED_TEST(Interpolators, AboveTheTopRowHoldsTheTopRowValue) {
  auto zero_on_top = [](double theta, double phi) { return theta > 12.0 * kDeg ? 0.0 : wiggly(theta, phi); };
  const NodeGrid reference = make_grid(StandShape{}, zero_on_top);
  for (const auto& s : this->variants(reference))
    for (double inc_deg : {17.0, 30.0, 89.0})
      for (double phi_deg : {0.0, 100.0, 359.9}) {
        const Interpolated r = s.evaluate(inc_deg * kDeg, phi_deg * kDeg);
        EXPECT_EQ(r.region, Region::above);
        EXPECT_EQ(r.value, 0.0);
      }
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  for (const auto& s : this->variants(g))
    for (const GridNode& n : g.row(g.row_count() - 1))
      for (double inc_deg : {17.0, 30.0, 89.0}) {
        const Interpolated r = s.evaluate(inc_deg * kDeg, n.phi_rad);
        EXPECT_EQ(r.region, Region::above);
        EXPECT_NEAR(r.value, n.value, kExact);
      }
}

// Each rule is exact on the data it models. Rows of constant theta; where the
// data vary with phi along a row, every row has the same node toolfaces and
// the queries are at them (the row curves are exact there); data that do not
// vary along a row are exact at every toolface.
TYPED_TEST(Interpolators, ExtrapolationBelowIsExactOnItsModelData) {
  struct Case {
    Extrapolation rule;
    std::function<double(double, double)> f;
    bool varies_with_phi;
  };
  const Case cases[] = {
      // a residual transverse accelerometer bias: dphi ~ c(phi) / sin(theta)
      {Extrapolation::inverse_sine, [](double th, double ph) { return 0.3 + std::cos(ph) * 0.002 / std::sin(th); },
       true},
      {Extrapolation::inverse_sine, [](double th, double /*ph*/) { return 0.3 - 0.002 / std::sin(th); }, false},
      {Extrapolation::linear_log, linear_in_u, false},
      {Extrapolation::hold, [](double /*th*/, double ph) { return 1.0 + 0.5 * std::cos(ph); }, true}};
  for (const Case& c : cases) {
    StandShape shape;
    shape.inc_jitter = 0.0;
    if (c.varies_with_phi) {
      shape.shift_deg_at_lowest = 0.0;
      shape.phi_jitter_deg = 0.0;
    }
    const NodeGrid g = make_grid(shape, c.f);
    std::vector<double> phis;
    for (const GridNode& n : g.row(0)) phis.push_back(n.phi_rad);
    if (!c.varies_with_phi)
      for (int k = 0; k < 50; ++k) phis.push_back(kTwoPi * (k + 0.37) / 50.0);
    for (const auto& s : this->variants(g, c.rule))
      for (double ph : phis)
        for (double inc_deg : {0.01, 0.05, 0.1, 0.2, 0.249}) {
          const Interpolated r = s.evaluate(inc_deg * kDeg, ph);
          EXPECT_EQ(r.region, Region::below);
          const double truth = c.f(inc_deg * kDeg, ph);
          EXPECT_NEAR(r.value, truth, kExact * (1.0 + std::fabs(truth)))
              << static_cast<int>(c.rule) << " " << inc_deg << " " << ph;
        }
  }
}

// Physical check of the inverse_sine rule: a residual transverse accelerometer
// bias b (normalised units) turns the toolface of a tool at (theta, phi) into
// atan2(sin(theta) sin(phi) + b, sin(theta) cos(phi)); its error is
// -b cos(phi) / sin(theta) to first order, exactly the rule's form. Truth here
// is that reading computed directly; the table has the stand's rows.
TYPED_TEST(Interpolators, InverseSineExtrapolationFollowsAResidualAccelerometerBias) {
  constexpr double kBias = 1e-4;
  auto err_deg = [](double theta, double phi) {
    const double c = std::atan2(std::sin(theta) * std::sin(phi) + kBias, std::sin(theta) * std::cos(phi));
    return std::remainder(phi - c, kTwoPi) / kDeg;
  };
  StandShape shape;
  shape.inc_jitter = 0.0;
  shape.shift_deg_at_lowest = 0.0;
  shape.phi_jitter_deg = 0.0;
  const NodeGrid g = make_grid(shape, err_deg);
  const Extrapolation rules[3] = {Extrapolation::inverse_sine, Extrapolation::linear_log, Extrapolation::hold};
  const std::size_t n_variants = this->variants(g).size();
  for (std::size_t v = 0; v < n_variants; ++v) {
    double worst[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < 3; ++r) {
      const auto s = this->variants(g, rules[r])[v];
      for (const GridNode& n : g.row(0))
        for (double inc_deg : {0.1, 0.15, 0.2})
          worst[r] = std::max(
              worst[r], std::fabs(s.evaluate(inc_deg * kDeg, n.phi_rad).value - err_deg(inc_deg * kDeg, n.phi_rad)));
    }
    // Measured: 4.3e-2, 1.1, 2.0 deg (the bias moves the toolface by up to 3.3 deg at 0.1 deg).
    EXPECT_LT(worst[0], 0.05) << "variant " << v;
    EXPECT_LT(worst[0], 0.1 * worst[1]) << "variant " << v;
    EXPECT_LT(worst[0], 0.05 * worst[2]) << "variant " << v;
  }
}

TYPED_TEST(Interpolators, RefusesQueriesWithoutAToolface) {
  const NodeGrid g = make_grid(StandShape{}, wiggly);
  for (const auto& s : this->variants(g)) {
    EXPECT_THROW((void)s.evaluate(0.0, 1.0), std::domain_error);
    EXPECT_THROW((void)s.evaluate(-0.1, 1.0), std::domain_error);
    EXPECT_THROW((void)s.evaluate(std::nan(""), 1.0), std::domain_error);
    EXPECT_THROW((void)s.evaluate(INFINITY, 1.0), std::domain_error);
    EXPECT_THROW((void)s.evaluate(0.01, std::nan("")), std::domain_error);
    EXPECT_THROW((void)s.evaluate(0.01, INFINITY), std::domain_error);
  }
}

// Two rows (the smallest table) of three positions; row 1 is 5 everywhere at
// constant theta, so halfway in u at a node of row 0 the value is halfway
// between that node's value and 5 (a triangle with that node and an edge of
// row 1; the line across two rows).
TYPED_TEST(Interpolators, SmallestGridTwoRowsThreePositions) {
  std::vector<std::vector<GridNode>> rows{{{0.01, 0.0, 1.0}, {0.01, 2.0, 2.0}, {0.01, 4.0, 3.0}},
                                          {{0.02, 0.1, 5.0}, {0.02, 2.1, 5.0}, {0.02, 4.1, 5.0}}};
  const NodeGrid g(std::move(rows));
  for (const auto& s : this->variants(g)) {
    EXPECT_NEAR(s.evaluate(0.01, 2.0).value, 2.0, kExact);
    EXPECT_NEAR(s.evaluate(0.02, 3.0).value, 5.0, kExact);
  }
  // Midway in ln theta: the mean of the rows for every method's default
  // (linear in ln theta between two rows; not the linear surface's 1 / sin
  // theta variant).
  const auto s = this->make(g);
  EXPECT_NEAR(s.evaluate(std::sqrt(0.01 * 0.02), 2.0).value, 3.5, kExact);
  EXPECT_NEAR(s.evaluate(std::sqrt(0.01 * 0.02), 4.0).value, 4.0, kExact);
}

std::string grid_error(std::vector<std::vector<GridNode>> rows) {
  try {
    const NodeGrid g(std::move(rows));
  } catch (const plumb::DataError& e) {
    return e.what();
  }
  return "";
}

// Both interpolators take a validated NodeGrid; it refuses what neither could
// interpolate, naming the row and node.
TEST(NodeGrid, RefusesDegenerateGridsWithAMessageNamingRowAndNode) {
  const double t0 = 0.25 * kDeg, t1 = 0.5 * kDeg;
  auto row = [](double theta, std::size_t n) {
    std::vector<GridNode> r;
    for (std::size_t j = 0; j < n; ++j)
      r.push_back({theta, kTwoPi * static_cast<double>(j) / static_cast<double>(n), 0.0});
    return r;
  };
  EXPECT_NE(grid_error({row(t0, 4)}).find("at least 2"), std::string::npos);
  EXPECT_NE(grid_error({row(t0, 2), row(t1, 2)}).find("at least 3"), std::string::npos);
  EXPECT_NE(grid_error({row(t0, 4), row(t1, 5)}).find("row 1 has 5 nodes"), std::string::npos);
  auto bad = [&](std::size_t i, std::size_t j, GridNode n) {
    std::vector<std::vector<GridNode>> rows{row(t0, 4), row(t1, 4)};
    rows[i][j] = n;
    return grid_error(std::move(rows));
  };
  EXPECT_NE(bad(1, 2, {0.0, 1.0, 0.0}).find("row 1 node 2: theta_rad"), std::string::npos);
  EXPECT_NE(bad(1, 2, {std::nan(""), 1.0, 0.0}).find("row 1 node 2: theta_rad"), std::string::npos);
  EXPECT_NE(bad(1, 2, {kPi / 2, 1.0, 0.0}).find("row 1 node 2: theta_rad"), std::string::npos);
  EXPECT_NE(bad(0, 3, {t0, INFINITY, 0.0}).find("row 0 node 3: phi_rad"), std::string::npos);
  EXPECT_NE(bad(0, 1, {t0, 1.0, std::nan("")}).find("row 0 node 1: value"), std::string::npos);
  EXPECT_NE(bad(0, 1, {t0, kTwoPi, 0.0}).find("row 0: nodes 0 and 1 have the same toolface"),
            std::string::npos);                                                          // = node 0 mod 2 pi
  EXPECT_NE(bad(0, 1, {0.6 * kDeg, 1.0, 0.0}).find("rows 0 and 1"), std::string::npos);  // overlapping ranges
  EXPECT_EQ(bad(0, 1, {0.3 * kDeg, 1.0, 0.0}), "");                                      // a valid variation
  // Nodes that leave more than half the circle empty: 0, 10, 20 deg (340 deg
  // from node 2 round to node 0); 0, 120, 240 deg leave 120.
  auto at = [](double theta, std::vector<double> phi_deg) {
    std::vector<GridNode> r;
    for (double p : phi_deg) r.push_back({theta, p * kDeg, 0.0});
    return r;
  };
  EXPECT_NE(grid_error({at(t0, {0, 120, 240}), at(t1, {10, 20, 0})})
                .find("node grid: row 1: no node between node 1 (20.00 deg) and node 2 (0.00 deg), a toolface gap "
                      "of 340.00 deg; a row's nodes must spread round the circle (no gap above 180 deg)"),
            std::string::npos);
  EXPECT_EQ(grid_error({at(t0, {0, 120, 240}), at(t1, {-179, 0, 179})}), "");  // gaps of 179, 179 and 2 deg
}

}  // namespace
