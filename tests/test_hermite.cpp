// 1-D makima / Hyman Hermite interpolation (plumb/core/hermite.hpp).
// Independent truth: Boost.Math's makima (Nick Thompson's implementation of
// Moler 2019 with Akima's end rule), closed forms (lines, sinusoids), and the
// defining property of Hyman's limit (monotone data stay monotone).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/interpolators/makima.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/hermite.hpp>

namespace {

using plumb::MakimaSpline;
using plumb::PeriodicMakimaSpline;
using plumb::SlopeLimit;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kExact = 1e-12;       // "exact" up to rounding, relative to the data's scale
constexpr double kBoostMatch = 1e-12;  // same formula, possibly different rounding order
constexpr int kSamplesPerInterval = 64;

std::vector<double> random_abscissae(std::mt19937_64& rng, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> gap(0.2, 2.0);
  std::vector<double> x(n);
  double acc = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = acc;
    acc += gap(rng);
  }
  const double scale = (hi - lo) / acc;  // total span < hi - lo: room for the periodic gap
  for (double& v : x) v = lo + v * scale;
  return x;
}

TEST(MakimaSpline, UnlimitedSlopesAndValuesMatchBoostMakima) {
  std::mt19937_64 rng(20240501);
  std::normal_distribution<double> value(0.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 4 + static_cast<std::size_t>(trial % 17);
    std::vector<double> x = random_abscissae(rng, n, -1.0, 7.0);
    std::vector<double> y(n);
    for (double& v : y) v = value(rng);
    const MakimaSpline ours(x, y, SlopeLimit::none);
    std::vector<double> bx = x, by = y;
    const boost::math::interpolators::makima<std::vector<double>> theirs(std::move(bx), std::move(by));
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_NEAR(ours.slopes()[k], theirs.prime(x[k]), kBoostMatch * (1.0 + std::fabs(ours.slopes()[k])))
          << "trial " << trial << " node " << k;
    for (std::size_t k = 0; k + 1 < n; ++k)
      for (int q = 0; q <= kSamplesPerInterval; ++q) {
        const double xq = q == kSamplesPerInterval ? x[k + 1] : x[k] + (x[k + 1] - x[k]) * q / kSamplesPerInterval;
        EXPECT_NEAR(ours(xq), theirs(xq), kBoostMatch * 10.0) << "trial " << trial << " x " << xq;
      }
  }
}

// The surface evaluates only a six-node window around a piece: its two slopes
// must be those of the whole set (identical arithmetic, so equal exactly).
TEST(MakimaSpline, PieceSlopesOfASixNodeWindowEqualTheWholeSetsSlopes) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> value(0.0, 2.0);
  for (SlopeLimit limit : {SlopeLimit::none, SlopeLimit::hyman})
    for (std::size_t n : {2u, 3u, 4u, 5u, 7u, 12u}) {
      const std::vector<double> x = random_abscissae(rng, n, 0.0, 3.0);
      std::vector<double> y(n);
      for (double& v : y) v = value(rng);
      const std::vector<double> all = plumb::makima_slopes(x, y, limit);
      for (std::size_t k = 0; k + 1 < n; ++k) {
        const std::size_t first = k >= 2 ? k - 2 : 0;
        const std::size_t last = std::min(n - 1, k + 3);
        const std::span<const double> wx(x.data() + first, last - first + 1);
        const std::span<const double> wy(y.data() + first, last - first + 1);
        const plumb::PieceSlopes p = plumb::makima_piece_slopes(wx, wy, k - first, limit);
        EXPECT_EQ(p.left, all[k]) << "n " << n << " k " << k;
        EXPECT_EQ(p.right, all[k + 1]) << "n " << n << " k " << k;
      }
    }
}

