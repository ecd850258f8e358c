// The residual-error model (plumb/core/residual_model.hpp, docs/model.md) against
// independent truth: the simulator's forward model (rotation matrices and the
// sensor's error terms, src/sim/simulate.cpp) and the sensor's known errors.
//
// Truth of the parameters, derived from the simulator's accelerometer
// a = (I + diag s)(I + M) u + b (normalized units) with u the true unit
// gravity: near vertical its transverse part is (1 + s_xy) u_xy + delta(u_z),
// delta(u_z) = b_xy + (1 + s_xy) M_xy,z u_z, and its z part
// a_z ~ (1 + s_z) u_z + b_z. The model recovers u from the normalized reading
// assuming a_z = u_z, so it measures delta in units of the vertical reading's
// a_z,v = 1 + s_z + b_z:  b = b_xy / a_z,v,  mu = (1 + s_xy) M_xy,z / a_z,v,
// d0 = b + mu = the vertical reading's (x_v / z_v, y_v / z_v) (checked
// against VirtualSensor::expected at inclination 0, not by this formula).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/core/residual_model.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/sim/simulate.hpp>

namespace plumb {
namespace {

struct Truth {
  std::array<double, 4> p;  // d0_x, d0_y, mu_x, mu_y
};

Truth truth_of(const SensorModel& s) {
  const TriadModel& a = s.accelerometer;
  const double azv = 1.0 + a.scale[2] + a.bias[2];
  const double mux = (1.0 + a.scale[0]) * a.misalignment[0][2] / azv;
  const double muy = (1.0 + a.scale[1]) * a.misalignment[1][2] / azv;
  // d0 from the forward model: the expected reading of a vertical tool.
  const VirtualSensor v(s, 1);
  const RawSample r = v.expected({0.0, 0.0, 0.0});
  return {{r.g.x / r.g.z, r.g.y / r.g.z, mux, muy}};
}

CalibrationTable stand_table(const SensorModel& s, const StandPlan& plan, std::uint64_t seed) {
  const auto rows = simulate_stand(s, plan, seed);
  return build_table(stand_positions(rows, "memory"), TableOptions{}, "memory");
}

SensorModel ideal_with(double bx, double by, double mxz, double myz) {
  SensorModel s = ideal_sensor();
  s.accelerometer.bias = {bx, by, 0.0};
  s.accelerometer.misalignment[0][2] = mxz;
  s.accelerometer.misalignment[1][2] = myz;
  return s;
}

// The model's true toolface of noise-free readings of a tool with only b and
// mu is the forward model's toolface.
TEST(ResidualModelForward, TrueToolfaceOfNoiseFreeReadingsIsExact) {
  const SensorModel s = ideal_with(6e-4, -4.5e-4, 3e-4, -2e-4);
  ResidualModel m;
  const Truth t = truth_of(s);
  m.d0 = {t.p[0], t.p[1]};
  m.mu = {t.p[2], t.p[3]};
  const VirtualSensor v(s, 1);
  double worst = 0;
  for (double inc : {0.25, 0.35, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0})
    for (double tf = 0; tf < 360; tf += 7.5) {
      const RawSample r = v.expected({inc, tf, 30.0});
      const auto g = normalized(r.g);
      ASSERT_TRUE(g);
      const auto phi = m.true_toolface_rad(*g);
      ASSERT_TRUE(phi);
      worst = std::max(worst, std::abs(wrap_180(rad_to_deg(*phi) - tf)));
      // and the raw toolface is off by degrees at the bottom: the test has teeth
    }
  EXPECT_LT(worst, 1e-6) << "worst model toolface error " << worst << " deg";
  const RawSample low = v.expected({0.25, 0.0, 0.0});
  EXPECT_GT(std::abs(wrap_180(rad_to_deg(*toolface_rad(*normalized(low.g))))), 5.0);
}

CalibrationTable noise_free_table(const SensorModel& s) {
  StandPlan plan;
  plan.samples_per_position = 1;
  plan.frame_samples = 1;
  plan.roll_jitter_deg = 0.0;
  return stand_table(s, plan, 3);
}

// What the table cannot see: scale errors and x-y non-orthogonality give a
// toolface error that does not vary with inclination (it cancels in dphi),
// to first order e(phi) = (M_xy - M_yx) / 2 + (s_x - s_y) / 2 sin 2 phi +
// (M_xy + M_yx) / 2 cos 2 phi. Held to the forward model at two inclinations;
// the default sensor's numbers are printed for docs/model.md.
TEST(ResidualModelForward, ScaleAndNonOrthogonalityErrorDoesNotVaryWithInclination) {
  const SensorModel d = default_sensor();
  SensorModel s = ideal_sensor();
  s.accelerometer.scale = d.accelerometer.scale;
  s.accelerometer.misalignment = d.accelerometer.misalignment;
  s.accelerometer.misalignment[0][2] = s.accelerometer.misalignment[1][2] = 0.0;  // the tilt is in the model
  const auto& a = s.accelerometer;
  const double c0 = (a.misalignment[0][1] - a.misalignment[1][0]) / 2, s2 = (a.scale[0] - a.scale[1]) / 2,
               c2 = (a.misalignment[0][1] + a.misalignment[1][0]) / 2;
  const VirtualSensor v(s, 1);
  double sum2 = 0, sum_abs = 0, worst = 0;
  int n = 0;
  for (double tf = 0; tf < 360; tf += 1.0) {
    double e_at[2];
    int k = 0;
    for (double inc : {0.5, 8.0}) {
      const auto g = normalized(v.expected({inc, tf, 0.0}).g);
      e_at[k++] = wrap_180(rad_to_deg(*toolface_rad(*g)) - tf);
    }
    EXPECT_NEAR(e_at[0], e_at[1], 1e-6) << tf;
    const double phi = deg_to_rad(tf);
    EXPECT_NEAR(e_at[0], rad_to_deg(c0 + s2 * std::sin(2 * phi) + c2 * std::cos(2 * phi)), 1e-5) << tf;
    sum2 += e_at[0] * e_at[0];
    sum_abs += std::abs(e_at[0]);
    worst = std::max(worst, std::abs(e_at[0]));
    ++n;
  }
  std::printf("default sensor, scale and non-orthogonality: toolface error rms %.4f, mean |.| %.4f, max %.4f deg\n",
              std::sqrt(sum2 / n), sum_abs / n, worst);
}

// Fitting a noise-free stand of such a tool recovers the parameters, and the
// model's correction of noise-free readings is the forward model's toolface,
// inside the table, below its lowest row and above its reference row.
TEST(ResidualModelFit, NoiseFreeStandRecoversParametersAndCorrectsExactly) {
  const SensorModel s = ideal_with(6e-4, -4.5e-4, 3e-4, -2e-4);
  const CalibrationTable table = noise_free_table(s);
  std::string why;
  ModelFitOptions o;
  o.tilt = TiltTerm::always;
  const auto m = fit_residual_model(table, o, &why);
  ASSERT_TRUE(m) << why;
  const Truth t = truth_of(s);
  EXPECT_NEAR(m->d0[0], t.p[0], 1e-10);
  EXPECT_NEAR(m->d0[1], t.p[1], 1e-10);
  EXPECT_NEAR(m->mu[0], t.p[2], 1e-9);
  EXPECT_NEAR(m->mu[1], t.p[3], 1e-9);
  for (const auto& r : m->rows) {
    EXPECT_LT(r.fit_rms_deg, 1e-7) << "row at " << r.inc_deg;
    EXPECT_LT(r.residual_rms_deg, 1e-7) << "row at " << r.inc_deg;  // (a gate may open on rounding: harmless)
  }
  // The automatic tilt keeps a tilt this clear.
  const auto a = fit_residual_model(table);
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->tilt_fitted);

