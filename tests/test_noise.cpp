// Stationary-record statistics (the noise of the paper's eq. (4), sec.
// "Results") on data with known properties: white noise of known sigma, a
// first-order autoregressive (Gauss-Markov) component with a closed-form Allan
// variance, the generator's own normality, the published percentage points of
// the Anderson-Darling statistic.
#include <gtest/gtest.h>

#include <array>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/noise_file.hpp>

#include "core/random.hpp"

namespace {

constexpr double kTau0 = plumb::paper::sample_period_s;

std::vector<double> normals(std::uint64_t key, std::size_t n, double sigma = 1.0) {
  std::vector<double> v(n);
  plumb::random::fill_normals(key, 0, v);
  for (double& x : v) x *= sigma;
  return v;
}

/// White noise plus a stationary AR(1) a_k = rho a_{k-1} + sqrt(1 - rho^2) s_a e_k.
std::vector<double> white_plus_ar1(std::uint64_t key, std::size_t n, double s_w, double s_a, double rho) {
  std::vector<double> w = normals(key, n, s_w), e = normals(key + 1, n);
  double a = s_a * e[0];
  for (std::size_t k = 0; k < n; ++k) {
    if (k) a = rho * a + std::sqrt(1 - rho * rho) * s_a * e[k];
    w[k] += a;
  }
  return w;
}

/// Allan variance at m of a stationary process with autocovariance r(k),
/// from its definition: AVAR = [Var(S_m) - Cov(S_1, S_2)] / m^2 for sums S of
/// m consecutive samples.
template <class R>
double avar_closed_form(std::size_t m, R r) {
  double var = double(m) * r(0);
  for (std::size_t k = 1; k < m; ++k) var += 2.0 * double(m - k) * r(k);
  double cov = 0;
  for (std::size_t k = 1; k < 2 * m; ++k) cov += double(std::min(k, 2 * m - k)) * r(k);
  return (var - cov) / double(m * m);
}

TEST(Random, BoxMullerNormalsHaveTheNormalDistribution) {
  const std::size_t n = 2'000'000;
  const auto v = normals(plumb::random::stream_key(1, 2, 3), n);
  double s = 0, s2 = 0, s4 = 0;
  std::size_t beyond_tail = 0;  // |x| > 3.654: the tail holds its share of the draws
  for (double x : v) {
    s += x;
    s2 += x * x;
    s4 += x * x * x * x;
    if (std::fabs(x) > 3.6541528853610088) ++beyond_tail;
  }
  const double dn = double(n);
  EXPECT_NEAR(s / dn, 0.0, 5 / std::sqrt(dn));
  EXPECT_NEAR(s2 / dn, 1.0, 5 * std::sqrt(2 / dn));
  EXPECT_NEAR(s4 / dn, 3.0, 5 * std::sqrt(96 / dn));
  const double p_tail = 2 * boost::math::cdf(boost::math::complement(boost::math::normal(), 3.6541528853610088));
  EXPECT_NEAR(double(beyond_tail), p_tail * dn, 5 * std::sqrt(p_tail * dn));
  // Kolmogorov distance on a sorted subsample of 100,000.
  std::vector<double> sub(v.begin(), v.begin() + 100000);
  std::sort(sub.begin(), sub.end());
  double d = 0;
  for (std::size_t k = 0; k < sub.size(); ++k) {
    const double F = boost::math::cdf(boost::math::normal(), sub[k]);
    d = std::max({d, std::fabs(F - double(k) / double(sub.size())), std::fabs(F - double(k + 1) / double(sub.size()))});
  }
  EXPECT_LT(d, 1.63 / std::sqrt(double(sub.size())));  // 1% critical value
}

TEST(Random, SameKeyAndCounterGiveTheSameNormal) {
  std::vector<double> a(1000);
  plumb::random::fill_normals(42, 500, a);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], plumb::random::normal(42, 500 + k));
}