TEST(MakimaSpline, LinearDataReproducedExactlyWithAndWithoutLimit) {
  std::mt19937_64 rng(7);
  for (SlopeLimit limit : {SlopeLimit::none, SlopeLimit::hyman})
    for (std::size_t n : {2u, 3u, 4u, 9u}) {
      const std::vector<double> x = random_abscissae(rng, n, 0.5, 4.0);
      std::vector<double> y(n);
      for (std::size_t k = 0; k < n; ++k) y[k] = 1.25 - 3.5 * x[k];
      const MakimaSpline s(x, y, limit);
      for (double sl : s.slopes()) EXPECT_NEAR(sl, -3.5, kExact * 4.0);
      for (int q = 0; q <= 500; ++q) {
        const double xq = q == 500 ? x.back() : x.front() + (x.back() - x.front()) * q / 500.0;
        EXPECT_NEAR(s(xq), 1.25 - 3.5 * xq, kExact * 20.0) << "n " << n << " x " << xq;
      }
    }
}

TEST(MakimaSpline, PassesThroughEveryNode) {
  const std::vector<double> x{0.0, 0.3, 1.1, 1.2, 2.9, 4.0};
  const std::vector<double> y{3.0, -1.0, 2.5, 2.5, 0.1, 7.0};
  for (SlopeLimit limit : {SlopeLimit::none, SlopeLimit::hyman}) {
    const MakimaSpline s(x, y, limit);
    for (std::size_t k = 0; k < x.size(); ++k) EXPECT_EQ(s(x[k]), y[k]);
  }
}

// Hyman 1983: with the limit, monotone data give a monotone interpolant. The
// data sets are random, with flat stretches and very uneven spacing, which is
// where plain makima overshoots (counted, so the test shows it bites).
TEST(MakimaSpline, HymanLimitKeepsRandomMonotoneDataMonotone) {
  std::mt19937_64 rng(1983);
  std::uniform_real_distribution<double> step(0.0, 1.0);
  std::bernoulli_distribution flat(0.2), jump(0.15);
  int unlimited_violations = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = 2 + static_cast<std::size_t>(trial % 14);
    const std::vector<double> x = random_abscissae(rng, n, 0.0, 10.0);
    std::vector<double> y(n);
    const double sign = trial % 2 == 0 ? 1.0 : -1.0;
    y[0] = step(rng);
    for (std::size_t k = 1; k < n; ++k)
      y[k] = y[k - 1] + sign * (flat(rng) ? 0.0 : (jump(rng) ? 20.0 : 1.0) * step(rng));
    const MakimaSpline limited(x, y, SlopeLimit::hyman);
    const MakimaSpline plain(x, y, SlopeLimit::none);
    double prev = limited(x[0]);
    bool plain_monotone = true;
    double prev_plain = plain(x[0]);
    for (std::size_t k = 0; k + 1 < n; ++k)
      for (int q = 1; q <= kSamplesPerInterval; ++q) {
        const double xq = q == kSamplesPerInterval ? x[k + 1] : x[k] + (x[k + 1] - x[k]) * q / kSamplesPerInterval;
        const double v = limited(xq);
        ASSERT_GE(sign * (v - prev), -kExact * (1.0 + std::fabs(v))) << "trial " << trial << " x " << xq;
        prev = v;
        const double w = plain(xq);
        if (sign * (w - prev_plain) < -kExact * (1.0 + std::fabs(w))) plain_monotone = false;
        prev_plain = w;
      }
    if (!plain_monotone) ++unlimited_violations;
  }
  EXPECT_GT(unlimited_violations, 0) << "the data never made plain makima overshoot: the test is too weak";
}

TEST(HymanLimit, ClipsToThreeTimesTheSmallerSecantAndZeroesAtExtrema) {
  // Hand-worked cases of Hyman 1983 sec. 2.
  EXPECT_EQ(plumb::hyman_limit(10.0, 1.0, 2.0), 3.0);  // clipped to 3 min(|d|)
  EXPECT_EQ(plumb::hyman_limit(1.5, 1.0, 2.0), 1.5);   // inside the box: kept
  EXPECT_EQ(plumb::hyman_limit(-0.5, 1.0, 2.0), 0.0);  // against the data's sign
  EXPECT_EQ(plumb::hyman_limit(-10.0, -4.0, -1.0), -3.0);
  EXPECT_EQ(plumb::hyman_limit(0.7, 1.0, -1.0), 0.0);  // local maximum
  EXPECT_EQ(plumb::hyman_limit(0.7, 0.0, 1.0), 0.0);   // beside a flat secant
}