  CalibrationTable with_model = table;
  with_model.model = *m;
  const Corrector c(with_model, CorrectorOptions{InterpolationMethod::model, Extrapolation::inverse_sine, {}}, "mem");
  const VirtualSensor v(s, 1);
  double worst = 0;
  for (double inc : {0.12, 0.2, 0.3, 0.7, 1.5, 3.0, 7.0, 12.0, 20.0})
    for (double tf = 5; tf < 360; tf += 20) {
      const RawSample r = v.expected({inc, tf, 60.0});
      const auto cr = c.correct_reading(r.g, r.b);
      ASSERT_TRUE(cr && cr->tf_corr_rad);
      const unsigned expect = inc < table.rows.front().nodes.front().inc_deg - 0.05
                                  ? unsigned(CorrectionFlag::extrapolated)
                                  : unsigned(CorrectionFlag::corrected);
      if (inc < 0.2 || inc > 0.3) EXPECT_EQ(cr->flags & 3u, expect) << inc;
      worst = std::max(worst, std::abs(wrap_180(rad_to_deg(*cr->tf_corr_rad) - tf)));
      const auto sd = c.correction_sd_deg(cr->angles.inc_rad, *cr->angles.tf_rad);
      ASSERT_TRUE(sd);
      EXPECT_LT(*sd, 1e-6);  // noise-free fit: no uncertainty
    }
  EXPECT_LT(worst, 1e-6) << "worst corrected toolface error " << worst << " deg";
}

// The table's residual after the model holds what the model lacks: a
// toolface error the physics of delta(z) has no term for (harmonic k in
// toolface, fading towards the reference row), and the gate keeps it.
void check_residual_of_missing_term(int k) {
  const SensorModel s = ideal_with(6e-4, -4.5e-4, 0.0, 0.0);
  CalibrationTable table = noise_free_table(s);
  const double ref = table.reference_inc_deg;
  auto added = [&](const TableNode& n) { return 0.3 * std::cos(k * deg_to_rad(n.tf_deg)) * (1 - n.inc_deg / ref); };
  for (std::size_t i = 0; i + 1 < table.rows.size(); ++i)
    for (auto& n : table.rows[i].nodes) n.dphi_deg += added(n);
  std::string why;
  const auto m = fit_residual_model(table, {}, &why);
  ASSERT_TRUE(m) << why;
  const auto r = table_residuals(table, *m);
  ASSERT_EQ(r.size(), table.rows.size());
  for (double v : r.back()) EXPECT_EQ(v, 0.0);  // the reference row
  for (std::size_t i = 0; i + 1 < table.rows.size(); ++i) {
    const auto& row = table.rows[i];
    double rms = 0;
    for (std::size_t j = 0; j < row.nodes.size(); ++j) rms += std::pow(r[i][j] - added(row.nodes[j]), 2);
    // The fit absorbs a little of the added term into d0: the residual is the
    // added term to within a small share of its 0.3 deg.
    EXPECT_LT(std::sqrt(rms / double(row.nodes.size())), 0.03) << "harmonic " << k << ", row " << i;
    EXPECT_EQ(m->rows[i].gate, 1.0) << "harmonic " << k << ", row " << i;
  }
}

TEST(ResidualModelFit, ResidualIsWhatTheModelLacksSecondHarmonic) { check_residual_of_missing_term(2); }
TEST(ResidualModelFit, ResidualIsWhatTheModelLacksThirdHarmonic) { check_residual_of_missing_term(3); }

// On a stand of the default sensor (its errors all in the model or not
// varying with inclination) the residual is noise and no row's gate opens.
TEST(ResidualModelFit, GateStaysClosedOnNoise) {
  for (std::size_t frames : {std::size_t(100), std::size_t(1)})
    for (std::uint64_t seed : {1, 2, 3}) {
      StandPlan plan;
      plan.samples_per_position = frames;
      const auto m = fit_residual_model(stand_table(default_sensor(), plan, seed));
      ASSERT_TRUE(m);
      for (const auto& r : m->rows) EXPECT_EQ(r.gate, 0.0) << frames << " frames, seed " << seed << ", " << r.inc_deg;
    }
}

// ------------------------------------------------------------------ JSON

CalibrationTable one_frame_table(std::uint64_t seed) {
  StandPlan plan;
  plan.samples_per_position = 1;
  CalibrationTable t = stand_table(default_sensor(), plan, seed);
  t.model = fit_residual_model(t);
  t.limits = noise_limits(t, {1.274e-4, 1.223e-4, 1.211e-4}, {0, 0, 0}, 0.15);
  return t;
}

TEST(ResidualModelJson, RoundTripsWithTheTable) {
  const CalibrationTable t = one_frame_table(5);
  ASSERT_TRUE(t.model);
  ASSERT_TRUE(t.limits && t.limits->model);
  const std::string text = table_to_json(t);
  EXPECT_EQ(table_from_json(text, "t.json"), t);
  // A table without the model (and its limits) reads as before.
  CalibrationTable bare = t;
  bare.model.reset();
  bare.limits->model.reset();
  const std::string bare_text = table_to_json(bare);
  EXPECT_EQ(bare_text.find("\"model\""), std::string::npos);
  EXPECT_EQ(table_from_json(bare_text, "t.json"), bare);
}

// A bad or missing field of the model is a DataError naming the field.
TEST(ResidualModelJson, BadFieldIsNamed) {
  const CalibrationTable t = one_frame_table(6);
  const nlohmann::json doc = nlohmann::json::parse(table_to_json(t));
  auto expect_error = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
    nlohmann::json d = doc;
    edit(d);
    try {
      table_from_json(d.dump(), "t.json");
      ADD_FAILURE() << "accepted a table with a bad " << field;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("field '" + field + "'"), std::string::npos) << e.what();
    }
  };
  expect_error([](auto& d) { d["model"].erase("d0"); }, "model.d0");
  expect_error([](auto& d) { d["model"]["mu_rad"] = {1.0}; }, "model.mu_rad");
  // Not a residual error: half of |g| of offset, a tilt of 0.2 rad.
  expect_error([](auto& d) { d["model"]["d0"][0] = 0.5; }, "model.d0[0]");
  expect_error([](auto& d) { d["model"]["mu_rad"][1] = -0.2; }, "model.mu_rad[1]");
  expect_error([](auto& d) { d["model"]["rows"][1]["gate"] = 2.0; }, "model.rows[1].gate");
  expect_error([](auto& d) { d["model"]["rows"].erase(0); }, "model.rows");
  expect_error([](auto& d) { d["model"]["rows"][2]["tilt"] = 99; }, "model.rows[2].tilt");
  expect_error([](auto& d) { d["model"]["covariance"][1][0] = 1.0; }, "model.covariance[1][0]");
  expect_error([](auto& d) { d["model"]["covariance"][3][3] = -1.0; }, "model.covariance[3][3]");
  // Not a covariance: an sd above the largest term, |c_01| > sqrt(c_00 c_11).
  expect_error([](auto& d) { d["model"]["covariance"][0][0] = 0.0101; }, "model.covariance[0][0]");
  expect_error(
      [](auto& d) {
        d["model"]["covariance"][1][0] = 1e-3;
        d["model"]["covariance"][0][1] = 1e-3;
      },
      "model.covariance[1][0]");
  // A row's nodes in increasing roll, each once.
  expect_error([](auto& d) { d["rows"][0]["nodes"][1]["roll"] = d["rows"][0]["nodes"][0]["roll"]; },
               "rows[0].nodes[1].roll");
  expect_error([](auto& d) { d["model"]["weighting"] = "robust"; }, "model.weighting");
  expect_error([](auto& d) { d["model"]["dof"] = 0; }, "model.dof");
  expect_error([](auto& d) { d["model"]["condition"] = "big"; }, "model.condition");
  expect_error([](auto& d) { d["limits"]["model"].erase("residual_ratio_max"); }, "limits.model.residual_ratio_max");
  expect_error([](auto& d) { d["limits"]["model"]["inc_extrap_deg"] = "low"; }, "limits.model.inc_extrap_deg");
}

