// The leave-out cross-validation of every correction method and the default
// method it records (plumb/core/cross_validation.hpp): its numbers against closed
// forms of the linear interpolation, the model alone against tables that the
// simulator's forward model makes, with and without an error the model lacks,
// the table file's default_method, and correct / evaluate using it.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

constexpr double kPi = std::numbers::pi;
double rad(double deg) { return deg * kPi / 180.0; }

// A table on the paper's exact grid (inclinations paper::stand_incs_deg,
// rolls every 30 deg from 0, the same toolface in every row) with
// dphi = value(row, toolface).
template <class F>
CalibrationTable grid_table(F value) {
  CalibrationTable t;
  t.source_file = "grid";
  const std::size_t n_rows = paper::stand_incs_deg.size();
  t.reference_tilt = static_cast<long long>(n_rows - 1);
  t.reference_inc_deg = paper::stand_incs_deg.back();
  for (std::size_t i = 0; i < n_rows; ++i) {
    TableRow row;
    row.tilt = static_cast<long long>(i);
    row.inc_deg = paper::stand_incs_deg[i];
    for (int j = 0; j < 12; ++j) {
      TableNode n;
      n.roll = j;
      n.station = "T" + std::to_string(i) + "R" + std::to_string(j);
      n.inc_deg = row.inc_deg;
      n.tf_deg = 30.0 * j;
      n.dphi_deg = i + 1 == n_rows ? 0.0 : value(i, n.tf_deg);
      n.samples = 1;
      row.p_max_deg = std::max(row.p_max_deg, std::abs(n.dphi_deg));
      row.nodes.push_back(n);
    }
    t.rows.push_back(row);
  }
  return t;
}

double u_of(std::size_t i) { return std::log(rad(paper::stand_incs_deg[i])); }

// Row out, linear in u = ln(theta) across rows: for dphi = A (u - u_ref)^2 the
// chord through rows i-1 and i+1 misses row i by A (u_i - u_{i-1}) (u_{i+1} - u_i).
TEST(CrossValidation, LinearRowOutIsTheChordErrorOfAQuadraticInLogTheta) {
  const std::size_t ref = paper::stand_incs_deg.size() - 1;
  constexpr double a = 0.3;
  const auto table = grid_table([&](std::size_t i, double) { return a * std::pow(u_of(i) - u_of(ref), 2); });
  const auto cv = cross_validate(table, InterpolationMethod::linear, Extrapolation::hold);
  ASSERT_TRUE(cv);
  double ss = 0, max_abs = 0;
  for (std::size_t i = 1; i < ref; ++i) {
    const double e = a * (u_of(i) - u_of(i - 1)) * (u_of(i + 1) - u_of(i));
    ss += 12 * e * e;
    max_abs = std::max(max_abs, e);
  }
  EXPECT_EQ(cv->row_out.n, 12u * (ref - 1));
  EXPECT_NEAR(cv->row_out.rms_deg, std::sqrt(ss / (12.0 * (ref - 1))), 1e-12);
  EXPECT_NEAR(cv->row_out.max_abs_deg, max_abs, 1e-12);
  // Constant along each row: leaving a roll out costs nothing.
  EXPECT_EQ(cv->roll_out.n, 12u * ref);
  EXPECT_NEAR(cv->roll_out.rms_deg, 0.0, 1e-12);
}