// Upper-tail percentage points of the Anderson-Darling statistic of a normal
// sample whose mean and variance are estimated from it (case 3), for the
// modified statistic A*^2 = A^2 (1 + 0.75/n + 2.25/n^2) that plumb reports as
// a2_star: 0.561, 0.631, 0.752, 0.873, 1.035 at 15, 10, 5, 2.5 and 1 %
// (D'Agostino & Stephens 1986, "Goodness-of-Fit Techniques", Table 4.7).
// (The points 0.576, 0.656, 0.787, 0.918, 1.092 of Stephens 1974, often quoted
// with A^2 (1 + 4/n - 25/n^2), are not those of this statistic: measured with
// 20,000 normal samples of n = 2000, 0.787 is exceeded 4.2 % of the time, not
// 5 %, and 1.092 0.87 %, not 1 %.)
constexpr std::array<double, 5> kLevels{0.15, 0.10, 0.05, 0.025, 0.01};
constexpr std::array<double, 5> kPoints{0.561, 0.631, 0.752, 0.873, 1.035};

TEST(AndersonDarling, NormalSamplesExceedThePublishedPointsAtTheirLevels) {
  // Under normality the share of samples whose A*^2 exceeds a level's point
  // is that level, and so is the share whose p-value (Table 4.9) falls below
  // it. The samples come from std::normal_distribution, a generator
  // independent of plumb's. Bound per check: 5 binomial sd plus 5 % of the
  // level for the table's three digits and its approximation at small n
  // (measured with 100,000 samples: within 1.5 % of the level for A*^2 and
  // 5 % for the p-value at n = 10, 25 and 100).
  const int trials = 20000;
  for (const std::size_t n : {10u, 25u, 100u}) {
    std::mt19937_64 engine(20240 + n);
    std::normal_distribution<double> normal(3.0, 0.5);
    std::array<int, 5> over{}, p_below{};
    int rejected = 0;
    std::vector<double> v(n);
    for (int t = 0; t < trials; ++t) {
      for (double& x : v) x = normal(engine);
      const plumb::AndersonDarling r = plumb::anderson_darling_normal(v);
      for (std::size_t k = 0; k < kLevels.size(); ++k) {
        over[k] += r.a2_star > kPoints[k];
        p_below[k] += r.p_value < kLevels[k];
      }
      rejected += !r.normal_at_5pct;
    }
    for (std::size_t k = 0; k < kLevels.size(); ++k) {
      const double level = kLevels[k];
      const double bound = 5 * std::sqrt(level * (1 - level) / trials) + 0.05 * level;
      EXPECT_NEAR(double(over[k]) / trials, level, bound) << "A*^2 > " << kPoints[k] << ", n " << n;
      EXPECT_NEAR(double(p_below[k]) / trials, level, bound) << "p-value < " << level << ", n " << n;
    }
    EXPECT_EQ(rejected, over[2]) << "normal_at_5pct is A*^2 < " << kPoints[2];
  }
}

TEST(AndersonDarling, RejectsNormalDataAtTheNominalRate) {
  int rejected = 0;
  const int trials = 1000;
  for (int t = 0; t < trials; ++t) {
    const auto v = normals(plumb::random::stream_key(9, std::uint64_t(t), 0), 40);
    if (!plumb::anderson_darling_normal(v).normal_at_5pct) ++rejected;
  }
  // Binomial(1000, 0.05): sd 6.9; 5 sd either side.
  EXPECT_NEAR(rejected, 50, 35);
}

TEST(AndersonDarling, RejectsUniformData) {
  std::vector<double> u;
  for (std::uint64_t k = 0; k < 500; ++k) u.push_back(plumb::random::uniform_open(plumb::random::counter_word(5, k)));
  const auto r = plumb::anderson_darling_normal(u);
  EXPECT_FALSE(r.normal_at_5pct);
  EXPECT_LT(r.p_value, 0.01);
}

TEST(AndersonDarling, TooFewValuesIsAnError) {
  EXPECT_THROW(plumb::anderson_darling_normal(std::vector<double>(7, 1.0)), std::invalid_argument);
}

TEST(AllanDeviation, WhiteNoiseFallsAsSigmaOverSqrtM) {
  const double sigma = 2e-3;
  const auto y = normals(77, 1 << 18, sigma);
  const auto curve = plumb::overlapping_adev(y, kTau0);
  ASSERT_GT(curve.size(), 10u);
  for (const auto& p : curve) {
    if (p.terms < 100 * p.m) continue;  // keep the estimate's own scatter small
    const double want = sigma / std::sqrt(double(p.m));
    const double se = want / std::sqrt(1.5 * double(p.terms) / double(p.m));
    EXPECT_NEAR(p.adev, want, 4 * se) << "m " << p.m;
    EXPECT_NEAR(p.tau_s, double(p.m) * kTau0, 1e-12);
    EXPECT_EQ(p.terms, y.size() - 2 * p.m + 1);
  }
  EXPECT_FALSE(plumb::allan_floor(curve).low_frequency);
}