// ---------------------------------------------------------------- limits

// Against closed forms: a model with d0 = 0 and covariance diag(s^2, s^2)
// has toolface sd s / sin(theta) at every toolface; with a noise curve
// constant at C deg its extrapolation holds down to asin(s / C_rad).
TEST(ResidualModelLimits, ExtrapolationHoldsWhereUncertaintyReachesNoise) {
  const CalibrationTable table = noise_free_table(ideal_with(6e-4, -4.5e-4, 0.0, 0.0));
  ResidualModel m = *fit_residual_model(table);
  m.d0 = {0, 0};
  m.mu = {0, 0};
  m.covariance = {};
  const double s = 1e-5, c_deg = 0.5;
  m.covariance[0][0] = m.covariance[1][1] = s * s;
  EXPECT_NEAR(*m.toolface_sd_rad(node_reading(deg_to_rad(2.0), 1.0)), s / std::sin(deg_to_rad(2.0)), 1e-15);
  const ModelLimits l = model_limits(table, m, [&](double) { return c_deg; });
  ASSERT_TRUE(l.inc_extrap_deg) << l.note;
  EXPECT_NEAR(*l.inc_extrap_deg, rad_to_deg(std::asin(s / deg_to_rad(c_deg))), 1e-5);
}

// Eq. (9) from the model: with d0 alone the largest toolface error at theta is
// asin(|d0| / sin(theta)) (the angle between v and v - d0, |v| = sin(theta),
// largest when v - d0 is normal to d0). With sigma_phi = K / sin^2(theta) the
// crossing P_model = 4 sigma_phi is put at 1 deg.
TEST(ResidualModelLimits, ApplicabilityFromTheModelsLargestCorrection) {
  const CalibrationTable table = noise_free_table(ideal_with(6e-4, -4.5e-4, 0.0, 0.0));
  ResidualModel m = *fit_residual_model(table);
  m.d0 = {3e-4, -4e-4};
  m.mu = {0, 0};
  const double d = 5e-4, at = deg_to_rad(1.0);
  const double k = rad_to_deg(std::asin(d / std::sin(at))) * std::sin(at) * std::sin(at) / 4.0;
  const ModelLimits l = model_limits(table, m, [&](double inc) { return k / std::pow(std::sin(deg_to_rad(inc)), 2); });
  ASSERT_TRUE(l.inc_min_deg) << l.note;
  EXPECT_NEAR(*l.inc_min_deg, 1.0, 1e-3);
}

