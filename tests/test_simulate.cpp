// The virtual inclinometer (plumb/sim/sensor.hpp, plumb/sim/simulate.hpp): its truth
// checked against the tool frame built from the definitions of the angles
// (no rotation matrix) and through the independent angle kernel; noise
// checked against configured and published sigmas with confidence bounds;
// stand and check patterns; reproducibility; plans it refuses; the sensor
// file.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "parameter_error.hpp"

namespace plumb {
namespace {

constexpr double kAngleTolDeg = 1e-9;      // ideal readings give the set angles within 1e-9 deg (docs/simulator.md)
constexpr double kUnitTol = 1e-14;         // two constructions of unit vectors: rounding only
constexpr double kTailProbability = 1e-6;  // two-sided risk of a false failure per statistical check
constexpr double kZ = 4.89;                // standard normal quantile of 1 - kTailProbability / 2
// The paper's sigmas of the normalized accelerometer projections after averaging one frame.
constexpr double kPaperSigma[3] = {paper::sigma_x, paper::sigma_y, paper::sigma_z};
constexpr double kPeriod = paper::sample_period_s;
constexpr std::size_t kFrame = paper::samples_per_frame;

double wrap180(double d) { return wrap_180(d); }

// Frames of n consecutive raw samples, normalized by the site magnitude.
struct FrameSeries {
  std::vector<double> axis[3];
};

FrameSeries frames_of(const std::vector<TimedSample>& rows, std::size_t n, bool magnetic, double magnitude) {
  FrameSeries f;
  for (std::size_t start = 0; start + n <= rows.size(); start += n) {
    double s[3] = {0, 0, 0};
    for (std::size_t k = start; k < start + n; ++k) {
      const Vec3<double>& v = magnetic ? rows[k].reading.b : rows[k].reading.g;
      s[0] += v.x;
      s[1] += v.y;
      s[2] += v.z;
    }
    for (int i = 0; i < 3; ++i) f.axis[i].push_back(s[i] / static_cast<double>(n) / magnitude);
  }
  return f;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sd_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean_of(a), mb = mean_of(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TriadModel white_only(double s0, double s1, double s2) {
  TriadModel t;
  t.white_sigma = {s0, s1, s2};
  return t;
}

std::vector<Orientation> random_orientations(unsigned seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> inc(0.01, 179.99), ang(0.0, 360.0);
  std::vector<Orientation> out;
  for (int i = 0; i < n; ++i) out.push_back({inc(rng), ang(rng), ang(rng)});
  return out;
}

// ------------------------------------------------------------- truth ----

// The tool's axes in the NED earth frame (x north, y east, z down), built from
// what the angles mean rather than from rotations:
//  - the tool axis t (body z, down-hole) makes the inclination with the
//    vertical and heads at the azimuth, from north towards east;
//  - the low side l is the unit vector across t in the vertical plane through
//    t, pointing down; gravity is cos(inc) t + sin(inc) l;
//  - eq. (1), phi = atan2(x, y), puts the transverse gravity, i.e. the low
//    side, at phi from the body's y axis turning towards x:
//    l = sin(phi) e_x + cos(phi) e_y; a right-handed frame (e_x x e_y = t)
//    then has e_x = sin(phi) l + cos(phi) q, e_y = cos(phi) l - sin(phi) q
//    with q = l x t.
// A reading of an earth vector v is (v . e_x, v . e_y, v . t).
struct ToolAxes {
  Eigen::Vector3d x, y, z;
};

ToolAxes tool_axes_from_definitions(const Orientation& o) {
  const double deg = std::numbers::pi / 180.0;
  const double i = o.inc_deg * deg, a = o.azi_deg * deg, phi = o.tf_deg * deg;
  const Eigen::Vector3d t(std::sin(i) * std::cos(a), std::sin(i) * std::sin(a), std::cos(i));
  const Eigen::Vector3d l(-std::cos(i) * std::cos(a), -std::cos(i) * std::sin(a), std::sin(i));
  const Eigen::Vector3d q = l.cross(t);
  return {std::sin(phi) * l + std::cos(phi) * q, std::cos(phi) * l - std::sin(phi) * q, t};
}

Eigen::Vector3d reading_of(const ToolAxes& axes, const Eigen::Vector3d& v) {
  return {v.dot(axes.x), v.dot(axes.y), v.dot(axes.z)};
}

void expect_vec_near(const Vec3<double>& got, const Eigen::Vector3d& want, double tol, const char* what) {
  EXPECT_NEAR(got.x, want.x(), tol) << what;
  EXPECT_NEAR(got.y, want.y(), tol) << what;
  EXPECT_NEAR(got.z, want.z(), tol) << what;
}

TEST(Simulate, UnitReadingsAreTheEarthVectorsInTheToolAxesOfTheDefinitions) {
  const double dip_deg = 70.0, dip = dip_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d gravity(0.0, 0.0, 1.0), field(std::cos(dip), 0.0, std::sin(dip));
  for (const Orientation& o : random_orientations(7, 1000)) {
    const ToolAxes axes = tool_axes_from_definitions(o);
    ASSERT_NEAR(axes.x.cross(axes.y).dot(axes.z), 1.0, 1e-14) << "a right-handed orthonormal frame";
    const UnitReadings u = true_unit_readings(o, dip_deg);
    expect_vec_near(u.g, reading_of(axes, gravity), kUnitTol, "gravity");
    expect_vec_near(u.b, reading_of(axes, field), kUnitTol, "field");
  }
}

TEST(Simulate, UnitReadingsOfHandWorkedOrientations) {
  // Horizontal tool heading north, toolface 0: the low side (down) is body y,
  // body x points east. Gravity reads (0, 1, 0); the field (cos d, 0, sin d)
  // reads (0, sin d, cos d).
  const double d = 70.0 * std::numbers::pi / 180.0;
  UnitReadings u = true_unit_readings({90.0, 0.0, 0.0}, 70.0);
  expect_vec_near(u.g, Eigen::Vector3d(0, 1, 0), kUnitTol, "north, tf 0: gravity");
  expect_vec_near(u.b, Eigen::Vector3d(0, std::sin(d), std::cos(d)), kUnitTol, "north, tf 0: field");
  // Horizontal tool heading east, toolface 90: the low side is body x, body y
  // points north. Gravity reads (1, 0, 0), the field (sin d, cos d, 0).
  u = true_unit_readings({90.0, 90.0, 90.0}, 70.0);
  expect_vec_near(u.g, Eigen::Vector3d(1, 0, 0), kUnitTol, "east, tf 90: gravity");
  expect_vec_near(u.b, Eigen::Vector3d(std::sin(d), std::cos(d), 0), kUnitTol, "east, tf 90: field");
  // Vertical tool, tf 25, azi 35: gravity lies along the axis. Toolface and
  // azimuth are those of the limit inc -> 0: the low side is opposite the
  // heading, l = -(cos a, sin a, 0), q = l x t = (-sin a, cos a, 0), so
  // e_x = (-sin(phi + a), cos(phi + a), 0) and e_y = (-cos(phi + a), -sin(phi + a), 0):
  // the field's north part cos d reads (-cos d sin 60, -cos d cos 60), its
  // down part sin d reads along z.
  u = true_unit_readings({0.0, 25.0, 35.0}, 70.0);
  const double s = 60.0 * std::numbers::pi / 180.0;
  expect_vec_near(u.g, Eigen::Vector3d(0, 0, 1), kUnitTol, "vertical: gravity");
  expect_vec_near(u.b, Eigen::Vector3d(-std::cos(d) * std::sin(s), -std::cos(d) * std::cos(s), std::sin(d)), kUnitTol,
                  "vertical: field");
}

TEST(Simulate, IdealSensorSamplesGiveTheSetAnglesThroughTheKernel) {
  VirtualSensor sensor(ideal_sensor(), 3);
  for (const Orientation& o : random_orientations(11, 10000)) {
    const RawSample s = sensor.sample(o);
    const auto a = station_angles(s.g, std::optional<Vec3<double>>(s.b));
    ASSERT_TRUE(a && a->tf_rad && a->azi_rad);
    EXPECT_NEAR(rad_to_deg(a->inc_rad), o.inc_deg, kAngleTolDeg);
    EXPECT_NEAR(wrap180(rad_to_deg(*a->tf_rad) - o.tf_deg), 0.0, kAngleTolDeg);
    EXPECT_NEAR(wrap180(rad_to_deg(*a->azi_rad) - o.azi_deg), 0.0, kAngleTolDeg);
    EXPECT_NEAR(a->g_total, 9.81, 1e-12);
    EXPECT_NEAR(*a->b_total, 50000.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(*a->dip_rad), 70.0, kAngleTolDeg);
  }
}

TEST(Simulate, ErrorModelAtVerticalIsTheHandComputedReading) {
  // At inc = 0 the true unit gravity is (0, 0, 1) whatever tf and azi; the
  // model's (I + diag s)(I + M) u + k v^2 + b then reads, per axis,
  // x: (1 + s_x) M_xz + b_x,  y: (1 + s_y) M_yz + b_y,  z: (1 + s_z) + k_z (1 + s_z)^2 + b_z.
  SensorModel m = ideal_sensor();
  m.accelerometer.bias = {2e-4, -3e-4, 1e-4};
  m.accelerometer.scale = {1e-3, 2e-3, -1e-3};
  m.accelerometer.misalignment = {{{0, 5e-4, 4e-4}, {-1e-4, 0, -2e-4}, {3e-4, 1e-4, 0}}};
  m.accelerometer.nonlinearity = {0, 0, 1e-3};
  const VirtualSensor sensor(m, 1);
  const RawSample s = sensor.expected({0.0, 123.0, 45.0});
  const double g = 9.81;
  EXPECT_NEAR(s.g.x, g * ((1 + 1e-3) * 4e-4 + 2e-4), 1e-15);
  EXPECT_NEAR(s.g.y, g * ((1 + 2e-3) * -2e-4 - 3e-4), 1e-15);
  const double vz = 1 - 1e-3;
  EXPECT_NEAR(s.g.z, g * (vz + 1e-3 * vz * vz + 1e-4), 1e-14);
}

TEST(Simulate, DefaultAccelerometerToolfaceErrorGrowsAsOneOverSinInc) {
  // docs/simulator.md: the default's transverse offset 5.66e-4 gives a peak
  // toolface error of about 5.66e-4 / sin(inc) rad: ~0.118 deg at 16 deg,
  // ~7.4 deg at 0.25 deg. Measured here over 360 toolfaces of the noise-free reading.
  const VirtualSensor sensor(default_sensor(), 1);
  auto peak_error_deg = [&](double inc_deg) {
    double peak = 0.0;
    for (int k = 0; k < 360; ++k) {
      const RawSample s = sensor.expected({inc_deg, static_cast<double>(k), 0.0});
      peak = std::max(peak, std::abs(wrap180(rad_to_deg(*toolface_rad(s.g)) - k)));
    }
    return peak;
  };
  const double p16 = peak_error_deg(paper::reference_inc_deg), p6 = peak_error_deg(6.0),
               p025 = peak_error_deg(paper::stand_incs_deg.front());
  EXPECT_GT(p16, 0.09);
  EXPECT_LT(p16, 0.16);
  EXPECT_GT(p6, 0.25);
  EXPECT_GT(p025, 5.6);
  EXPECT_LT(p025, 9.4);
}

// ------------------------------------------------------------- noise ----

TEST(Simulate, WhiteNoiseFramesHaveTheConfiguredSigmaWithinChiSquareBounds) {
  // Frames of 100 (paper::samples_per_frame) independent normal samples:
  // (n - 1) s^2 / sigma^2 ~ chi^2(n - 1).
  SensorModel m = ideal_sensor();
  const double w[3] = {1.3e-3, 1.2e-3, 1.1e-3};
  m.accelerometer = white_only(w[0], w[1], w[2]);
  StationaryPlan plan;
  plan.orientation = {3.0, 40.0, 10.0};
  plan.duration_s = 4000 * kFrame * kPeriod;  // 4000 frames
  const auto rows = simulate_stationary(m, plan, 5);
  const FrameSeries f = frames_of(rows, kFrame, false, 9.81);
  const double n = static_cast<double>(f.axis[0].size());
  ASSERT_EQ(n, 4000.0);
  const boost::math::chi_squared chi(n - 1);
  const double lo = boost::math::quantile(chi, kTailProbability / 2),
               hi = boost::math::quantile(chi, 1 - kTailProbability / 2);
  const UnitReadings u = true_unit_readings(plan.orientation, 70.0);
  const double truth[3] = {u.g.x, u.g.y, u.g.z};
  for (int i = 0; i < 3; ++i) {
    const double sigma = w[i] / std::sqrt(double(kFrame));  // sigma of the mean of a frame
    const double s = sd_of(f.axis[i]);
    EXPECT_GT((n - 1) * s * s / (sigma * sigma), lo) << "axis " << i;
    EXPECT_LT((n - 1) * s * s / (sigma * sigma), hi) << "axis " << i;
    // The mean of the frames is the true reading: normal bound sigma / sqrt(n).
    EXPECT_NEAR(mean_of(f.axis[i]), truth[i], kZ * sigma / std::sqrt(n)) << "axis " << i;
  }
}

// Bound on the sample sd of frame means whose white part has variance vw and
// whose Gauss-Markov part has variance vg and frame-to-frame correlation rho:
// Bartlett's formula Var(s^2) ~ (2/n) sum_k c_k^2 over all lags k.
double sd_bound(double vw, double vg, double rho, double n) {
  const double sum_c2 = (vw + vg) * (vw + vg) + 2.0 * vg * vg * rho * rho / (1.0 - rho * rho);
  const double var_s2 = 2.0 / n * sum_c2;
  const double s2 = vw + vg;
  return kZ * std::sqrt(var_s2) / (2.0 * std::sqrt(s2));  // delta method: sd(s) = sd(s^2) / (2 s)
}

TEST(Simulate, DefaultSensorFramesOf100HaveThePapersSigma) {
  // A 2-hour record (the paper: no less than two hours per point) of the
  // default sensor, in frames.
  const SensorModel m = default_sensor();
  StationaryPlan plan;
  plan.orientation = {1.0, 0.0, 0.0};
  plan.duration_s = paper::stationary_record_s;
  const auto rows = simulate_stationary(m, plan, 2024);
  ASSERT_EQ(rows.size(), 450000u);
  const FrameSeries f = frames_of(rows, kFrame, false, m.site.gravity_mps2);
  const double n = static_cast<double>(f.axis[0].size());
  const double rho_frame = std::exp(-double(kFrame) * m.sample_period_s / m.accelerometer.gm_tau_s);
  for (int i = 0; i < 3; ++i) {
    const double vg = m.accelerometer.gm_sigma[i] * m.accelerometer.gm_sigma[i];
    const double vw = kPaperSigma[i] * kPaperSigma[i] - vg;
    EXPECT_NEAR(sd_of(f.axis[i]), kPaperSigma[i], sd_bound(vw, vg, rho_frame, n)) << "axis " << i;
  }
}

TEST(Simulate, DefaultSensorMeanIsTheSystematicReading) {
  // The noise has zero mean: the record's mean is expected(o). The bound is
  // dominated by the Gauss-Markov part: sd of the mean ~ gm_sigma sqrt(2 tau / T).
  const SensorModel m = default_sensor();
  StationaryPlan plan;
  plan.orientation = {2.0, 100.0, 200.0};
  plan.duration_s = paper::stationary_record_s;
  const auto rows = simulate_stationary(m, plan, 99);
  const FrameSeries f = frames_of(rows, kFrame, false, m.site.gravity_mps2);
  const RawSample e = VirtualSensor(m, 0).expected(plan.orientation);
  const double want[3] = {e.g.x / 9.81, e.g.y / 9.81, e.g.z / 9.81};
  for (int i = 0; i < 3; ++i) {
    const double sd_mean =
        std::hypot(m.accelerometer.gm_sigma[i] * std::sqrt(2 * m.accelerometer.gm_tau_s / plan.duration_s),
                   m.accelerometer.white_sigma[i] / std::sqrt(static_cast<double>(rows.size())));
    EXPECT_NEAR(mean_of(f.axis[i]), want[i], kZ * sd_mean) << "axis " << i;
  }
}

TEST(Simulate, NoiseAxesAreUncorrelated) {
  // Frames of the default sensor: correlation between any two of the
  // six axes is zero within Bartlett's bound sd(r) ~ sqrt(sum_k rho_a(k) rho_b(k) / n).
  const SensorModel m = default_sensor();
  StationaryPlan plan;
  plan.orientation = {0.5, 30.0, 0.0};
  plan.duration_s = paper::stationary_record_s;
  const auto rows = simulate_stationary(m, plan, 77);
  const FrameSeries fg = frames_of(rows, kFrame, false, 9.81), fb = frames_of(rows, kFrame, true, 50000.0);
  const std::vector<double>* axes[6] = {&fg.axis[0], &fg.axis[1], &fg.axis[2], &fb.axis[0], &fb.axis[1], &fb.axis[2]};
  const double n = static_cast<double>(fg.axis[0].size());
  const double rho = std::exp(-double(kFrame) * m.sample_period_s / m.accelerometer.gm_tau_s);
  const double share = 0.25;  // Gauss-Markov share of each frame variance (default sensor)
  const double sum = 1.0 + 2.0 * share * share * rho * rho / (1.0 - rho * rho);
  const double bound = kZ * std::sqrt(sum / n);
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b) EXPECT_LT(std::abs(correlation(*axes[a], *axes[b])), bound) << a << "," << b;
}

TEST(Simulate, GaussMarkovPartSurvivesAveraging) {
  // A sensor with only the low-frequency part: frames of 1000 samples (16 s)
  // keep most of its variance, sigma_n^2 = sigma^2 h(n, rho) (h from the AR(1)
  // closed form, checked against its white limit 1/n below), and the lag
  // correlation of raw samples at lag tau/dt is exp(-1).
  SensorModel m = ideal_sensor();
  m.accelerometer.gm_sigma = {1e-4, 1e-4, 1e-4};
  m.accelerometer.gm_tau_s = 8.0;
  StationaryPlan plan;
  plan.orientation = {5.0, 0.0, 0.0};
  plan.duration_s = 20000.0;
  const auto rows = simulate_stationary(m, plan, 4);
  const std::size_t lag = static_cast<std::size_t>(std::lround(m.accelerometer.gm_tau_s / m.sample_period_s));
  ASSERT_EQ(lag, 500u);  // 8 s / 16 ms
  const UnitReadings u = true_unit_readings(plan.orientation, 70.0);
  std::vector<double> x(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) x[k] = rows[k].reading.g.x / 9.81 - u.g.x;
  // Lag-500 autocorrelation; Bartlett sd for an AR(1) with rho_1 = exp(-1/500):
  // var(r_k) ~ (1/n)[(1 + r^2)(1 - r^{2k})/(1 - r^2) - 2 k r^{2k}].
  double r0 = 0, rk = 0;
  for (std::size_t k = 0; k < x.size(); ++k) r0 += x[k] * x[k];
  for (std::size_t k = 0; k + lag < x.size(); ++k) rk += x[k] * x[k + lag];
  const double r1 = std::exp(-1.0 / 500.0), r1k = std::exp(-1.0);
  const double nn = static_cast<double>(x.size());
  const double var_rk = ((1 + r1 * r1) * (1 - r1k * r1k) / (1 - r1 * r1) - 2.0 * lag * r1k * r1k) / nn;
  EXPECT_NEAR(rk / r0, std::exp(-1.0), kZ * std::sqrt(var_rk));
  // Frames of 1000: 16 s = 2 tau; h(1000, rho) = 0.568 (closed form
  // 2 (a - 1 + e^-a) / a^2 of the continuous process at a = T/tau = 2).
  const FrameSeries f = frames_of(rows, 1000, false, 9.81);
  const double a = 2.0, h_cont = 2.0 * (a - 1.0 + std::exp(-a)) / (a * a);
  EXPECT_NEAR(ar1_mean_variance_factor(1000, std::exp(-m.sample_period_s / 8.0)), h_cont, 1e-3);
  const double want = 1e-4 * std::sqrt(h_cont);
  // Bartlett's bound on the frame sd: autocovariance of window means of the
  // continuous process, c_0 = sigma^2 h, c_k = sigma^2 (1 - e^-a)^2 e^{-a(k-1)} / a^2 (k >= 1).
  const double nf = static_cast<double>(f.axis[0].size());
  const double c0 = h_cont, c1 = (1 - std::exp(-a)) * (1 - std::exp(-a)) / (a * a);
  const double sum_c2 = c0 * c0 + 2 * c1 * c1 / (1 - std::exp(-2 * a));
  const double sd_s = 1e-4 * std::sqrt(2.0 / nf * sum_c2) / (2.0 * std::sqrt(c0));
  EXPECT_NEAR(sd_of(f.axis[0]), want, kZ * sd_s);
  EXPECT_GT(sd_of(f.axis[0]), 1e-4 / std::sqrt(1000.0) * 10);  // far above the white-noise 1/sqrt(n) law
}

TEST(Simulate, AveragingFormulasMatchClosedForms) {
  EXPECT_DOUBLE_EQ(ar1_mean_variance_factor(100, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(ar1_mean_variance_factor(2, 0.5), (2 + 2 * 0.5) / 4.0);
  EXPECT_DOUBLE_EQ(ar1_mean_variance_factor(1, 0.9), 1.0);
  const double w = white_sigma_for_average(kPaperSigma[0], kFrame, 0.5 * kPaperSigma[0], 60.0, kPeriod);
  TriadModel t;
  t.white_sigma = {w, 0, 0};
  t.gm_sigma = {0.5 * kPaperSigma[0], 0, 0};
  t.gm_tau_s = 60.0;
  EXPECT_NEAR(averaged_sigma(t, 0, kFrame, kPeriod), kPaperSigma[0], 1e-18);
  test::expect_parameter_error([] { white_sigma_for_average(1e-4, kFrame, 2e-4, 60.0, kPeriod); }, "gm_sigma");
  test::expect_parameter_error([] { ar1_mean_variance_factor(0, 0.5); }, "n");
}

TEST(Simulate, DefaultSensorPredictsThePapersSigmaAfter100Samples) {
  const SensorModel m = default_sensor();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(averaged_sigma(m.accelerometer, i, kFrame, m.sample_period_s), kPaperSigma[i], 1e-16) << i;
}

TEST(Simulate, NormalSourceHasUnitVarianceAndZeroMean) {
  NormalSource rng(12345);
  const int n = 1000000;
  double s = 0, s2 = 0;
  for (int k = 0; k < n; ++k) {
    const double z = rng.normal();
    s += z;
    s2 += z * z;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, kZ / std::sqrt(double(n)));
  EXPECT_NEAR(var, 1.0, kZ * std::sqrt(2.0 / n));
}

// ------------------------------------------------------- procedures ----

TEST(Simulate, StandHasThePapersPattern) {
  // The paper's stand: 7 inclinations, the same 12 rolls 30 deg apart at
  // each, 100 frames of 100 raw samples per position.
  const StandPlan plan;
  ASSERT_EQ(plan.incs_deg.size(), 7u);
  ASSERT_EQ(plan.n_rolls, 12);
  const std::size_t per_position = plan.samples_per_position;
  ASSERT_EQ(per_position, 100u);
  const auto rows = simulate_stand(default_sensor(), plan, 8);
  ASSERT_EQ(rows.size(), 7u * 12u * per_position);
  std::map<std::string, int> count;
  std::map<std::pair<int, int>, std::string> station_of;
  std::map<int, double> inc_of_tilt;
  std::map<int, std::vector<double>> tf_of_roll;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StandRow& r = rows[k];
    ++count[r.station];
    auto [it, fresh] = station_of.emplace(std::pair{r.tilt, r.roll}, r.station);
    EXPECT_EQ(it->second, r.station);
    auto [ti, tfresh] = inc_of_tilt.emplace(r.tilt, r.set.inc_deg);
    EXPECT_EQ(ti->second, r.set.inc_deg) << "one inclination setting per tilt";
    if (k % per_position == 0) tf_of_roll[r.roll].push_back(r.set.tf_deg);
    if (k > 0) EXPECT_GT(r.t_s, rows[k - 1].t_s);
    EXPECT_EQ(r.set.azi_deg, 0.0);
  }
  EXPECT_EQ(count.size(), 84u);
  for (const auto& [s, c] : count) EXPECT_EQ(c, int(per_position)) << s;
  ASSERT_EQ(inc_of_tilt.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(inc_of_tilt[i], plan.incs_deg[i], 6 * plan.inc_setting_error_deg) << "tilt " << i;
    EXPECT_NE(inc_of_tilt[i], plan.incs_deg[i]) << "the setting is not exact";
  }
  // The same physical roll at every tilt, within jitter.
  ASSERT_EQ(tf_of_roll.size(), 12u);
  for (int j = 0; j < 12; ++j) {
    ASSERT_EQ(tf_of_roll[j].size(), 7u);
    for (double tf : tf_of_roll[j])
      EXPECT_NEAR(wrap180(tf - paper::roll_step_deg * j), 0.0, 6 * plan.roll_jitter_deg) << "roll " << j;
  }
  // Frames of 100 samples at 16 ms (1.6 s) inside a position; settle time between positions.
  ASSERT_EQ(plan.frame_samples, kFrame);
  const double frame_s = double(kFrame) * kPeriod;
  EXPECT_NEAR(rows[1].t_s - rows[0].t_s, frame_s, 1e-12);
  EXPECT_NEAR(rows[per_position].t_s - rows[per_position - 1].t_s, frame_s + plan.settle_s, 1e-9);
}

TEST(Simulate, StandFramesAreMeansOfRawSamples) {
  // A frame of 100 is the mean of the 100 raw samples the same seed gives
  // with --frame-samples 1 (same generator sequence).
  StandPlan framed;
  framed.incs_deg = {1.0, 16.0};
  framed.n_rolls = 3;
  framed.samples_per_position = 2;
  StandPlan raw = framed;
  raw.frame_samples = 1;
  raw.samples_per_position = 200;
  const auto f = simulate_stand(default_sensor(), framed, 9);
  const auto r = simulate_stand(default_sensor(), raw, 9);
  ASSERT_EQ(f.size(), 2u * 3u * 2u);
  for (std::size_t k = 0; k < f.size(); ++k) {
    double gx = 0;
    for (std::size_t m = 0; m < 100; ++m) gx += r[k * 100 + m].reading.g.x;
    EXPECT_NEAR(f[k].reading.g.x, gx / 100.0, 1e-15) << k;
    EXPECT_EQ(f[k].station, r[k * 100].station);
  }
}

TEST(Simulate, CheckPositionsLieBetweenTheNodesAtFourAzimuths) {
  const CheckPlan plan;
  const auto rows = simulate_check(default_sensor(), plan, 8);
  ASSERT_EQ(rows.size(), 4u * 6u * 12u * plan.samples_per_position);
  std::set<std::string> stations;
  std::set<double> azimuths;
  for (const StandRow& r : rows) {
    stations.insert(r.station);
    azimuths.insert(r.set.azi_deg);
    EXPECT_NEAR(r.set.inc_deg, plan.incs_deg[r.tilt], 6 * plan.inc_setting_error_deg);
    EXPECT_NEAR(wrap180(r.set.tf_deg - (15.0 + 30.0 * r.roll)), 0.0, 6 * plan.tf_jitter_deg);
  }
  EXPECT_EQ(stations.size(), 288u);
  EXPECT_EQ(azimuths, (std::set<double>(paper::check_azimuths_deg.begin(), paper::check_azimuths_deg.end())));
}

TEST(Simulate, SurveyRunsSmoothlyFromNearVertical) {
  const SurveyPlan plan;
  const auto frames = simulate_survey(ideal_sensor(), plan, 1);
  ASSERT_EQ(frames.size(), 3001u);  // 600 m every 0.2 m, both ends
  EXPECT_NEAR(frames.front().set.inc_deg, 0.1, 1e-12);
  EXPECT_NEAR(frames.back().set.inc_deg, 8.0, 1e-9);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    EXPECT_NEAR(frames[k].md_m - frames[k - 1].md_m, 0.2, 1e-9);
    EXPECT_NEAR(frames[k].t_s - frames[k - 1].t_s, double(kFrame) * kPeriod, 1e-9);
    EXPECT_LT(std::abs(frames[k].set.inc_deg - frames[k - 1].set.inc_deg), 0.05);
    EXPECT_LT(std::abs(wrap180(frames[k].set.tf_deg - frames[k - 1].set.tf_deg)), 1.0);
    const auto a = station_angles(frames[k].reading.g, std::optional<Vec3<double>>(frames[k].reading.b));
    ASSERT_TRUE(a && a->tf_rad && a->azi_rad);
    EXPECT_NEAR(rad_to_deg(a->inc_rad), frames[k].set.inc_deg, kAngleTolDeg);
    EXPECT_NEAR(wrap180(rad_to_deg(*a->tf_rad) - frames[k].set.tf_deg), 0.0, kAngleTolDeg);
    EXPECT_NEAR(wrap180(rad_to_deg(*a->azi_rad) - frames[k].set.azi_deg), 0.0, kAngleTolDeg);
  }
}

TEST(Simulate, SameSeedSameRowsDifferentSeedDifferentRows) {
  StandPlan plan;
  plan.incs_deg = {0.5, 16.0};
  const auto a = simulate_stand(default_sensor(), plan, 42);
  const auto b = simulate_stand(default_sensor(), plan, 42);
  const auto c = simulate_stand(default_sensor(), plan, 43);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].reading.g.x, b[k].reading.g.x);
    EXPECT_EQ(a[k].reading.b.z, b[k].reading.b.z);
    EXPECT_EQ(a[k].set.inc_deg, b[k].set.inc_deg);
    differs = differs || a[k].reading.g.x != c[k].reading.g.x;
  }
  EXPECT_TRUE(differs);
}