TEST(MakimaSpline, RefusesBadNodesWithAMessage) {
  const std::vector<double> one{1.0};
  EXPECT_THROW(MakimaSpline(one, one), plumb::DataError);
  const std::vector<double> x{0.0, 1.0, 1.0, 2.0};
  const std::vector<double> y{0.0, 1.0, 2.0, 3.0};
  try {
    MakimaSpline s(x, y);
    FAIL() << "repeated abscissa accepted";
  } catch (const plumb::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("index 2"), std::string::npos) << e.what();
  }
  const std::vector<double> nan_y{0.0, std::nan(""), 2.0, 3.0};
  const std::vector<double> good_x{0.0, 1.0, 2.0, 3.0};
  EXPECT_THROW(MakimaSpline(good_x, nan_y), plumb::DataError);
  const MakimaSpline s(good_x, y);
  EXPECT_THROW((void)s(3.5), std::domain_error);
  EXPECT_THROW((void)s(std::nan("")), std::domain_error);
}

TEST(PeriodicMakimaSpline, PassesThroughNodesGivenInAnyOrderAndRange) {
  const std::vector<double> x{5.0, 0.2 + kTwoPi, 1.0, -2.0, 3.0};  // -2 = 4.283 mod 2 pi
  const std::vector<double> y{1.0, 2.0, -3.0, 0.5, 4.0};
  const PeriodicMakimaSpline s(x, y, kTwoPi);
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(s(x[k]), y[k], kExact) << k;
  ASSERT_TRUE(std::is_sorted(s.x().begin(), s.x().end()));
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_EQ(s(s.x()[k]), s.y()[k]);
}

TEST(PeriodicMakimaSpline, ContinuousAcrossTheSeam) {
  std::mt19937_64 rng(360);
  std::normal_distribution<double> value(0.0, 5.0);
  for (SlopeLimit limit : {SlopeLimit::none, SlopeLimit::hyman}) {
    std::vector<double> x = random_abscissae(rng, 12, 0.1, kTwoPi);
    std::vector<double> y(12);
    for (double& v : y) v = value(rng);
    const PeriodicMakimaSpline s(x, y, kTwoPi, limit);
    constexpr double kEps = 1e-12;  // rad; slopes here are O(10) per rad
    EXPECT_NEAR(s(kTwoPi - kEps), s(kEps), 1e-9);
    EXPECT_NEAR(s(0.0), s(kTwoPi), 1e-12);
    EXPECT_NEAR(s(-kEps), s(kEps), 1e-9);
    for (double xq : {0.3, 2.0, 5.5}) EXPECT_NEAR(s(xq), s(xq + 3 * kTwoPi), 1e-12);
  }
}

// Periodic data that are linear in x on a window: the pieces whose makima
// stencil (two secants either side) stays in the window are exactly linear.
TEST(PeriodicMakimaSpline, LinearDataReproducedOnIntervalsAwayFromTheSeam) {
  std::vector<double> x, y;
  for (int j = 0; j < 12; ++j) {
    x.push_back(0.1 + j * kTwoPi / 12.0 + 0.05 * std::sin(j));
    y.push_back(2.0 + 0.75 * x.back());
  }
  for (SlopeLimit limit : {SlopeLimit::none, SlopeLimit::hyman}) {
    const PeriodicMakimaSpline s(x, y, kTwoPi, limit);
    for (std::size_t k = 2; k + 3 < x.size(); ++k)  // intervals [x_k, x_k+1] with d_(k-2)..d_(k+2) linear
      for (int q = 0; q <= kSamplesPerInterval; ++q) {
        const double xq = x[k] + (x[k + 1] - x[k]) * q / kSamplesPerInterval;
        EXPECT_NEAR(s(xq), 2.0 + 0.75 * xq, kExact * 10.0) << xq;
      }
  }
}

