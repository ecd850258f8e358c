// Noise propagation model (paper sec. "Results", Figs. 1-2): the paper's published numbers, the
// projected normal's closed form, first-order propagation, reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>

#include "forward_model.hpp"
#include "parameter_error.hpp"

namespace {

using plumb::ModelOptions;
constexpr double pi = std::numbers::pi;

// Paper, sec. "Results": sigma of the normalized projections after averaging.
const plumb::Vec3<double> kPaperSigma{plumb::paper::sigma_x, plumb::paper::sigma_y, plumb::paper::sigma_z};
// Paper, Fig. 2: <sigma_theta>.
constexpr double kPaperMeanSigmaIncDeg = plumb::paper::mean_sigma_inc_deg;
constexpr double kPaperTolerance = 0.02;   // the paper's <sigma_theta> within 2%
constexpr double kModelAgreement = 0.02;   // MC vs closed form / first order, 2%
constexpr double kFastVsReference = 1e-9;  // same draws, series vs std::atan2: rounding only
constexpr double kQuadrature = 1e-10;      // quadrature vs closed form

ModelOptions paper_options(std::size_t samples = plumb::paper::model_draws) {
  ModelOptions o;
  o.sigma = kPaperSigma;
  o.samples = samples;
  o.threads = 2;
  return o;
}

std::vector<double> rad(std::initializer_list<double> deg) {
  std::vector<double> out;
  for (double d : deg) out.push_back(d * pi / 180);
  return out;
}

double deg(double r) { return r * 180 / pi; }

TEST(NoiseModel, PaperSigmasGiveMeanSigmaInc707e3DegFlatInInclination) {
  std::vector<double> inc;
  for (double d = 0.5; d <= 20.0 + 1e-9; d += 0.5) inc.push_back(d * pi / 180);
  const auto rows = plumb::run_monte_carlo(paper_options(), inc);
  double mean = 0;
  for (const auto& r : rows) mean += deg(r.sigma_inc_rad);
  mean /= double(rows.size());
  EXPECT_NEAR(mean, kPaperMeanSigmaIncDeg, kPaperTolerance * kPaperMeanSigmaIncDeg);
  // Flat (paper Fig. 2): every row within 2% of the mean.
  for (const auto& r : rows) EXPECT_NEAR(deg(r.sigma_inc_rad), mean, 0.02 * mean) << "inc " << deg(r.inc_rad);
}

TEST(NoiseModel, MonteCarloCircularSpreadMatchesProjectedNormalClosedForm) {
  const auto inc = rad({0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20});
  const auto mc = plumb::run_monte_carlo(paper_options(), inc);
  const auto an = plumb::run_analytic(paper_options(), inc);
  for (std::size_t i = 0; i < inc.size(); ++i) {
    SCOPED_TRACE("inc " + std::to_string(deg(inc[i])));
    EXPECT_NEAR(mc[i].circ_sd_tf_rad, an[i].circ_sd_tf_closed_rad, kModelAgreement * an[i].circ_sd_tf_closed_rad);
    // and the exact (anisotropic) projected normal, for both spreads
    EXPECT_NEAR(mc[i].circ_sd_tf_rad, an[i].circ_sd_tf_rad, kModelAgreement * an[i].circ_sd_tf_rad);
    EXPECT_NEAR(mc[i].sigma_tf_rad, an[i].sigma_tf_rad, kModelAgreement * an[i].sigma_tf_rad);
  }
}

TEST(NoiseModel, ToolfaceOfVerticalIsotropicToolIsUniformPiOverSqrt3) {
  ModelOptions o = paper_options(40000);
  o.sigma = {1e-4, 1e-4, 1e-4};
  const auto mc = plumb::run_monte_carlo(o, rad({0.0}));
  const auto an = plumb::run_analytic(o, rad({0.0}));
  // Uniform on (-pi, pi]: RMS deviation pi / sqrt(3) about any centre.
  EXPECT_NEAR(an[0].sigma_tf_rad, pi / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(mc[0].sigma_tf_rad, pi / std::sqrt(3.0), 0.01 * pi / std::sqrt(3.0));
}

TEST(NoiseModel, FirstOrderAgreesWhereSignalToNoiseAboveTen) {
  const auto inc = rad({0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 45, 80});
  const auto mc = plumb::run_monte_carlo(paper_options(), inc);
  const auto an = plumb::run_analytic(paper_options(), inc);
  const double sigma = std::max({kPaperSigma.x, kPaperSigma.y, kPaperSigma.z});
  int checked = 0;
  for (std::size_t i = 0; i < inc.size(); ++i) {
    if (std::sin(inc[i]) / sigma <= 10) continue;
    ++checked;
    SCOPED_TRACE("inc " + std::to_string(deg(inc[i])));
    EXPECT_NEAR(an[i].sigma_tf_first_order_rad, mc[i].sigma_tf_rad, kModelAgreement * mc[i].sigma_tf_rad);
    EXPECT_NEAR(an[i].sigma_inc_rad, mc[i].sigma_inc_rad, kModelAgreement * mc[i].sigma_inc_rad);
    EXPECT_NEAR(an[i].sigma_azi_rad, mc[i].sigma_azi_rad, kModelAgreement * mc[i].sigma_azi_rad);
  }
  EXPECT_EQ(checked, 10);
}

TEST(NoiseModel, FirstOrderFailsNearVertical) {
  // sin(inc)/sigma ~ 1.4 at 0.01 deg: first order misses the spread by > 10%;
  // at 0.001 deg it exceeds pi, impossible for a wrapped deviation, while the
  // exact projected normal stays near the uniform's pi/sqrt(3).
  const auto an = plumb::run_analytic(paper_options(), rad({0.01, 0.001}));
  EXPECT_GT(std::fabs(an[0].sigma_tf_rad / an[0].sigma_tf_first_order_rad - 1), 0.1);
  EXPECT_GT(an[1].sigma_tf_first_order_rad, pi);
  EXPECT_LT(an[1].sigma_tf_rad, pi / std::sqrt(3.0) * 1.05);
}

TEST(NoiseModel, SameOutputWhateverTheThreadCount) {
  const auto inc = rad({0.01, 0.3, 2, 7});
  ModelOptions o = paper_options(3000);
  o.mag_sigma = plumb::Vec3<double>{2e-4, 2e-4, 2e-4};
  std::vector<std::vector<plumb::ModelRow>> runs;
  for (unsigned t : {1u, 2u, 3u}) {
    o.threads = t;
    runs.push_back(plumb::run_monte_carlo(o, inc));
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    EXPECT_EQ(std::memcmp(runs[k].data(), runs[0].data(), runs[0].size() * sizeof(plumb::ModelRow)), 0)
        << "threads " << k + 1;
  }
}

TEST(NoiseModel, SeedSelectsTheDraws) {
  ModelOptions a = paper_options(2000), b = a;
  b.seed = 2;
  const auto ra = plumb::run_monte_carlo(a, rad({1.0}));
  const auto rb = plumb::run_monte_carlo(b, rad({1.0}));
  EXPECT_NE(ra[0].sigma_tf_rad, rb[0].sigma_tf_rad);
  EXPECT_NEAR(ra[0].sigma_tf_rad, rb[0].sigma_tf_rad, 0.05 * ra[0].sigma_tf_rad);
}

TEST(NoiseModel, FastPathEqualsTwoPassReferenceOnTheSameDraws) {
  ModelOptions o = paper_options(5000);
  o.mu = {3e-5, -2e-5, 1e-5};
  for (double inc_deg : {0.6, 3.0, 30.0, 120.0}) {
    for (double tf_deg : {0.0, 135.0, 359.0}) {
      SCOPED_TRACE(std::to_string(inc_deg) + " " + std::to_string(tf_deg));
      const auto f = plumb::monte_carlo_point(o, inc_deg * pi / 180, tf_deg * pi / 180, 7);
      const auto r = plumb::monte_carlo_point_reference(o, inc_deg * pi / 180, tf_deg * pi / 180, 7);
      EXPECT_NEAR(f.sigma_tf_rad, r.sigma_tf_rad, kFastVsReference * r.sigma_tf_rad);
      EXPECT_NEAR(f.circ_sd_tf_rad, r.circ_sd_tf_rad, 1e-6 * r.circ_sd_tf_rad);  // reference R loses digits as R -> 1
      EXPECT_NEAR(f.sigma_inc_rad, r.sigma_inc_rad, kFastVsReference * r.sigma_inc_rad);
      EXPECT_NEAR(f.sigma_azi_rad, r.sigma_azi_rad, kFastVsReference * r.sigma_azi_rad);
    }
  }
}

TEST(NoiseModel, ClosedFormResultantMatchesQuadratureOfTheDensity) {
  // Kendall's closed form against numerical integration of the projected
  // normal density derived from the polar form of the bivariate normal.
  for (double gamma : {0.05, 0.3, 1.0, 2.0, 5.0, 12.0, 40.0, 300.0, 3000.0}) {
    SCOPED_TRACE(gamma);
    const auto s = plumb::projected_normal_spread(gamma, 0.0, 1.0, 1.0);
    EXPECT_NEAR(s.resultant, plumb::projected_normal_resultant(gamma), kQuadrature);
    EXPECT_NEAR(s.mean_rad, 0.0, 1e-12);
  }
  EXPECT_NEAR(plumb::projected_normal_resultant(1e-3), std::sqrt(pi / 2) * 1e-3 / 2, 1e-9);  // gamma -> 0
  EXPECT_NEAR(1 - plumb::projected_normal_resultant(1e4), 1 / (2 * 1e8), 1e-12);             // gamma -> inf
}

TEST(NoiseModel, ProjectedNormalDensityIntegratesToOne) {
  for (double m : {0.0, 0.5, 3.0, 50.0}) {
    double sum = 0;
    const int n = 200000;
    for (int k = 0; k < n; ++k)
      sum += plumb::projected_normal_density(-pi + 2 * pi * (k + 0.5) / n, m, 0.3 * m, 1.0, 1.7);
    EXPECT_NEAR(sum * 2 * pi / n, 1.0, 1e-9) << m;
  }
}

TEST(NoiseModel, MagneticReadingMatchesRotationMatrixForwardModel) {
  for (double inc : {0.0, 3.0, 45.0, 170.0})
    for (double tf : {0.0, 77.0, 300.0})
      for (double azi : {0.0, 45.0, 200.0}) {
        const auto f = plumb::magnetic_reading(inc * pi / 180, tf * pi / 180, azi * pi / 180, 70 * pi / 180);
        const Eigen::Vector3d want = plumb::test::magnetic_reading({inc, tf, azi}, 70.0);
        EXPECT_NEAR(f.x, want.x(), 1e-14);
        EXPECT_NEAR(f.y, want.y(), 1e-14);
        EXPECT_NEAR(f.z, want.z(), 1e-14);
      }
}

TEST(NoiseModel, AzimuthSpreadFollowsToolfaceNearVertical) {
  // Near vertical the azimuth error is the toolface error (the paper, "Problem
  // statement": their errors correlate at about 0.95).
  const auto mc = plumb::run_monte_carlo(paper_options(), rad({0.5}));
  EXPECT_NEAR(mc[0].sigma_azi_rad, mc[0].sigma_tf_rad, 0.03 * mc[0].sigma_tf_rad);
}

TEST(NoiseModel, BadOptionsNameTheirFieldAndQuantity) {
  using plumb::test::expect_parameter_error;
  ModelOptions o = paper_options();
  o.sigma.y = 0;
  expect_parameter_error([&] { plumb::validate(o); }, "sigma");
  o = paper_options();
  o.sigma.x = std::nan("");
  expect_parameter_error([&] { plumb::run_monte_carlo(o, rad({1.0})); }, "sigma");
  o = paper_options();
  o.mag_sigma = plumb::Vec3<double>{1e-4, -1e-4, 1e-4};
  expect_parameter_error([&] { plumb::validate(o); }, "mag_sigma");
  o = paper_options();
  o.mu.z = INFINITY;
  expect_parameter_error([&] { plumb::validate(o); }, "mu");
  o = paper_options();
  o.samples = 1;
  EXPECT_EQ(expect_parameter_error([&] { plumb::validate(o); }, "samples"),
            "the number of draws per point must be from 2 to 100000000, got 1");
  o.samples = 100000001;  // one above the bound, before any memory is taken
  expect_parameter_error([&] { plumb::run_monte_carlo(o, rad({1.0})); }, "samples");
  o = paper_options();
  o.tf_step_deg = 0;
  expect_parameter_error([&] { plumb::validate(o); }, "tf_step_deg");
  o = paper_options();
  o.azi_deg = std::nan("");
  expect_parameter_error([&] { plumb::validate(o); }, "azi_deg");
  o = paper_options();
  o.dip_deg = 90;
  EXPECT_EQ(expect_parameter_error([&] { plumb::validate(o); }, "dip_deg"),
            "the magnetic dip must be in (-90, 90) deg, got 90");
}

}  // namespace