// The residual the model misses, against 4 sigma_phi: above 1 for a table
// with a term outside the model, well below 1 on the default sensor.
TEST(ResidualModelLimits, ResidualRatioFlagsATermOutsideTheModel) {
  CalibrationTable table = noise_free_table(ideal_with(6e-4, -4.5e-4, 0.0, 0.0));
  const double ref = table.reference_inc_deg;
  double largest = 0;
  for (std::size_t i = 0; i + 1 < table.rows.size(); ++i)
    for (auto& n : table.rows[i].nodes) {
      const double a = 0.3 * std::cos(2 * deg_to_rad(n.tf_deg)) * (1 - n.inc_deg / ref);
      n.dphi_deg += a;
      largest = std::max(largest, std::abs(a));
    }
  const auto m = fit_residual_model(table);
  ASSERT_TRUE(m);
  const double c_deg = 0.01;
  const ModelLimits l = model_limits(table, *m, [&](double) { return c_deg; });
  EXPECT_NEAR(l.residual_ratio_max, largest / (4 * c_deg), 0.05 / (4 * c_deg));
  EXPECT_NE(l.note.find("misses"), std::string::npos) << l.note;
  const CalibrationTable plain = one_frame_table(7);
  ASSERT_TRUE(plain.limits && plain.limits->model);
  EXPECT_LT(plain.limits->model->residual_ratio_max, 1.0) << plain.limits->model->note;
}

