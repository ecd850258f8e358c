// Corrector::correct_reading, the correction of one reading (G, B), against
// independent truth. The readings come from the rotation-matrix forward model
// (tests/forward_model.hpp): the accelerometer reads the tool at toolface
// tf_raw, the magnetometer at the true toolface tf_raw + d, i.e. the
// accelerometer's toolface is off by -d, as a tabulated toolface error makes
// it. The table holds dphi = d(theta, phi) in a closed form that the
// interpolators reproduce exactly where it is queried (docs/interpolation.md:
// a + b ln(theta) + c phi away from the seam phi = 0; the extrapolation rules
// below the lowest row on the forms each is exact for). The corrected
// toolface must then be the true one and the corrected azimuth, eq. (3) with
// it, the forward model's azimuth.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/error.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/sim/simulate.hpp>

#include "cli_runner.hpp"
#include "forward_model.hpp"

namespace plumb {
namespace {

constexpr double kTolDeg = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const std::vector<double> kIncs{0.25, 0.5, 1, 2, 4, 8, 16};

using Form = std::function<double(double theta_rad, double phi_rad)>;  // dphi, deg

double angle_diff_deg(double a, double b) { return std::abs(wrap_180(a - b)); }
unsigned bits(std::initializer_list<CorrectionFlag> flags) {
  unsigned b = 0;
  for (auto f : flags) b |= unsigned(f);
  return b;
}

// A stand-shaped table: 7 rows, 12 roll positions every 30 deg from 3 deg;
// each row's toolfaces shifted by up to 6 deg (~ 1 / sin(theta), as a
// transverse bias shifts them) and, with `theta_jitter`, its inclinations
// spread by +-2 %. dphi_deg = form(theta, phi) at every node.
CalibrationTable closed_form_table(const Form& form, bool theta_jitter = true) {
  CalibrationTable t;
  t.sensor_id = "closed form";
  t.source_file = "closed-form stand";
  t.created_by = "test_correction";
  t.reference_tilt = static_cast<long long>(kIncs.size() - 1);
  for (std::size_t i = 0; i < kIncs.size(); ++i) {
    TableRow row;
    row.tilt = static_cast<long long>(i);
    const double shift_deg = 6.0 * std::sin(test::rad(kIncs.front())) / std::sin(test::rad(kIncs[i]));
    double sum = 0;
    for (int j = 0; j < 12; ++j) {
      const double roll_deg = 3.0 + 30.0 * j;
      TableNode n;
      n.roll = j;
      n.station = "T" + std::to_string(i) + "R" + std::to_string(j);
      n.inc_deg = kIncs[i] * (theta_jitter ? 1.0 + 0.02 * std::sin(1.7 * j + double(i)) : 1.0);
      n.tf_deg = wrap_360(roll_deg + shift_deg * std::cos(test::rad(roll_deg + 40.0)));
      n.dphi_deg = form(test::rad(n.inc_deg), test::rad(n.tf_deg));
      n.samples = 100;
      row.p_max_deg = std::max(row.p_max_deg, std::abs(n.dphi_deg));
      sum += n.inc_deg;
      row.nodes.push_back(n);
    }
    row.inc_deg = sum / 12.0;
    t.rows.push_back(row);
  }
  t.reference_inc_deg = t.rows.back().inc_deg;
  return t;
}

// A linear form: exact for both interpolators at phi in 120..240 deg.
// 1.2 to 5.3 deg from 15 down to 0.3 deg (phi in 120..240 deg).
double linear_form(double theta_rad, double phi_rad) { return -1.0 - 0.8 * std::log(theta_rad) + 0.5 * phi_rad; }

struct Reading {
  Vec3<double> G, B;
  test::Orientation truth;  // what the tool really is: the corrected angles' target
};

// Accelerometer at (inc, tf_raw, azi); magnetometer at the true toolface
// tf_raw + d, with d the table's form at the raw angles.
Reading reading(double inc_deg, double tf_raw_deg, double azi_deg, const Form& form) {
  const double d = form(test::rad(inc_deg), test::rad(tf_raw_deg));
  const test::Orientation raw{inc_deg, tf_raw_deg, azi_deg};
  const test::Orientation truth{inc_deg, wrap_360(tf_raw_deg + d), azi_deg};
  const Eigen::Vector3d g = test::gravity_reading(raw, 9.81);
  const Eigen::Vector3d b = test::magnetic_reading(truth, 62.0, 50000.0);
  return {{g.x(), g.y(), g.z()}, {b.x(), b.y(), b.z()}, truth};
}

Corrector corrector(const CalibrationTable& t, InterpolationMethod m, Extrapolation below = Extrapolation::inverse_sine,
                    std::optional<double> max_inc_deg = std::nullopt) {
  return Corrector(t, CorrectorOptions{m, below, max_inc_deg}, "closed-form table");
}

const InterpolationMethod kMethods[] = {InterpolationMethod::spline, InterpolationMethod::triangulation};

void expect_restores_truth(const std::optional<CorrectedReading>& c, const Reading& r, unsigned want_flags,
                           const std::string& what) {
  ASSERT_TRUE(c.has_value()) << what;
  EXPECT_EQ(c->flags, want_flags) << what << ": " << correction_flag_words(c->flags);
  ASSERT_TRUE(c->tf_corr_rad && c->azi_corr_rad) << what;
  EXPECT_NEAR(rad_to_deg(c->angles.inc_rad), r.truth.inc_deg, kTolDeg) << what;
  EXPECT_LT(angle_diff_deg(rad_to_deg(*c->tf_corr_rad), r.truth.tf_deg), kTolDeg) << what;
  EXPECT_LT(angle_diff_deg(rad_to_deg(*c->azi_corr_rad), r.truth.azi_deg), kTolDeg) << what;
  // The raw toolface is off by dphi, and the correction adds exactly that.
  EXPECT_NEAR(wrap_180(rad_to_deg(*c->tf_corr_rad - *c->angles.tf_rad)), c->dphi_deg, kTolDeg) << what;
}

TEST(CorrectReading, InsideTheTableRestoresTheTrueToolfaceAndAzimuth) {
  // The spline reproduces a + b ln(theta) + c phi only on rows of constant
  // theta (Hyman's limit of the row's u(phi) is not linear in the data); the
  // triangulation on any rows.
  struct Case {
    InterpolationMethod method;
    bool theta_jitter;
  };
  for (const Case k : {Case{InterpolationMethod::spline, false}, Case{InterpolationMethod::triangulation, false},
                       Case{InterpolationMethod::triangulation, true}}) {
    const Corrector c = corrector(closed_form_table(linear_form, k.theta_jitter), k.method);
    int n = 0;
    for (double inc : {0.3, 0.7, 1.4, 3.0, 6.5, 12.0, 15.0})
      for (double tf = 125.0; tf <= 235.0; tf += 11.0)
        for (double azi : {10.0, 135.0, 290.0}) {
          const Reading r = reading(inc, tf, azi, linear_form);
          const auto got = c.correct_reading(r.G, r.B);
          const std::string what = std::string(method_name(k.method)) + (k.theta_jitter ? " (theta spread)" : "") +
                                   " inc " + std::to_string(inc) + " tf " + std::to_string(tf) + " azi " +
                                   std::to_string(azi);
          expect_restores_truth(got, r, bits({CorrectionFlag::corrected}), what);
          // The correction matters: the raw toolface is off by d > 1 deg, and the azimuth with it.
          EXPECT_GT(angle_diff_deg(rad_to_deg(*got->angles.tf_rad), r.truth.tf_deg), 1.0) << what;
          EXPECT_GT(angle_diff_deg(rad_to_deg(*got->angles.azi_rad), r.truth.azi_deg), 0.1) << what;
          ++n;
        }
    EXPECT_EQ(n, 7 * 11 * 3);
  }
}

TEST(CorrectReading, ToolfaceIndependentTableRestoresTruthAtEveryToolface) {
  const Form form = [](double theta_rad, double) { return 1.5 - 0.9 * std::log(theta_rad); };
  const CalibrationTable t = closed_form_table(form);
  for (const auto m : kMethods) {
    const Corrector c = corrector(t, m);
    for (double inc : {0.3, 2.5, 11.0})
      for (double tf = 0.5; tf < 360.0; tf += 17.0) {
        const Reading r = reading(inc, tf, 200.0, form);
        expect_restores_truth(
            c.correct_reading(r.G, r.B), r, bits({CorrectionFlag::corrected}),
            std::string(method_name(m)) + " inc " + std::to_string(inc) + " tf " + std::to_string(tf));
      }
  }
}

// Each rule below the lowest row on a form it is exact for.
TEST(CorrectReading, BelowTheLowestRowEachRuleRestoresTruthOnItsExactForm) {
  struct Case {
    Extrapolation rule;
    Form form;
    bool theta_jitter;
  };
  const Case cases[] = {
      {Extrapolation::linear_log, [](double th, double) { return 1.5 - 0.9 * std::log(th); }, true},
      // a + c / sin(theta) is linear along a row only when the row's theta is constant.
      {Extrapolation::inverse_sine, [](double th, double) { return 0.3 - 0.02 / std::sin(th); }, false},
      {Extrapolation::hold, [](double, double ph) { return -1.0 + 0.5 * ph; }, true},
  };
  for (const auto& k : cases) {
    const CalibrationTable t = closed_form_table(k.form, k.theta_jitter);
    for (const auto m : kMethods) {
      const Corrector c = corrector(t, m, k.rule);
      for (double inc : {0.05, 0.12, 0.2})
        for (double tf = 130.0; tf <= 230.0; tf += 20.0) {
          const Reading r = reading(inc, tf, 75.0, k.form);
          expect_restores_truth(c.correct_reading(r.G, r.B), r, bits({CorrectionFlag::extrapolated}),
                                std::string(method_name(m)) + " " + extrapolation_name(k.rule) + " inc " +
                                    std::to_string(inc) + " tf " + std::to_string(tf));
        }
    }
  }
}

TEST(CorrectReading, AboveTheReferenceRowToolfaceAndAzimuthPassThroughUnchanged) {
  const CalibrationTable t = closed_form_table(linear_form);
  for (const auto m : kMethods) {
    const Corrector c = corrector(t, m);
    for (double inc : {17.0, 30.0, 89.0, 120.0}) {
      const Reading r = reading(inc, 150.0, 40.0, [](double, double) { return 0.0; });
      const auto got = c.correct_reading(r.G, r.B);
      ASSERT_TRUE(got);
      EXPECT_EQ(got->flags, bits({CorrectionFlag::passed_through})) << correction_flag_words(got->flags);
      EXPECT_EQ(got->dphi_deg, 0.0);
      EXPECT_EQ(*got->tf_corr_rad, *got->angles.tf_rad);
      EXPECT_EQ(*got->azi_corr_rad, *got->angles.azi_rad);
      EXPECT_LT(angle_diff_deg(rad_to_deg(*got->azi_corr_rad), 40.0), kTolDeg) << inc;
    }
  }
}

TEST(CorrectReading, UserBoundPassesThroughAboveItAndCorrectsBelowIt) {
  const CalibrationTable t = closed_form_table(linear_form);
  const Corrector c = corrector(t, InterpolationMethod::triangulation, Extrapolation::inverse_sine, 3.0);
  const Reading above = reading(4.0, 170.0, 300.0, linear_form);  // inside the table, above the bound
  const auto a = c.correct_reading(above.G, above.B);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->flags, bits({CorrectionFlag::passed_through}));
  EXPECT_EQ(a->dphi_deg, 0.0);
  EXPECT_EQ(*a->tf_corr_rad, *a->angles.tf_rad);
  EXPECT_EQ(*a->azi_corr_rad, *a->angles.azi_rad);
  const Reading below = reading(2.0, 170.0, 300.0, linear_form);
  expect_restores_truth(c.correct_reading(below.G, below.B), below, bits({CorrectionFlag::corrected}), "2 deg");
}

TEST(CorrectReading, DeadZoneAndBelowMinFollowTheTablesLimits) {
  CalibrationTable t = closed_form_table(linear_form);
  const Corrector none = corrector(t, InterpolationMethod::spline);
  MethodLimits lim;
  lim.inc_lim_deg = 0.5;
  lim.inc_min_deg = 1.0;
  t.limits = lim;
  const Corrector both = corrector(t, InterpolationMethod::spline);
  t.limits->inc_min_deg.reset();  // eq. (9) gave no crossing
  const Corrector lim_only = corrector(t, InterpolationMethod::spline);
  using F = CorrectionFlag;
  struct Case {
    double inc_deg;
    unsigned none, both, lim_only;
  };
  const Case cases[] = {
      {0.2, bits({F::extrapolated}), bits({F::extrapolated, F::dead_zone, F::below_min}),
       bits({F::extrapolated, F::dead_zone})},
      {0.3, bits({F::corrected}), bits({F::corrected, F::dead_zone, F::below_min}), bits({F::corrected, F::dead_zone})},
      {0.7, bits({F::corrected}), bits({F::corrected, F::below_min}), bits({F::corrected})},
      {2.0, bits({F::corrected}), bits({F::corrected}), bits({F::corrected})},
      {20.0, bits({F::passed_through}), bits({F::passed_through}), bits({F::passed_through})},
  };
  for (const auto& k : cases) {
    const Reading r = reading(k.inc_deg, 190.0, 120.0, linear_form);
    EXPECT_EQ(none.correct_reading(r.G, r.B)->flags, k.none) << k.inc_deg;
    EXPECT_EQ(both.correct_reading(r.G, r.B)->flags, k.both) << k.inc_deg;
    EXPECT_EQ(lim_only.correct_reading(r.G, r.B)->flags, k.lim_only) << k.inc_deg;
  }
}

TEST(CorrectReading, VerticalReadingIsFlaggedVerticalOnlyWithNothingCorrected) {
  CalibrationTable t = closed_form_table(linear_form);
  MethodLimits lim;
  lim.inc_lim_deg = 0.5;  // a vertical reading lies in the dead zone, but has nothing to flag there
  lim.inc_min_deg = 1.0;
  t.limits = lim;
  const Corrector c = corrector(t, InterpolationMethod::spline);
  for (const double gz : {9.81, -9.81}) {  // down-hole and up-hole
    const auto got = c.correct_reading({0, 0, gz}, Vec3<double>{0.3, 0.1, 0.8});
    ASSERT_TRUE(got);
    EXPECT_EQ(got->flags, bits({CorrectionFlag::vertical})) << correction_flag_words(got->flags);
    EXPECT_NEAR(rad_to_deg(got->angles.inc_rad), gz > 0 ? 0.0 : 180.0, 1e-12);
    EXPECT_FALSE(got->angles.tf_rad);
    EXPECT_FALSE(got->angles.azi_rad);
    EXPECT_FALSE(got->tf_corr_rad);
    EXPECT_FALSE(got->azi_corr_rad);
    EXPECT_EQ(got->dphi_deg, 0.0);
    EXPECT_NEAR(got->angles.g_total, 9.81, 1e-12);
    ASSERT_TRUE(got->angles.b_total);  // the field is still measured
    EXPECT_NEAR(*got->angles.b_total, std::sqrt(0.74), 1e-12);
    EXPECT_TRUE(got->angles.dip_rad);
  }
  const auto no_b = c.correct_reading({0, 0, 1}, std::nullopt);
  ASSERT_TRUE(no_b);
  EXPECT_EQ(no_b->flags, bits({CorrectionFlag::vertical, CorrectionFlag::no_magnetic}));
}

TEST(CorrectReading, MissingZeroOrNonFiniteMagnetometerCorrectsToolfaceWithoutAzimuth) {
  const CalibrationTable t = closed_form_table(linear_form);
  const Corrector c = corrector(t, InterpolationMethod::triangulation);
  const Reading r = reading(1.3, 160.0, 45.0, linear_form);
  const std::optional<Vec3<double>> fields[] = {std::nullopt, Vec3<double>{0, 0, 0}, Vec3<double>{kNaN, 1, 1},
                                                Vec3<double>{1, kInf, 1}};
  for (const auto& B : fields) {
    const auto got = c.correct_reading(r.G, B);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->flags, bits({CorrectionFlag::corrected, CorrectionFlag::no_magnetic}))
        << correction_flag_words(got->flags);
    ASSERT_TRUE(got->tf_corr_rad);
    EXPECT_LT(angle_diff_deg(rad_to_deg(*got->tf_corr_rad), r.truth.tf_deg), kTolDeg);
    EXPECT_FALSE(got->azi_corr_rad);
    EXPECT_FALSE(got->angles.azi_rad);
    EXPECT_FALSE(got->angles.b_total);
    EXPECT_FALSE(got->angles.dip_rad);
  }
}