TEST(AllanDeviation, WhitePlusAr1MatchesClosedFormAndShowsTheFloor) {
  const double s_w = 1e-3, s_a = 6e-5, tau_c = 60.0, rho = std::exp(-kTau0 / tau_c);
  const std::size_t n = 450'000;  // 2 h at 16 ms, as the paper asks
  const auto y = white_plus_ar1(1234, n, s_w, s_a, rho);
  auto r = [&](std::size_t k) { return (k == 0 ? s_w * s_w : 0.0) + s_a * s_a * std::pow(rho, double(k)); };
  const auto curve = plumb::overlapping_adev(y, kTau0);
  int checked = 0;
  for (const auto& p : curve) {
    if (p.m > 2048) break;  // beyond, the record holds too few correlation times for a tight check
    const double want = std::sqrt(avar_closed_form(p.m, r));
    // The AR part's ADEV scatters with about n tau0 / (2 tau_c) independent stretches.
    EXPECT_NEAR(p.adev, want, 0.12 * want) << "m " << p.m;
    ++checked;
  }
  EXPECT_GE(checked, 10);
  const auto floor = plumb::allan_floor(curve);
  ASSERT_TRUE(floor.low_frequency);
  // The white line and the AR plateau (~0.6 s_a near tau ~ 2 tau_c) cross where
  // s_w / sqrt(tau / tau0) ~ s_a, i.e. tau ~ 4.4 s: the departure is near it.
  EXPECT_GT(*floor.departs_at_s, 1.0);
  EXPECT_LT(*floor.departs_at_s, 40.0);
  EXPECT_LT(*floor.white_until_s, *floor.departs_at_s);
}

std::array<std::vector<double>, 3> triad_at_vertical(std::size_t n, const std::array<double, 3>& s) {
  std::array<std::vector<double>, 3> g;
  for (int a = 0; a < 3; ++a) g[a] = normals(plumb::random::stream_key(3, 0, std::uint64_t(a)), n, s[a]);
  for (double& v : g[2]) v += 1.0;
  return g;
}

