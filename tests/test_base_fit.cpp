// The base calibration's fit (plumb/core/base_fit.hpp) against an independent
// forward model: a tool with a known calibration error (a matrix and an
// offset per triad, the inverse of what the fit is to find) oriented by the
// rotation matrices of tests/forward_model.hpp, reading gravity and the field
// with noise. The fit must find the calibration within its stated
// uncertainties, the uncertainties must be honest over many seeds, and the
// calibrated readings of orientations the tumble never visited must give
// inclination and azimuth at the noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <plumb/core/angles.hpp>
#include <plumb/core/base_fit.hpp>
#include <plumb/core/error.hpp>

#include "forward_model.hpp"

namespace plumb {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double dip_deg = 62.0;
constexpr double g_total = 9.81, b_total = 48000.0;

Vec3<double> v3(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Vector3d ev(const Vec3<double>& v) { return {v.x, v.y, v.z}; }

/// A triad's true error: raw = E u |F| + o, E = C^-1 for a C with det 1 and
/// (for the accelerometer) a symmetric x-y block: the fit's own convention,
/// so its C must equal C_true.
struct TrueTriad {
  Matrix3d c;  // the calibration the fit must find (det 1)
  Vector3d offset;
  Vector3d raw(const Vector3d& unit, double magnitude) const { return c.inverse() * unit * magnitude + offset; }
};

TrueTriad true_triad(std::mt19937_64& rng, bool symmetric_xy, double magnitude) {
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix3d c = Matrix3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c(r, k) += (r == k ? 0.02 : 0.01) * n(rng);
  if (symmetric_xy) c(0, 1) = c(1, 0);
  c /= std::cbrt(c.determinant());
  return {c, Vector3d(n(rng), n(rng), n(rng)) * 0.02 * magnitude};
}

struct Truth {
  TrueTriad acc, mag;
};

Truth make_truth(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return {true_triad(rng, true, g_total), true_triad(rng, false, b_total)};
}

/// The usual tumble: the six axis directions and the eight cube diagonals,
/// each at rolls 0, 90, 180, 270 deg (+ up to 5 deg).
std::vector<test::Orientation> tumble_orientations(std::mt19937_64& rng) {
  std::vector<test::Orientation> out;
  std::uniform_real_distribution<double> jitter(-5, 5);
  std::vector<std::pair<double, double>> dirs{{1, 0}, {179, 0}, {90, 0}, {90, 90}, {90, 180}, {90, 270}};
  const double diag = std::acos(1 / std::sqrt(3.0)) * 180 / std::numbers::pi;
  for (int k = 0; k < 4; ++k) {
    dirs.push_back({diag, 45 + 90 * k});
    dirs.push_back({180 - diag, 45 + 90 * k});
  }
  for (const auto& [inc, azi] : dirs) {
    // one direction per group (as set, a little off the nominal one), four rolls
    const double i = inc + jitter(rng) * 0.1, a = azi + jitter(rng) * 0.1;
    for (int r = 0; r < 4; ++r) out.push_back({i, 90.0 * r + jitter(rng), a});
  }
  return out;
}

BaseShot shot_at(const Truth& t, const test::Orientation& o, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  const Vector3d ug = test::gravity_reading(o) + Vector3d(n(rng), n(rng), n(rng));
  const Vector3d um = test::magnetic_reading(o, dip_deg) + Vector3d(n(rng), n(rng), n(rng));
  BaseShot s;
  s.gravity = v3(t.acc.raw(ug, g_total));
  s.magnetic = v3(t.mag.raw(um, b_total));
  return s;
}

std::vector<BaseShot> tumble(const Truth& t, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<BaseShot> shots;
  const auto orientations = tumble_orientations(rng);
  for (std::size_t i = 0; i < orientations.size(); ++i) {
    auto s = shot_at(t, orientations[i], sigma, rng);
    s.group = std::to_string(i / 4 + 1);
    s.name = std::to_string(i + 1);
    s.line = i + 2;
    shots.push_back(s);
  }
  return shots;
}

// Every parameter of both triads and the field within 4.5 standard
// uncertainties of the truth (with the fit's roll convention the truth is
// unique), |G| and |B| as well.
TEST(BaseFit, FindsAKnownCalibrationWithinItsUncertainties) {
  const Truth t = make_truth(11);
  const auto shots = tumble(t, 1e-3, 12);
  BaseFitOptions o;
  o.model = BaseModel::linear;
  const auto r = fit_base(shots, o);
  const auto& cal = r.calibration;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(cal.accelerometer.matrix[i][k], t.acc.c(i, k), 4.5 * r.accelerometer_sd.matrix[i][k]) << i << k;
      EXPECT_NEAR(cal.magnetometer.matrix[i][k], t.mag.c(i, k), 4.5 * r.magnetometer_sd.matrix[i][k]) << i << k;
    }
    EXPECT_NEAR(cal.accelerometer.offset[i], t.acc.offset[i], 4.5 * r.accelerometer_sd.offset[i]);
    EXPECT_NEAR(cal.magnetometer.offset[i], t.mag.offset[i], 4.5 * r.magnetometer_sd.offset[i]);
  }
  EXPECT_NEAR(cal.accelerometer.magnitude, g_total, 4.5 * r.accelerometer_sd.magnitude);
  EXPECT_NEAR(cal.magnetometer.magnitude, b_total, 4.5 * r.magnetometer_sd.magnitude);
  EXPECT_NEAR(cal.dip_rad * 180 / std::numbers::pi, dip_deg, 4.5 * r.dip_sd_rad * 180 / std::numbers::pi);
  // the noise sets delta: 100 x sqrt(6 sigma^2 (1 - parameters / observations)),
  // 24 calibration parameters (less the roll zero), the dip, and per group a
  // direction (3) and three rolls
  const double parameters = 23 + 1 + 14 * (3 + 3), observations = 6.0 * 56;
  EXPECT_NEAR(r.delta, 100 * std::sqrt(6.0 * (1 - parameters / observations)) * 1e-3, 0.02);
  EXPECT_FALSE(r.held_out_direction_deg == std::nullopt);
  for (const auto& s : r.shots) EXPECT_FALSE(s.bad) << s.name;
}