TEST(Simulate, ImpossiblePlansAreRefusedNamingTheField) {
  const SensorModel m = ideal_sensor();
  auto stand = [&m](auto change) {
    StandPlan p;
    p.incs_deg = {1.0};
    change(p);
    return [m, p] { simulate_stand(m, p, 1); };
  };
  test::expect_parameter_error(stand([](StandPlan& p) { p.incs_deg = {}; }), "incs_deg");
  EXPECT_EQ(test::expect_parameter_error(stand([](StandPlan& p) { p.incs_deg = {0.0}; }), "incs_deg"),
            "the stand's inclination setting 0 deg is outside (0, 180)");
  test::expect_parameter_error(stand([](StandPlan& p) { p.n_rolls = 0; }), "n_rolls");
  EXPECT_EQ(
      test::expect_parameter_error(stand([](StandPlan& p) { p.samples_per_position = 0; }), "samples_per_position"),
      "the number of rows per position must be at least 1, got 0");
  test::expect_parameter_error(stand([](StandPlan& p) { p.frame_samples = 0; }), "frame_samples");
  test::expect_parameter_error(stand([](StandPlan& p) { p.roll_jitter_deg = -1; }), "roll_jitter_deg");
  test::expect_parameter_error(stand([](StandPlan& p) { p.settle_s = -1; }), "settle_s");
  CheckPlan c;
  c.tfs_deg = {};
  test::expect_parameter_error([&] { simulate_check(m, c, 1); }, "tfs_deg");
  c = CheckPlan{};
  c.tf_jitter_deg = std::nan("");
  test::expect_parameter_error([&] { simulate_check(m, c, 1); }, "tf_jitter_deg");
  StationaryPlan s;
  s.duration_s = 0.001;
  test::expect_parameter_error([&] { simulate_stationary(m, s, 1); }, "duration_s");
  s = StationaryPlan{};
  s.orientation.inc_deg = 181;
  test::expect_parameter_error([&] { simulate_stationary(m, s, 1); }, "orientation.inc_deg");
  SurveyPlan v;
  v.md_step_m = 0;
  test::expect_parameter_error([&] { simulate_survey(m, v, 1); }, "md_step_m");
  SensorModel fast = m;
  fast.sample_period_s = 1e-7;
  test::expect_parameter_error([&] { VirtualSensor(fast, 1); }, "sample_period_s");
}

