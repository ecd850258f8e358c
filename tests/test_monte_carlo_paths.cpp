// The Monte Carlo's vectorized pieces against plain double-precision truth:
// the single-precision Box-Muller deviates against std::log/std::cos/std::sin
// of the same uniforms, and the wide-spread path of monte_carlo_point (a
// polynomial atan2 for every draw) against the std::atan2 reference on the
// same draws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>

#include "core/random.hpp"

namespace {

constexpr double pi = std::numbers::pi;
constexpr double kBoxMullerTolerance = 1e-6;  // relative to the radius r; float's eps is 6e-8
constexpr double kWideVsReference = 1e-9;     // same draws, polynomial atan2 vs std::atan2: rounding only

/// Normal `counter` of stream `key` as src/core/random.cpp lays it out, in double:
/// block b = counter / 32 holds words 16 b .. 16 b + 15; lane l < 16 is the
/// cosine of word 16 b + l, lane l >= 16 the sine of word 16 b + l - 16.
/// u1 is rebuilt exactly as the generator rounds it (float(k) + 1/4) 2^-31,
/// u2 = j 2^-24 with j the top 24 bits of the high half.
double box_muller_in_double(std::uint64_t key, std::uint64_t counter, double& r) {
  const std::uint64_t b = counter / 32, l = counter % 32;
  const std::uint64_t w = plumb::random::counter_word(key, 16 * b + l % 16);
  const std::uint32_t lo = std::uint32_t(w), hi = std::uint32_t(w >> 32);
  const float u1f = float(std::int32_t(lo >> 1)) + 0.25f;
  const double u1 = double(u1f) * 0x1.0p-31;
  const double u2 = double(hi >> 8) * 0x1.0p-24;
  r = std::sqrt(-2.0 * std::log(u1));
  return l < 16 ? r * std::cos(2 * pi * u2) : r * std::sin(2 * pi * u2);
}

TEST(BoxMuller, DeviatesMatchTheTransformInDoubleWithin1e6OfTheRadius) {
  const std::uint64_t key = plumb::random::stream_key(11, 3, 1);
  const std::size_t n = 1'000'000;
  std::vector<float> v(n);
  plumb::random::fill_normals(key, 5, v);
  double worst = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double r = 0;
    const double want = box_muller_in_double(key, 5 + k, r);
    if (r > 0)
      worst = std::max(worst, std::fabs(double(v[k]) - want) / r);
    else
      EXPECT_EQ(v[k], 0.0f);
  }
  EXPECT_LT(worst, kBoxMullerTolerance);
}

TEST(BoxMuller, SmallestUniformGivesTheLargestDeviate6764) {
  // u1 = 2^-33 (low half 0 or 1) is the smallest: r = sqrt(66 ln 2) = 6.7637.
  const double r_max = std::sqrt(-2.0 * std::log(0x1.0p-33));
  EXPECT_NEAR(r_max, 6.76371, 1e-5);
  std::vector<double> v(200'000);
  plumb::random::fill_normals(plumb::random::stream_key(2, 2, 2), 0, v);
  for (double x : v) ASSERT_LE(std::fabs(x), r_max * (1 + kBoxMullerTolerance));
}

TEST(BoxMuller, FloatAndDoubleFillsAndSingleDrawsAgree) {
  std::vector<float> f(777);
  std::vector<double> d(777);
  plumb::random::fill_normals(99, 13, f);
  plumb::random::fill_normals(99, 13, d);
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_EQ(double(f[k]), d[k]);
    EXPECT_EQ(d[k], plumb::random::normal(99, 13 + k));
  }
}

TEST(MonteCarloPaths, WideSpreadPathEqualsTwoPassReferenceOnTheSameDraws) {
  // Inclinations whose toolface spread is too wide for the series (down to
  // vertical), with and without a noise mean and magnetometer noise.
  plumb::ModelOptions o;
  o.sigma = {plumb::paper::sigma_x, plumb::paper::sigma_y, plumb::paper::sigma_z};
  o.samples = 5000;
  for (bool with_mu : {false, true}) {
    o.mu = with_mu ? plumb::Vec3<double>{3e-5, -2e-5, 1e-5} : plumb::Vec3<double>{};
    o.mag_sigma = with_mu ? std::optional<plumb::Vec3<double>>(plumb::Vec3<double>{2e-4, 2e-4, 2e-4}) : std::nullopt;
    for (double inc_deg : {0.0, 0.005, 0.02, 0.05, 0.1, 0.2, 0.3}) {
      for (double tf_deg : {0.0, 100.0, 359.0}) {
        SCOPED_TRACE(std::to_string(inc_deg) + " deg, tf " + std::to_string(tf_deg) + (with_mu ? ", mu" : ""));
        const auto f = plumb::monte_carlo_point(o, inc_deg * pi / 180, tf_deg * pi / 180, 3);
        const auto r = plumb::monte_carlo_point_reference(o, inc_deg * pi / 180, tf_deg * pi / 180, 3);
        EXPECT_NEAR(f.sigma_tf_rad, r.sigma_tf_rad, kWideVsReference * r.sigma_tf_rad);
        EXPECT_NEAR(f.circ_sd_tf_rad, r.circ_sd_tf_rad, kWideVsReference * r.circ_sd_tf_rad);
        EXPECT_NEAR(f.sigma_inc_rad, r.sigma_inc_rad, kWideVsReference * r.sigma_inc_rad);
        EXPECT_NEAR(f.sigma_azi_rad, r.sigma_azi_rad, kWideVsReference * r.sigma_azi_rad);
      }
    }
  }
}

}  // namespace