// The uncertainties are honest: over 20 tumbles of independent noise, the
// errors of the 42 parameters divided by their standard uncertainties have
// an rms near 1.
TEST(BaseFit, UncertaintiesMatchTheScatterOverSeeds) {
  const Truth t = make_truth(21);
  double s2 = 0;
  std::size_t n = 0;
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    BaseFitOptions o;
    o.model = BaseModel::linear;
    const auto r = fit_base(tumble(t, 1e-3, seed), o);
    auto add = [&](double fit, double truth, double sd) {
      s2 += (fit - truth) * (fit - truth) / (sd * sd);
      ++n;
    };
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (!(i == 1 && k == 0))
          add(r.calibration.accelerometer.matrix[i][k], t.acc.c(i, k), r.accelerometer_sd.matrix[i][k]);
        add(r.calibration.magnetometer.matrix[i][k], t.mag.c(i, k), r.magnetometer_sd.matrix[i][k]);
      }
      add(r.calibration.accelerometer.offset[i], t.acc.offset[i], r.accelerometer_sd.offset[i]);
      add(r.calibration.magnetometer.offset[i], t.mag.offset[i], r.magnetometer_sd.offset[i]);
    }
    add(r.calibration.dip_rad, dip_deg * std::numbers::pi / 180, r.dip_sd_rad);
  }
  const double rms_z = std::sqrt(s2 / double(n));
  EXPECT_GT(rms_z, 0.8);
  EXPECT_LT(rms_z, 1.25);
}

// The calibrated readings of orientations the tumble never visited: the
// inclination and the azimuth at the noise (1e-3 per axis: 0.057 deg per
// component), against errors of degrees raw.
TEST(BaseFit, CalibratedReadingsGiveTheTrueAnglesAtUnseenOrientations) {
  const Truth t = make_truth(31);
  BaseFitOptions o;
  o.model = BaseModel::linear;
  const auto r = fit_base(tumble(t, 1e-3, 32), o);
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> inc(3, 177), ang(0, 360);
  double inc2 = 0, azi2 = 0, raw_inc2 = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const test::Orientation orient{inc(rng), ang(rng), ang(rng)};
    const auto s = shot_at(t, orient, 0.0, rng);
    const auto g = r.calibration.apply_gravity(s.gravity), m = r.calibration.apply_magnetic(s.magnetic);
    const auto a = station_angles<double>(g, m);
    const auto raw = station_angles<double>(s.gravity, s.magnetic);
    ASSERT_TRUE(a && a->azi_rad && raw);
    const double di = a->inc_rad * 180 / std::numbers::pi - orient.inc_deg;
    const double da = wrap_180(*a->azi_rad * 180 / std::numbers::pi - orient.azi_deg);
    inc2 += di * di;
    azi2 += da * da * std::pow(std::sin(a->inc_rad), 2);  // azimuth error as a direction error
    raw_inc2 += std::pow(raw->inc_rad * 180 / std::numbers::pi - orient.inc_deg, 2);
  }
  EXPECT_LT(std::sqrt(inc2 / n), 0.03);
  EXPECT_LT(std::sqrt(azi2 / n), 0.06);
  EXPECT_GT(std::sqrt(raw_inc2 / n), 0.3);  // the tool needed the calibration
}