// Coverage: on simulated sensors with known errors the fitted identifiable
// parameters fall within 2 reported sd of the truth in about 95 % of cases.
struct Coverage {
  int inside = 0, total = 0;
  double condition = 0, condition_b_mu = 0, correlation = 0;
  int fits = 0;
};

Coverage coverage(ModelWeighting w, TiltTerm tilt, std::size_t frames, int seeds) {
  Coverage c;
  for (int k = 0; k < seeds; ++k) {
    SensorModel s = default_sensor();
    NormalSource draw(seed_stream(1000 + static_cast<std::uint64_t>(k), 7));
    s.accelerometer.bias[0] = 3e-4 * draw.normal();
    s.accelerometer.bias[1] = 3e-4 * draw.normal();
    s.accelerometer.misalignment[0][2] = 1e-4 * draw.normal();
    s.accelerometer.misalignment[1][2] = 1e-4 * draw.normal();
    StandPlan plan;
    plan.samples_per_position = frames;
    const CalibrationTable table = stand_table(s, plan, 100 + static_cast<std::uint64_t>(k));
    ModelFitOptions o;
    o.weighting = w;
    o.tilt = tilt;
    const auto m = fit_residual_model(table, o);
    EXPECT_TRUE(m) << "seed " << k;
    if (!m) continue;
    ++c.fits;
    c.condition += m->condition;
    c.condition_b_mu += m->condition_b_mu;
    c.correlation += 0.5 * (m->correlation(0, 2) + m->correlation(1, 3));
    const Truth t = truth_of(s);
    const double fit[4] = {m->d0[0], m->d0[1], m->mu[0], m->mu[1]};
    for (std::size_t p = 0; p < (m->tilt_fitted ? 4u : 2u); ++p) {
      ++c.total;
      if (std::abs(fit[p] - t.p[p]) <= 2.0 * m->sd(p)) ++c.inside;
    }
  }
  if (c.fits) {
    c.condition /= c.fits;
    c.condition_b_mu /= c.fits;
    c.correlation /= c.fits;
  }
  return c;
}