// Accepted survey steps give strictly increasing depths, read off the frames
// (not from the criterion): from md 0 to md 1e17, across the binade of 2^53
// (where doubles go from 1 to 2 apart), descending the step by halves until
// the plan is refused; the step that repeats depths (1 m at 1e16 m) is refused.
TEST(Simulate, EverySurveyStepAcceptedGivesIncreasingDepths) {
  const SensorModel m = ideal_sensor();
  for (const double start : {0.0, 1234.5678, 0x1p53 - 10.0, 1e16, -1e16, 3e17}) {
    int accepted = 0;
    bool refused = false;
    for (double step = 1024.0; step > 1e-3 && !refused; step /= 2.0) {
      SurveyPlan p;
      p.md_start_m = start;
      p.md_step_m = step;
      p.length_m = 20.0 * step;
      p.samples_per_frame = 1;
      std::vector<SurveyFrame> frames;
      try {
        frames = simulate_survey(m, p, 1);
      } catch (const ParameterError& e) {
        EXPECT_EQ(e.parameter(), std::string("md_step_m")) << e.what();
        refused = true;
        continue;
      }
      ++accepted;
      ASSERT_EQ(frames.size(), 21u) << start << " " << step;
      for (std::size_t f = 1; f < frames.size(); ++f)
        ASSERT_LT(frames[f - 1].md_m, frames[f].md_m) << "md_start " << start << " step " << step << " frame " << f;
    }
    EXPECT_GT(accepted, 0) << start;
    // Beyond 2^53 the halving reaches a step that the depths cannot show.
    if (std::abs(start) > 0x1p53) EXPECT_TRUE(refused) << start;
  }
  SurveyPlan p;
  p.md_start_m = 1e16;
  p.length_m = 10;
  p.md_step_m = 1;
  test::expect_parameter_error([&] { simulate_survey(m, p, 1); }, "md_step_m");
  p.md_start_m = 1e300;
  p.length_m = 0;
  test::expect_parameter_error([&] { simulate_survey(m, p, 1); }, "md_start_m");
}