// Every Hyman-limited piece is monotone between its end values, so no piece
// overshoots even on wild periodic data.
TEST(PeriodicMakimaSpline, HymanPiecesStayBetweenTheirEndValues) {
  std::mt19937_64 rng(645);
  std::normal_distribution<double> value(0.0, 10.0);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 20);
    const std::vector<double> x = random_abscissae(rng, n, 0.0, kTwoPi);
    std::vector<double> y(n);
    for (double& v : y) v = value(rng);
    const PeriodicMakimaSpline s(x, y, kTwoPi, SlopeLimit::hyman);
    for (std::size_t k = 0; k < n; ++k) {
      const double x0 = s.x()[k];
      const double x1 = k + 1 < n ? s.x()[k + 1] : s.x()[0] + kTwoPi;
      const double y0 = s.y()[k];
      const double y1 = s.y()[(k + 1) % n];
      double prev = y0;
      for (int q = 1; q <= kSamplesPerInterval; ++q) {
        const double v = s(x0 + (x1 - x0) * q / kSamplesPerInterval);
        const double tol = kExact * (1.0 + std::fabs(v));
        ASSERT_GE(v, std::min(y0, y1) - tol);
        ASSERT_LE(v, std::max(y0, y1) + tol);
        ASSERT_GE((y1 >= y0 ? 1.0 : -1.0) * (v - prev), -tol);
        prev = v;
      }
    }
  }
}

double max_sinusoid_error(std::size_t n, SlopeLimit limit) {
  std::vector<double> x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Non-uniform nodes (a smooth distortion of the uniform ones, 20 % of a
    // spacing), as a stand's roll positions are.
    const double kk = static_cast<double>(k);
    x[k] = (kk + 0.2 * std::sin(kTwoPi * kk / static_cast<double>(n) + 1.0)) * kTwoPi / static_cast<double>(n);
    y[k] = std::sin(x[k] + 0.4);
  }
  const PeriodicMakimaSpline s(x, y, kTwoPi, limit);
  double worst = 0.0;
  for (int q = 0; q < 20000; ++q) {
    const double xq = q * kTwoPi / 20000.0;
    worst = std::max(worst, std::fabs(s(xq) - std::sin(xq + 0.4)));
  }
  return worst;
}

// Measured (this test's data): plain makima 8.0e-3, 2.2e-3, 6.2e-4, 1.6e-4,
// 3.9e-5 for n = 12..192 (second order, as Akima's method is); Hyman-limited
// 2.6e-2, 5.6e-3, 8.7e-4, 2.4e-4, 8.9e-5 (also about second order, with a
// constant that depends on where the extrema fall between nodes).
TEST(PeriodicMakimaSpline, PureSinusoidConvergesAsNodesAreAdded) {
  constexpr double kGainOver16xNodes = 100.0;  // >= ~1.7th order over 12 -> 192 nodes
  for (SlopeLimit limit : {SlopeLimit::none, SlopeLimit::hyman}) {
    const double first = max_sinusoid_error(12, limit);
    double prev = first;
    for (std::size_t n : {24u, 48u, 96u, 192u}) {
      const double e = max_sinusoid_error(n, limit);
      EXPECT_LT(e, prev) << "n " << n;
      prev = e;
    }
    EXPECT_LT(prev, first / kGainOver16xNodes);
  }
}

TEST(PeriodicMakimaSpline, RefusesBadNodesWithAMessage) {
  const std::vector<double> two{0.0, 1.0};
  EXPECT_THROW(PeriodicMakimaSpline(two, two, kTwoPi), plumb::DataError);
  const std::vector<double> x{0.5, 2.0, 0.5 + kTwoPi};
  const std::vector<double> y{1.0, 2.0, 3.0};
  try {
    PeriodicMakimaSpline s(x, y, kTwoPi);
    FAIL() << "coinciding abscissae accepted";
  } catch (const plumb::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos) << e.what();
  }
  const std::vector<double> good{0.5, 2.0, 4.0};
  EXPECT_THROW(PeriodicMakimaSpline(good, y, 0.0), plumb::DataError);
  EXPECT_THROW(PeriodicMakimaSpline(good, y, std::nan("")), plumb::DataError);
  const PeriodicMakimaSpline s(good, y, kTwoPi);
  EXPECT_THROW((void)s(INFINITY), std::domain_error);
}

}  // namespace