// One group of rolls and free shots in other directions (the SAP protocol)
// is enough.
TEST(BaseFit, OneGroupAndFreeShotsAreEnough) {
  const Truth t = make_truth(41);
  auto shots = tumble(t, 1e-3, 42);
  for (auto& s : shots)
    if (s.group != "3") s.group.clear();
  const auto r = fit_base(shots, {});
  EXPECT_EQ(r.calibration.model, BaseModel::linear);
  EXPECT_FALSE(r.model_chosen);
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_EQ(r.held_out_direction_deg, std::nullopt);
  EXPECT_NEAR(r.calibration.magnetometer.magnitude, b_total, 5 * r.magnetometer_sd.magnitude);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("cross-validation"), std::string::npos);
}

// A shot 3 deg off its group's direction is named, and only it.
TEST(BaseFit, NamesABadShot) {
  const Truth t = make_truth(51);
  std::mt19937_64 rng(52);
  auto shots = tumble(t, 1e-3, 53);
  // shot 23 (group 6) taken 3 deg away from the direction its group shares
  test::Orientation off{90.0 + 3.0, 90.0 * 2, 270.0};
  auto bad = shot_at(t, off, 1e-3, rng);
  shots[22].gravity = bad.gravity;
  shots[22].magnetic = bad.magnetic;
  BaseFitOptions opt;
  opt.model = BaseModel::linear;
  const auto r = fit_base(shots, opt);
  for (const auto& s : r.shots) EXPECT_EQ(s.bad, s.name == "23") << s.name << " " << s.total_deg;
}

std::string error_of(const std::vector<BaseShot>& shots) {
  try {
    fit_base(shots, {.model = BaseModel::linear, .source = "shots.csv"});
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(BaseFit, RefusesWhatCannotBeDetermined) {
  const Truth t = make_truth(61);
  const auto shots = tumble(t, 1e-3, 62);
  // fewer than 12 shots
  EXPECT_NE(error_of({shots.begin(), shots.begin() + 11}).find("at least 12"), std::string::npos);
  // no group at all
  auto free = shots;
  for (auto& s : free) s.group.clear();
  EXPECT_NE(error_of(free).find("no group"), std::string::npos);
  // a reading that is not finite names its line
  auto nan = shots;
  nan[5].gravity.y = std::nan("");
  EXPECT_NE(error_of(nan).find("shots.csv:7: shot 6"), std::string::npos);
  // every shot horizontal: the accelerometer's readings lie in one plane
  std::vector<BaseShot> plane;
  std::mt19937_64 rng(63);
  for (int i = 0; i < 24; ++i) {
    auto s = shot_at(t, {90.0, 90.0 * (i % 4), 60.0 * (i / 4)}, 1e-3, rng);
    s.group = std::to_string(i / 4);
    plane.push_back(s);
  }
  EXPECT_NE(error_of(plane).find("one plane"), std::string::npos) << error_of(plane);
  // the one group's rolls do not turn
  auto still = shots;
  for (std::size_t i = 0; i < still.size(); ++i)
    if (i >= 4) still[i].group.clear();
  for (std::size_t i = 1; i < 4; ++i) {
    still[i].gravity = still[0].gravity;
    still[i].magnetic = still[0].magnetic;
  }
  EXPECT_NE(error_of(still).find("rolls turn"), std::string::npos) << error_of(still);
  // a reversed axis is named
  auto reversed = shots;
  for (auto& s : reversed) s.magnetic.y = -s.magnetic.y;
  EXPECT_NE(error_of(reversed).find("reversed, gy or by"), std::string::npos) << "[" << error_of(reversed) << "]";
}

// A group whose rolls barely turn among groups that do: a warning names it.
TEST(BaseFit, WarnsOfAGroupWhoseRollsDoNotTurn) {
  const Truth t = make_truth(71);
  auto shots = tumble(t, 1e-3, 72);
  std::mt19937_64 rng(73);
  for (int r = 0; r < 4; ++r) {
    auto s = shot_at(t, {45.0, 10.0 + 2.0 * r, 300.0}, 1e-3, rng);
    s.group = "still";
    s.name = "s" + std::to_string(r);
    shots.push_back(s);
  }
  BaseFitOptions o;
  o.model = BaseModel::linear;
  const auto r = fit_base(shots, o);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("group still") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace plumb