// Roll out, linear in toolface along each row: for dphi = g_i cos(phi) the
// mean of the neighbours 30 deg either side is g_i cos(phi) cos(30 deg); with
// g linear in u leaving a row out costs nothing. The score weighs each error
// by sin(theta_i), over both schemes' predictions.
TEST(CrossValidation, LinearRollOutIsTheChordErrorOfACosineAndTheScoreWeighsBySine) {
  const std::size_t ref = paper::stand_incs_deg.size() - 1;
  const auto g = [&](std::size_t i) { return 2.0 * (u_of(ref) - u_of(i)); };
  const auto table = grid_table([&](std::size_t i, double tf_deg) { return g(i) * std::cos(rad(tf_deg)); });
  const auto cv = cross_validate(table, InterpolationMethod::linear, Extrapolation::hold);
  ASSERT_TRUE(cv);
  const double loss = 1.0 - std::cos(rad(30.0));
  double g2 = 0, g2s2 = 0;
  for (std::size_t i = 0; i < ref; ++i) {
    g2 += g(i) * g(i) / ref;
    g2s2 += std::pow(g(i) * std::sin(rad(paper::stand_incs_deg[i])), 2) / ref;
  }
  // mean of cos^2(30 j) over j = 0..11 is exactly 1/2
  EXPECT_NEAR(cv->roll_out.rms_deg, loss * std::sqrt(g2 / 2), 1e-12);
  EXPECT_NEAR(cv->roll_out.max_abs_deg, loss * g(0), 1e-12);
  EXPECT_NEAR(cv->roll_out.rms_scaled_deg, loss * std::sqrt(g2s2 / 2), 1e-12);
  EXPECT_NEAR(cv->row_out.rms_deg, 0.0, 1e-12);
  const double n_roll = 12.0 * ref, n_row = 12.0 * (ref - 1);
  EXPECT_NEAR(cv->score_deg(), cv->roll_out.rms_scaled_deg * std::sqrt(n_roll / (n_roll + n_row)), 1e-12);
}

// A noise-free sensor whose only errors are the ones the model has (transverse
// bias, axial tilt of the x, y axes), plus an optional transverse quadratic
// nonlinearity (which it has not), on a stand without roll jitter: the
// simulator's forward model, not the model's code, makes the table.
CalibrationTable simulated_table(double nonlinearity) {
  SensorModel s = ideal_sensor();
  s.accelerometer.bias = {3.0e-4, -3.25e-4, 0.0};
  s.accelerometer.misalignment[0][2] = 1.0e-4;
  s.accelerometer.misalignment[1][2] = -0.75e-4;
  s.accelerometer.nonlinearity = {nonlinearity, nonlinearity, 0.0};
  StandPlan plan;
  plan.samples_per_position = 1;
  plan.frame_samples = 1;
  plan.roll_jitter_deg = 0.0;
  const auto rows = simulate_stand(s, plan, 7);
  CalibrationTable t = build_table(stand_positions(rows, "stand"), TableOptions{}, "stand");
  t.model = fit_residual_model(t);
  return t;
}

TEST(CrossValidation, ModelAlonePredictsATableOfItsOwnPhysicsExactlyAndBecomesTheDefault) {
  const auto table = simulated_table(0.0);
  const auto cmp = compare_methods(table, Extrapolation::inverse_sine);
  ASSERT_TRUE(cmp.model_only) << cmp.model_note;
  EXPECT_LT(cmp.model_only->roll_out.max_abs_deg, 1e-6);
  EXPECT_LT(cmp.model_only->row_out.max_abs_deg, 1e-6);
  ASSERT_EQ(cmp.methods.size(), methods.size());
  for (const auto& [m, cv] : cmp.methods) {
    SCOPED_TRACE(method_name(m));
    if (m == InterpolationMethod::model)
      EXPECT_LT(cv.score_deg(), 1e-6);  // the residual is zero: the model method is the model
    else
      EXPECT_GT(cv.score_deg(), 1e-4);  // interpolating 1 / sin(theta) at twice the spacing
  }
  EXPECT_EQ(cmp.default_method.method, "model");
  EXPECT_NE(cmp.default_method.reason.find("describes the table"), std::string::npos) << cmp.default_method.reason;
  ASSERT_EQ(cmp.default_method.scores.size(), methods.size() + 1);
  EXPECT_EQ(cmp.default_method.scores.back().method, "model_only");
}

TEST(CrossValidation, AnErrorTheModelLacksMakesTheDefaultFallBackToTheBestInterpolator) {
  const auto table = simulated_table(0.05);
  const auto cmp = compare_methods(table, Extrapolation::inverse_sine);
  ASSERT_TRUE(cmp.model_only) << cmp.model_note;
  double best = INFINITY;
  std::string best_name;
  for (const auto& [m, cv] : cmp.methods)
    if (m != InterpolationMethod::model && cv.score_deg() < best) {
      best = cv.score_deg();
      best_name = method_name(m);
    }
  EXPECT_GT(cmp.model_only->score_deg(), model_adequacy_ratio * best);
  EXPECT_EQ(cmp.default_method.method, best_name);
  EXPECT_NE(cmp.default_method.reason.find("lacks a term"), std::string::npos) << cmp.default_method.reason;
}