// Plan quantities of 1e308 are refused by their field before any reading is
// made; the largest values allowed give finite readings.
TEST(Simulate, PlanTimesAndLengthsHaveRanges) {
  const SensorModel m = ideal_sensor();
  auto stand = [&m](auto change) {
    StandPlan p;
    p.incs_deg = {1.0, 16.0};
    p.n_rolls = 3;
    p.samples_per_position = 1;
    p.frame_samples = 1;
    change(p);
    return [m, p] { return simulate_stand(m, p, 1); };
  };
  test::expect_parameter_error(stand([](StandPlan& p) { p.settle_s = 1e308; }), "settle_s");
  test::expect_parameter_error(stand([](StandPlan& p) { p.tilt_change_s = 1e308; }), "tilt_change_s");
  test::expect_parameter_error(stand([](StandPlan& p) { p.settle_s = max_pause_s * (1 + 1e-15); }), "settle_s");
  const auto rows = stand([](StandPlan& p) {
    p.settle_s = max_pause_s;
    p.tilt_change_s = max_pause_s;
  })();
  ASSERT_EQ(rows.size(), 6u);
  // Two settles, one tilt change, two more settles, one sample period per row.
  EXPECT_NEAR(rows.back().t_s, 5 * max_pause_s + 5 * m.sample_period_s, 1e-6);
  for (const auto& r : rows) EXPECT_TRUE(std::isfinite(r.reading.g.x + r.reading.b.x));
  CheckPlan c;
  c.settle_s = 1e308;
  test::expect_parameter_error([&] { simulate_check(m, c, 1); }, "settle_s");
  VirtualSensor sensor(m, 1);
  test::expect_parameter_error([&] { sensor.wait(1e308); }, "seconds");

  auto survey = [&m](auto change) {
    SurveyPlan p;
    p.length_m = 10;
    p.samples_per_frame = 1;
    change(p);
    return [m, p] { return simulate_survey(m, p, 1); };
  };
  test::expect_parameter_error(survey([](SurveyPlan& p) { p.tf_turns_per_100m = 1e308; }), "tf_turns_per_100m");
  test::expect_parameter_error(survey([](SurveyPlan& p) { p.tf_turns_per_100m = -1001; }), "tf_turns_per_100m");
  test::expect_parameter_error(survey([](SurveyPlan& p) { p.length_m = 1e308; }), "length_m");
  test::expect_parameter_error(survey([](SurveyPlan& p) { p.md_step_m = 1e308; }), "md_step_m");
  test::expect_parameter_error(survey([](SurveyPlan& p) { p.wobble_period_m = 1e-320; }), "wobble_period_m");
  test::expect_parameter_error(survey([](SurveyPlan& p) { p.wobble_period_m = -37; }), "wobble_period_m");
  // The extremes allowed: 1000 turns per 100 m (3.6 deg per cm) over 1e6 m, a 1 mm wobble.
  const auto frames = survey([](SurveyPlan& p) {
    p.tf_turns_per_100m = max_tf_turns_per_100m;
    p.wobble_period_m = min_wobble_period_m;
    p.length_m = max_survey_length_m;
    p.md_step_m = max_survey_length_m / 4;
  })();
  ASSERT_EQ(frames.size(), 5u);
  for (const auto& f : frames) {
    EXPECT_TRUE(std::isfinite(f.reading.g.x + f.reading.g.y + f.reading.b.z));
    EXPECT_GE(f.set.tf_deg, 0.0);
    EXPECT_LT(f.set.tf_deg, 360.0);
  }
  // 1e6 m at 10 turns per metre is 1e7 whole turns: the toolface is back at the start.
  EXPECT_LT(std::min(frames.back().set.tf_deg, 360.0 - frames.back().set.tf_deg), 1e-6);
}