TEST(CorrectReading, GravityOfZeroLengthOrNotFiniteGivesNoReadingAndDoesNotThrow) {
  const CalibrationTable t = closed_form_table(linear_form);
  const Corrector c = corrector(t, InterpolationMethod::spline);
  for (const Vec3<double>& G :
       {Vec3<double>{0, 0, 0}, Vec3<double>{kNaN, 0, 1}, Vec3<double>{0, kInf, 1}, Vec3<double>{0, 0, -kInf}}) {
    EXPECT_NO_THROW({
      EXPECT_FALSE(c.correct_reading(G, Vec3<double>{0.3, 0.1, 0.8}).has_value());
      EXPECT_FALSE(c.correct_reading(G, std::nullopt).has_value());
    });
  }
}

TEST(CorrectReading, ScaleOfTheReadingsDoesNotMatter) {
  const CalibrationTable t = closed_form_table(linear_form);
  const Corrector c = corrector(t, InterpolationMethod::triangulation);
  const Reading r = reading(0.9, 200.0, 260.0, linear_form);
  const auto unit = c.correct_reading(r.G, r.B);
  for (const double k : {1e-3, 7.0, 1e4}) {
    const Vec3<double> G{k * r.G.x, k * r.G.y, k * r.G.z}, B{r.B.x / k, r.B.y / k, r.B.z / k};
    const auto got = c.correct_reading(G, B);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->flags, unit->flags);
    EXPECT_NEAR(got->angles.g_total, 9.81 * k, 1e-9 * k);
    EXPECT_NEAR(*got->angles.b_total, 50000.0 / k, 1e-6 / k);
    EXPECT_LT(angle_diff_deg(rad_to_deg(*got->tf_corr_rad), r.truth.tf_deg), kTolDeg);
    EXPECT_LT(angle_diff_deg(rad_to_deg(*got->azi_corr_rad), r.truth.azi_deg), kTolDeg);
  }
}