TEST(CrossValidation, ATableTooSmallToLeaveAnythingOutDefaultsToTheSplineAndSaysWhy) {
  CalibrationTable t = simulated_table(0.0);
  t.rows.erase(t.rows.begin() + 1, t.rows.end() - 1);  // the lowest and the reference row
  for (auto& r : t.rows) r.nodes.resize(3);
  t.model.reset();
  const auto cmp = compare_methods(t, Extrapolation::inverse_sine);
  EXPECT_EQ(cmp.default_method.method, "spline");
  EXPECT_NE(cmp.default_method.reason.find("too small"), std::string::npos) << cmp.default_method.reason;
}

TEST(CrossValidation, TheDefaultMethodRoundTripsThroughTheTableFileAndItsErrorsNameTheField) {
  CalibrationTable t = simulated_table(0.0);
  t.default_method = compare_methods(t, Extrapolation::inverse_sine).default_method;
  const std::string text = table_to_json(t);
  EXPECT_EQ(table_from_json(text, "t.json"), t);
  EXPECT_EQ(recorded_default_method(t), InterpolationMethod::model);
  t.default_method.reset();
  EXPECT_EQ(recorded_default_method(t), InterpolationMethod::spline);

  auto refused = [&](const std::string& pointer, const nlohmann::json& value, const std::string& field) {
    auto j = nlohmann::json::parse(text);
    j[nlohmann::json::json_pointer(pointer)] = value;
    try {
      table_from_json(j.dump(), "t.json");
      ADD_FAILURE() << pointer << " = " << value << " was accepted";
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
    }
  };
  refused("/default_method/method", "cubic", "default_method.method");
  refused("/default_method/method", "model_only", "default_method.method");
  refused("/default_method/scores/0/method", "cubic", "default_method.scores[0].method");
  refused("/default_method/scores/1/score_deg", -1.0, "default_method.scores[1].score_deg");
  refused("/default_method/reason", 3, "default_method.reason");
  auto j = nlohmann::json::parse(text);
  j["default_method"].erase("scores");
  EXPECT_THROW(table_from_json(j.dump(), "t.json"), DataError);
}

TEST(CrossValidation, CorrectAndEvaluateUseTheRecordedDefaultUnlessTold) {
  test::TempDir dir;
  CalibrationTable t = simulated_table(0.0);
  t.default_method = DefaultMethod{"linear", "set by the test", {}};
  write_table_file(dir.file("table.json"), t);
  t.default_method.reset();
  write_table_file(dir.file("plain.json"), t);
  const std::string reading = "gx,gy,gz\n0.05,0.03,9.8\n";
  auto method_line = [&](const std::vector<std::string>& args) {
    const auto r = test::run_plumb(args, reading);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out.find(", method " + args.back() + ",") != std::string::npos;
  };
  const auto correct = [&](const std::string& table) { return test::run_plumb({"correct", table, "-"}, reading); };
  EXPECT_NE(correct(dir.file("table.json")).out.find(", method linear,"), std::string::npos);
  EXPECT_NE(correct(dir.file("plain.json")).out.find(", method spline,"), std::string::npos);
  EXPECT_TRUE(method_line({"correct", dir.file("table.json"), "-", "--method", "triangulation"}));

  ASSERT_EQ(test::run_plumb({"simulate", "check", "--ideal", "--seed", "3", "-o", dir.file("check.csv")}).exit_code, 0);
  const auto ev = [&](const std::string& table) {
    const auto r = test::run_plumb({"evaluate", table, dir.file("check.csv"), "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out)["method"].get<std::string>();
  };
  EXPECT_EQ(ev(dir.file("table.json")), "linear");
  EXPECT_EQ(ev(dir.file("plain.json")), "spline");
}

}  // namespace
}  // namespace plumb