TEST(NoiseStatistics, WhiteTriadRecoversSigmaAfterAveragingWithinItsInterval) {
  const std::array<double, 3> raw{1.2e-3, 1.0e-3, 0.8e-3};
  const auto g = triad_at_vertical(200'000, raw);
  const auto t = plumb::analyze_triad(g, 100, kTau0, {"gx", "gy", "gz"});
  for (int a = 0; a < 3; ++a) {
    const double want = raw[a] / 10;  // sigma / sqrt(100)
    EXPECT_LT(t.axes[a].sigma_lo95, want) << a;
    EXPECT_GT(t.axes[a].sigma_hi95, want) << a;
    // one draw is rejected at 5% one time in 20 (the rate test above pins it): ask p > 0.1%
    EXPECT_GT(t.axes[a].ad.p_value, 1e-3) << a;
    for (int b = 0; b < 3; ++b)
      if (a != b) EXPECT_LT(std::fabs(t.correlation[a][b]), 4 / std::sqrt(2000.0));
  }
  EXPECT_NEAR(t.axes[2].mean, 1.0, 1e-5);
  // spread of the true sigmas: 1.2/0.8 - 1 = 50%, +-20% around their mean 1.0
  EXPECT_NEAR(t.spread_ratio, 0.5, 0.1);
  EXPECT_NEAR(t.spread_pct, 20, 4);
  // sweep: 1, 2, 5, ..., 20000 (>= 8 frames), white: sigma_N = sigma / sqrt(N)
  ASSERT_FALSE(t.sweep.empty());
  EXPECT_EQ(t.sweep.front().average, 1u);
  for (const auto& p : t.sweep) {
    EXPECT_GE(p.frames, 8u);
    const double want = raw[0] / std::sqrt(double(p.average));
    EXPECT_NEAR(p.sigma[0], want, 5 * want / std::sqrt(2.0 * double(p.frames - 1))) << p.average;
  }
}

TEST(NoiseStatistics, CorrelatedAxesShowInTheMatrix) {
  auto g = triad_at_vertical(100'000, {1e-3, 1e-3, 1e-3});
  for (std::size_t k = 0; k < g[0].size(); ++k) g[1][k] = 0.6 * g[0][k] + 0.8 * g[1][k];  // corr 0.6
  const auto t = plumb::analyze_triad(g, 10, kTau0, {"gx", "gy", "gz"});
  EXPECT_NEAR(t.correlation[0][1], 0.6, 0.05);
  EXPECT_NEAR(t.correlation[1][0], t.correlation[0][1], 1e-15);
  EXPECT_EQ(t.correlation[2][2], 1.0);
}

std::string stationary_csv(std::size_t n, double g_scale) {
  const auto g = triad_at_vertical(n, {1e-3, 1e-3, 1e-3});
  std::ostringstream s;
  s << "# test record\nt,gx,gy,gz\n";
  for (std::size_t k = 0; k < n; ++k)
    s << double(k) * 0.02 << ',' << g[0][k] * g_scale << ',' << g[1][k] * g_scale << ',' << g[2][k] * g_scale << '\n';
  return s.str();
}

TEST(NoiseReport, NormalizesByTheRecordMeanMagnitudeAndTakesThePeriodFromT) {
  std::istringstream in(stationary_csv(5000, 9.81));
  const auto rec = plumb::read_stationary_csv(in, "rec.csv");
  const auto r = plumb::analyze_noise(rec, {10, std::nullopt});
  EXPECT_NEAR(r.period_s, 0.02, 1e-12);
  EXPECT_EQ(r.period_from, "t column");
  EXPECT_NEAR(r.accel.magnitude_mean, 9.81, 1e-3);
  // normalized: the raw sigma 1e-3 of the unit triad is kept (not divided by |G| per reading,
  // which would remove the z noise of a vertical tool)
  EXPECT_NEAR(r.accel.axes[2].sigma, 1e-3 / std::sqrt(10.0), 0.1 * 1e-3 / std::sqrt(10.0));
  EXPECT_FALSE(r.mag.has_value());
}

TEST(NoiseReport, JsonRoundTripKeepsWhatModelAndLimitsRead) {
  std::istringstream in(stationary_csv(3000, 2.0));
  const auto r = plumb::analyze_noise(plumb::read_stationary_csv(in, "rec.csv"), {20, std::nullopt});
  std::stringstream js;
  plumb::write_noise_json(js, r);
  const auto s = plumb::parse_noise_json(js, "NOISE.json");
  EXPECT_EQ(s.sigma.x, r.accel.axes[0].sigma);
  EXPECT_EQ(s.sigma.y, r.accel.axes[1].sigma);
  EXPECT_EQ(s.sigma.z, r.accel.axes[2].sigma);
  EXPECT_EQ(s.mean.z, r.accel.axes[2].mean);
  EXPECT_EQ(s.average, 20u);
  EXPECT_EQ(s.source, "rec.csv");
}

TEST(NoiseReport, ForeignJsonIsADataError) {
  std::istringstream a(R"({"schema":"plumb.table","version":1})");
  EXPECT_THROW(plumb::parse_noise_json(a, "x.json"), plumb::DataError);
  std::istringstream b("{not json");
  EXPECT_THROW(plumb::parse_noise_json(b, "x.json"), plumb::DataError);
  std::istringstream c(
      R"({"schema":"plumb.noise","version":1,"average":100,"accelerometer":{"sigma":[1,2],"mean":[0,0,1]}})");
  EXPECT_THROW(plumb::parse_noise_json(c, "x.json"), plumb::DataError);
}

TEST(NoiseReport, TooShortRecordIsADataError) {
  std::istringstream in(stationary_csv(700, 1.0));
  const auto rec = plumb::read_stationary_csv(in, "rec.csv");
  EXPECT_THROW(plumb::analyze_noise(rec, {100, std::nullopt}), plumb::DataError);
}

TEST(NoiseReport, TimeThatDoesNotIncreaseIsADataError) {
  std::istringstream in("t,gx,gy,gz\n0,0,0,1\n0.016,0,0,1\n0.016,0,0,1\n");
  EXPECT_THROW(plumb::read_stationary_csv(in, "rec.csv"), plumb::DataError);
  std::istringstream in2("t,gx,gy\n0,0,0\n");
  EXPECT_THROW(plumb::read_stationary_csv(in2, "rec.csv"), plumb::DataError);
}

}  // namespace