// --- Errors name the quantity, not a flag; the command line adds its flag. ---

TEST(CorrectionParameters, UnknownMethodOrRuleIsAParameterErrorNamingTheField) {
  try {
    (void)parse_method("cubic");
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "method");
    EXPECT_EQ(std::string(e.what()),
              "the interpolation method must be spline, triangulation, linear or model, got 'cubic'");
  }
  try {
    (void)parse_extrapolation("quadratic");
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "below");
    EXPECT_NE(std::string(e.what()).find("got 'quadratic'"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_method("triangulation"), InterpolationMethod::triangulation);
  EXPECT_EQ(parse_extrapolation("linear_log"), Extrapolation::linear_log);
}

TEST(CorrectionParameters, NonPositiveOrNonFiniteUpperBoundIsAParameterError) {
  const CalibrationTable t = closed_form_table(linear_form);
  for (const double bad : {0.0, -1.0, kNaN, kInf}) {
    try {
      (void)corrector(t, InterpolationMethod::spline, Extrapolation::hold, bad);
      FAIL() << bad;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.parameter(), "max_inc_deg");
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
  }
}

TEST(CorrectionParameters, CommandLineNamesTheFlagOfEachParameter) {
  const test::TempDir dir;
  const std::string table = dir.write("table.json", table_to_json(closed_form_table(linear_form)));
  const std::string in = "gx,gy,gz\n0.01,0.02,1\n";
  const auto m = test::run_plumb({"correct", table, "-", "--method", "cubic"}, in);
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_EQ(m.err,
            "plumb: usage: --method: the interpolation method must be spline, triangulation, linear or model, got "
            "'cubic'\n");
  const auto e = test::run_plumb({"evaluate", table, "-", "--extrapolate", "quadratic"}, in);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_EQ(e.err.rfind("plumb: usage: --extrapolate: ", 0), 0u) << e.err;
  const auto x = test::run_plumb({"correct", table, "-", "--max-inc", "0"}, in);
  EXPECT_EQ(x.exit_code, 2);
  EXPECT_EQ(x.err.rfind("plumb: usage: --max-inc: the upper bound of the correction must be a positive inclination", 0),
            0u)
      << x.err;
}