// ------------------------------------------------------- sensor file ----

void expect_same(const TriadModel& a, const TriadModel& b) {
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.misalignment, b.misalignment);
  EXPECT_EQ(a.nonlinearity, b.nonlinearity);
  EXPECT_EQ(a.white_sigma, b.white_sigma);
  EXPECT_EQ(a.gm_sigma, b.gm_sigma);
  EXPECT_EQ(a.gm_tau_s, b.gm_tau_s);
}

TEST(SensorFile, DefaultRoundTripsExactly) {
  const SensorModel d = default_sensor();
  const SensorModel r = sensor_from_json(sensor_to_json(d), "default.json");
  EXPECT_EQ(r.name, d.name);
  EXPECT_EQ(r.sample_period_s, d.sample_period_s);
  EXPECT_EQ(r.site.gravity_mps2, d.site.gravity_mps2);
  EXPECT_EQ(r.site.field_nT, d.site.field_nT);
  EXPECT_EQ(r.site.dip_deg, d.site.dip_deg);
  expect_same(r.accelerometer, d.accelerometer);
  expect_same(r.magnetometer, d.magnetometer);
  EXPECT_EQ(sensor_to_json(r), sensor_to_json(d));
}

TEST(SensorFile, MissingErrorTermsAreZero) {
  const auto s = sensor_from_json(
      R"({"schema":"plumb.sensor","version":1,"sample_period_s":0.02,
          "site":{"gravity_mps2":1,"field_nT":1,"dip_deg":60},
          "accelerometer":{"bias":[1e-4,0,0]},"magnetometer":{}})",
      "s.json");
  EXPECT_EQ(s.accelerometer.bias[0], 1e-4);
  EXPECT_EQ(s.accelerometer.white_sigma, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(s.sample_period_s, 0.02);
}