void report(const char* what, const Coverage& c) {
  std::printf("%s: %d of %d within 2 sd (%.1f %%); mean condition %.3g (b, mu: %.3g), corr(d0, mu) %.2f\n", what,
              c.inside, c.total, 100.0 * c.inside / std::max(1, c.total), c.condition, c.condition_b_mu, c.correlation);
}

// 20 seeds x (d0_x, d0_y, mu_x, mu_y): P(>= 68 of 80 | p = 0.95) = 0.9997.
TEST(ResidualModelCoverage, ParametersWithinTwoSdOnStandsOfHundredFrames) {
  const Coverage c = coverage(ModelWeighting::two_term, TiltTerm::always, 100, 20);
  report("two_term, 100 frames per position", c);
  EXPECT_EQ(c.total, 80);
  EXPECT_GE(c.inside, 68);
  EXPECT_LT(c.condition, 1e3);
  EXPECT_GT(c.condition_b_mu, 100 * c.condition);  // why the fit is in d0, not b
}

TEST(ResidualModelCoverage, ParametersWithinTwoSdOnStandsOfOneFrame) {
  const Coverage c = coverage(ModelWeighting::two_term, TiltTerm::always, 1, 20);
  report("two_term, 1 frame per position", c);
  EXPECT_EQ(c.total, 80);
  EXPECT_GE(c.inside, 68);
  // d0 of the automatic tilt (mostly refitted without mu, whose truth is
  // then folded into d0 = b + mu).
  const Coverage a = coverage(ModelWeighting::two_term, TiltTerm::automatic, 1, 20);
  report("two_term, automatic tilt, 1 frame per position", a);
  EXPECT_GE(a.inside, static_cast<int>(0.85 * a.total));
}

}  // namespace
}  // namespace plumb