// --- Stand rows made in memory, averaged into positions. ---

StandRow stand_row(const std::string& station, int tilt, int roll, Vec3<double> g) {
  StandRow r;
  r.station = station;
  r.tilt = tilt;
  r.roll = roll;
  r.reading.g = g;
  return r;
}

TEST(StandPositionsOfRows, EachStationIsTheMeanOfItsRowsInOrderOfFirstAppearance) {
  const std::vector<StandRow> rows{stand_row("B", 1, 0, {1, 2, 3}), stand_row("A", 0, 4, {0, 0, 8}),
                                   stand_row("B", 1, 0, {3, 2, 1}), stand_row("A", 0, 4, {0, 2, 4}),
                                   stand_row("A", 0, 4, {0, 1, 0})};
  const auto p = stand_positions(rows, "rows");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].station, "B");
  EXPECT_EQ(p[0].tilt, 1);
  EXPECT_EQ(p[0].roll, 0);
  EXPECT_EQ(p[0].samples, 2u);
  EXPECT_EQ(p[0].line, 1u);
  EXPECT_EQ(p[0].g_mean.x, 2.0);
  EXPECT_EQ(p[0].g_mean.y, 2.0);
  EXPECT_EQ(p[0].g_mean.z, 2.0);
  EXPECT_EQ(p[1].station, "A");
  EXPECT_EQ(p[1].roll, 4);
  EXPECT_EQ(p[1].samples, 3u);
  EXPECT_EQ(p[1].line, 2u);
  EXPECT_EQ(p[1].g_mean.x, 0.0);
  EXPECT_EQ(p[1].g_mean.y, 1.0);
  EXPECT_EQ(p[1].g_mean.z, 4.0);
}

TEST(StandPositionsOfRows, StationWhoseRowsDisagreeOnThePositionIsADataError) {
  const std::vector<StandRow> rows{stand_row("T0R1", 0, 1, {0, 1, 9}), stand_row("T0R1", 0, 2, {0, 1, 9})};
  try {
    (void)stand_positions(rows, "virtual stand");
    FAIL() << "no throw";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "virtual stand");
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(e.message().find("station 'T0R1'"), std::string::npos) << e.message();
  }
}

TEST(StandPositionsOfRows, SimulatedStandGivesTheStandPattern) {
  StandPlan plan;
  plan.samples_per_position = 3;
  plan.frame_samples = 2;
  const auto rows = simulate_stand(default_sensor(), plan, 5);
  const auto p = stand_positions(rows, "virtual stand");
  ASSERT_EQ(p.size(), plan.incs_deg.size() * std::size_t(plan.n_rolls));
  for (const auto& s : p) EXPECT_EQ(s.samples, 3u);
  const CalibrationTable t = build_table(p, TableOptions{}, "virtual stand");
  EXPECT_EQ(t.rows.size(), plan.incs_deg.size());
  EXPECT_NEAR(t.reference_inc_deg, 16.0, 0.1);
}

}  // namespace
}  // namespace plumb
