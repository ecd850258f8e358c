// The accuracy claims of docs/accuracy.md, asserted: every correction method
// against the noise limit - the error a perfect correction would leave,
// computed from the simulator's clean (noise-free) check readings - on the
// study's sensors (examples/sensors/), averaged over the study's first three
// seeds (bench/accuracy_study.sh runs the same cases through the command line,
// with more seeds if asked). The pipeline is the library's: simulate_stand ->
// build_table -> fit_residual_model -> dead_zone_deg (theta_lim, eq. 7) ->
// compare_methods (the recorded default) -> simulate_check -> evaluate_checks.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/core/residual_model.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "io/input_file.hpp"

namespace plumb {
namespace {

constexpr int kSeeds = 3;            // the "at least 3 seeds"; the study's seeds 1..3
constexpr double kTopBandDeg = 7.5;  // the bands from theta_lim to 7 deg (the paper's 7.03)
const std::vector<double> kCheckIncsDeg{7.03, 3.13, 1.56, 0.77, 0.40, 0.23, 0.12, 0.06};  // two below theta_lim

SensorModel example_sensor(const std::string& name) {
  const std::string path = std::string(PLUMB_EXAMPLE_SENSORS) + "/" + name + ".json";
  return sensor_from_json(read_whole(path), path);
}

// Check positions as `plumb evaluate` reads them from the check file the
// simulator writes: each station's rows averaged, with its clean reading.
std::vector<CheckPosition> check_positions(const std::vector<StandRow>& rows) {
  std::vector<CheckPosition> out;
  std::map<std::string, std::size_t> index;
  for (const StandRow& r : rows) {
    auto [it, fresh] = index.try_emplace(r.station, out.size());
    if (fresh) {
      CheckPosition p;
      p.station = r.station;
      p.tilt = r.tilt;
      p.set_inc_deg = r.set.inc_deg;
      p.set_tf_deg = r.set.tf_deg;
      p.set_azi_deg = r.set.azi_deg;
      p.G_clean = r.clean->g;
      p.B_clean = r.clean->b;
      out.push_back(p);
    }
    CheckPosition& p = out[it->second];
    p.G = {p.G.x + r.reading.g.x, p.G.y + r.reading.g.y, p.G.z + r.reading.g.z};
    p.B = {p.B.x + r.reading.b.x, p.B.y + r.reading.b.y, p.B.z + r.reading.b.z};
    ++p.rows;
  }
  for (auto& p : out) {
    const double n = static_cast<double>(p.rows);
    p.G = {p.G.x / n, p.G.y / n, p.G.z / n};
    p.B = {p.B.x / n, p.B.y / n, p.B.z / n};
  }
  return out;
}

// One band averaged over the seeds: mean |dtf| raw, per method, of the
// recorded default, and the noise limit from the clean readings.
struct Band {
  double inc_deg = 0, raw = 0, limit = 0, chosen = 0;
  std::map<std::string, double> method;
};

struct Case {
  std::vector<Band> bands;  // descending inclination
  double inc_lim_deg = 0;   // theta_lim
  std::vector<std::string> defaults;
};

Case run_case(const std::string& sensor_name, std::size_t stand_frames) {
  const SensorModel sensor = example_sensor(sensor_name);
  Case c;
  for (int s = 1; s <= kSeeds; ++s) {
    StandPlan stand;
    stand.samples_per_position = stand_frames;
    CalibrationTable table =
        build_table(stand_positions(simulate_stand(sensor, stand, 100 + s), "stand"), TableOptions{}, "stand");
    table.model = fit_residual_model(table);
    // Eq. (7) with the paper's sigma_theta (the noise model of plumb limits gives 0.1643 deg, this 0.1641).
    c.inc_lim_deg = dead_zone_deg(paper::inc_accuracy_deg, paper::mean_sigma_inc_deg);
    const std::string chosen = compare_methods(table, Extrapolation::inverse_sine).default_method.method;
    c.defaults.push_back(chosen);

    std::vector<InterpolationMethod> every;
    for (const MethodInfo& info : methods) every.push_back(info.method);
    MethodEvaluationOptions options;
    options.table_file = "table";
    options.check_file = "check";
    CheckPlan plan;
    plan.incs_deg = kCheckIncsDeg;
    const Evaluation ev =
        evaluate_methods(table, every, check_positions(simulate_check(sensor, plan, 200 + s)), options).evaluation;
    if (c.bands.empty()) c.bands.resize(ev.bands.size());
    EXPECT_EQ(c.bands.size(), ev.bands.size());
    for (std::size_t i = 0; i < ev.bands.size() && i < c.bands.size(); ++i) {
      const BandStats& b = ev.bands[i];
      Band& a = c.bands[i];
      a.inc_deg += b.inc_mean_deg / kSeeds;
      a.raw += b.tf_raw_mean / kSeeds;
      EXPECT_TRUE(b.tf_limit_clean);
      a.limit += b.tf_limit_clean->mean / kSeeds;
      for (const auto& m : b.methods) {
        a.method[m.method] += m.tf.mean / kSeeds;
        if (m.method == chosen) a.chosen += m.tf.mean / kSeeds;
      }
    }
  }
  return c;
}

class AccuracyStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cases_ = new std::map<std::string, Case>;
    (*cases_)["default/100"] = run_case("default", paper::frames_per_stand_position);
    (*cases_)["default/1"] = run_case("default", 1);
    (*cases_)["large_residual/100"] = run_case("large_residual", paper::frames_per_stand_position);
    (*cases_)["outside_model/100"] = run_case("outside_model", paper::frames_per_stand_position);
  }
  static void TearDownTestSuite() { delete cases_; }
  static const Case& get(const std::string& key) { return cases_->at(key); }
  // The bands from theta_lim to 7 deg.
  static std::vector<Band> inside(const Case& c) {
    std::vector<Band> out;
    for (const Band& b : c.bands)
      if (b.inc_deg >= c.inc_lim_deg && b.inc_deg <= kTopBandDeg) out.push_back(b);
    return out;
  }
  static std::map<std::string, Case>* cases_;
};
std::map<std::string, Case>* AccuracyStudy::cases_ = nullptr;