// The DataError message for `text`, or "" when it parses.
std::string error_of(const std::string& text) {
  try {
    sensor_from_json(text, "bad.json");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

std::string with(const std::string& accel) {
  return R"({"schema":"plumb.sensor","version":1,"sample_period_s":0.016,
             "site":{"gravity_mps2":9.81,"field_nT":50000,"dip_deg":70},
             "accelerometer":)" +
         accel + R"(,"magnetometer":{}})";
}

TEST(SensorFile, BadFieldsAreNamed) {
  EXPECT_NE(error_of(with(R"({"bias":[0,"x",0]})")).find("accelerometer.bias[1]"), std::string::npos);
  EXPECT_NE(error_of(with(R"({"bias":[0,0]})")).find("accelerometer.bias"), std::string::npos);
  EXPECT_NE(error_of(with(R"({"bais":[0,0,0]})")).find("accelerometer.bais': unknown field"), std::string::npos);
  EXPECT_NE(error_of(with(R"({"white_sigma":[-1e-3,0,0]})")).find("accelerometer.white_sigma[0]"), std::string::npos);
  EXPECT_NE(error_of(with(R"({"misalignment_rad":[[1e-4,0,0],[0,0,0],[0,0,0]]})")).find("misalignment_rad[0][0]"),
            std::string::npos);
  EXPECT_NE(error_of(with(R"({"gm_sigma":[1e-4,0,0]})")).find("accelerometer.gm_tau_s"), std::string::npos);
  EXPECT_NE(error_of(with(R"({"scale":[0.5,0,0]})")).find("accelerometer.scale[0]"), std::string::npos);
  EXPECT_NE(error_of(R"({"schema":"plumb.sensor","version":1})").find("'sample_period_s': missing"), std::string::npos);
  EXPECT_NE(error_of(R"({"schema":"other","version":1})").find("'schema'"), std::string::npos);
  EXPECT_NE(error_of(R"({"schema":"plumb.sensor","version":1,"sample_period_s":0.016,
                         "site":{"gravity_mps2":9.81,"field_nT":50000,"dip_deg":95}})")
                .find("site.dip_deg"),
            std::string::npos);
  const std::string syntax = error_of("{\n\"schema\": \"plumb.sensor\",\n oops }");
  EXPECT_EQ(syntax.rfind("bad.json:3:", 0), 0u) << syntax;
  EXPECT_EQ(error_of(with("{}")), "");
}

}  // namespace
}  // namespace plumb