TEST_F(AccuracyStudy, DefaultSensorModelWithin125PercentOfTheNoiseLimitAndWithin105PercentOfTheBestOther) {
  for (const char* key : {"default/100", "default/1"}) {
    const auto bands = inside(get(key));
    ASSERT_EQ(bands.size(), 6u) << key << ": the paper's six check bands lie from theta_lim to 7 deg";
    for (const Band& b : bands) {
      SCOPED_TRACE(fmt::format("{} at {:.3f} deg", key, b.inc_deg));
      EXPECT_LE(b.method.at("model"), 1.25 * b.limit);
      double best_other = INFINITY;
      for (const auto& [name, v] : b.method)
        if (name != "model") best_other = std::min(best_other, v);
      EXPECT_LE(b.method.at("model"), 1.05 * best_other);
    }
  }
}

TEST_F(AccuracyStudy, WithinTheModelTheCrossValidationRecordsTheModelAsTheDefault) {
  for (const char* key : {"default/100", "default/1", "large_residual/100"})
    for (const auto& d : get(key).defaults) EXPECT_EQ(d, "model") << key;
}

TEST_F(AccuracyStudy, LargeResidualSensorModelWithin150PercentOfTheNoiseLimitWhereTheSplineIsAtLeast3x) {
  const auto bands = inside(get("large_residual/100"));
  ASSERT_EQ(bands.size(), 6u);
  EXPECT_GE(bands.front().method.at("spline"), 3.0 * bands.front().limit) << "the case the claim is about";
  for (const Band& b : bands) {
    SCOPED_TRACE(fmt::format("at {:.3f} deg", b.inc_deg));
    EXPECT_LE(b.method.at("model"), 1.5 * b.limit);
  }
}

TEST_F(AccuracyStudy, OutsideTheModelTheCrossValidationPicksAnotherMethodNoWorseThanTheSpline) {
  const Case& c = get("outside_model/100");
  for (const auto& d : c.defaults) EXPECT_NE(d, "model");
  for (const Band& b : inside(c)) {
    SCOPED_TRACE(fmt::format("at {:.3f} deg", b.inc_deg));
    EXPECT_LE(b.chosen, b.method.at("spline"));
  }
}

TEST_F(AccuracyStudy, BelowThetaLimNoMethodMakesTheMeanErrorWorseThanRaw) {
  for (const auto& [key, c] : *cases_) {
    int below = 0;
    for (const Band& b : c.bands) {
      if (b.inc_deg >= c.inc_lim_deg) continue;
      ++below;
      for (const auto& [name, v] : b.method) EXPECT_LE(v, b.raw) << key << " " << name << " at " << b.inc_deg;
    }
    EXPECT_EQ(below, 2) << key << ": the check bands at 0.12 and 0.06 deg";
  }
}

}  // namespace
}  // namespace plumb
