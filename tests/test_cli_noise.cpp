// `plumb noise` and `plumb model` run as a user runs them: the model JSON's
// keys (docs/formats.md), thread-count independence, NOISE.json feeding
// model, a bad NOISE.json named down to the field, exit codes, and `plumb
// noise` on the simulator's stationary record recovering the sensor model's
// configured noise (docs/simulator.md, plumb/sim/sensor.hpp).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <utility>

#include <plumb/core/paper.hpp>
#include <plumb/sim/sensor.hpp>

#include "cli_runner.hpp"

namespace {

using plumb::test::read_file;
using plumb::test::run_plumb;
using plumb::test::TempDir;
namespace paper = plumb::paper;

const std::string kPaperSigma = fmt::format("{},{},{}", paper::sigma_x, paper::sigma_y, paper::sigma_z);

TEST(CliModel, JsonHasTheDocumentedFields) {
  const auto r = run_plumb({"model", "--sigma", kPaperSigma, "--inc", "1:3:1", "--samples", "2000", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 3u);
  for (const auto& row : j["rows"])
    for (const char* k : {"inc_deg", "sigma_tf_deg", "sigma_inc_deg", "sigma_azi_deg"})
      EXPECT_TRUE(row[k].is_number()) << k;
  EXPECT_DOUBLE_EQ(j["rows"][2]["inc_deg"].get<double>(), 3.0);
  EXPECT_TRUE(j["mean_sigma_inc_deg"].is_number());
  // sigma_tf ~ sigma / sin(inc): about 0.41 deg at 1 deg (first order, docs/noise.md)
  EXPECT_NEAR(j["rows"][0]["sigma_tf_deg"].get<double>(), 0.41, 0.02);
}

TEST(CliModel, ThreadCountDoesNotChangeTheOutput) {
  std::vector<std::string> base{"model", "--sigma", kPaperSigma, "--inc", "0.02:2:0.4", "--samples", "3000", "--json"};
  auto with = [&](const char* t) {
    auto a = base;
    a.insert(a.end(), {"--threads", t});
    return run_plumb(a);
  };
  const auto one = with("1"), two = with("2"), three = with("3");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.out, three.out);
}

TEST(CliModel, BothMethodsWriteCsvWithAnalyticColumns) {
  TempDir dir;
  const auto out = dir.file("model.csv");
  const auto r =
      run_plumb({"model", "--sigma", kPaperSigma, "--inc", "0.5", "--samples", "2000", "--method", "both", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = read_file(out);
  EXPECT_NE(text.find("inc_deg,sigma_tf_deg,sigma_inc_deg,sigma_azi_deg,circ_sd_tf_deg,sigma_tf_analytic_deg"),
            std::string::npos);
}

TEST(CliModel, BadRequestsExitTwoMissingNoiseFileExitsOne) {
  EXPECT_EQ(run_plumb({"model", "--sigma", "1e-4,0,1e-4"}).exit_code, 2);
  EXPECT_EQ(run_plumb({"model", "--sigma", "1e-4,1e-4"}).exit_code, 2);
  EXPECT_EQ(run_plumb({"model"}).exit_code, 2);
  EXPECT_EQ(run_plumb({"model", "--sigma", kPaperSigma, "--method", "exact"}).exit_code, 2);
  EXPECT_EQ(run_plumb({"model", "--sigma", kPaperSigma, "--inc", "5:1:1"}).exit_code, 2);
  const auto r = run_plumb({"model", "--noise", "/nonexistent/NOISE.json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("plumb: error: "), std::string::npos);
}

/// Stationary-record statistics of the simulator's default sensor.
class CliNoiseOnSimulatedRecord : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto rec = dir_->file("stationary.csv");
    // The paper's record length (>= 2 h per point) at the default sensor's
    // period, vertical-ish at 1 deg.
    const auto sim = run_plumb({"simulate", "stationary", "--seed", "11", "--duration",
                                fmt::format("{}", paper::stationary_record_s), "-o", rec});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const auto noise_json = dir_->file("NOISE.json");
    const auto r = run_plumb({"noise", rec, "--json", "-o", noise_json});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json_ = new nlohmann::json(nlohmann::json::parse(r.out));
  }
  static void TearDownTestSuite() {
    delete json_;
    delete dir_;
  }
  static TempDir* dir_;
  static nlohmann::json* json_;
};
TempDir* CliNoiseOnSimulatedRecord::dir_ = nullptr;
nlohmann::json* CliNoiseOnSimulatedRecord::json_ = nullptr;

TEST_F(CliNoiseOnSimulatedRecord, RecoversTheConfiguredSigmasWithinTheirConfidenceBounds) {
  ASSERT_NE(json_, nullptr);
  const plumb::SensorModel s = plumb::default_sensor();
  const auto& acc = s.accelerometer;
  const std::size_t n = paper::samples_per_frame;  // plumb noise's default --average
  const double rho = std::exp(-s.sample_period_s / acc.gm_tau_s);
  const double h = plumb::ar1_mean_variance_factor(n, rho);
  const double frames = (*json_)["frames"].get<double>();
  // Frames are correlated through the Gauss-Markov part: Bartlett's effective
  // count n_eff = n / (1 + 2 sum_k r_k^2), r_k the frames' autocorrelation at
  // lag k (~ share_gm * rho^(n k)), and sd(s)/s ~ 1 / sqrt(2 n_eff).
  for (int a = 0; a < 3; ++a) {
    const double w = acc.white_sigma[a], g = acc.gm_sigma[a];
    const double want = std::sqrt(w * w / double(n) + g * g * h);
    const double share_gm = g * g * h / (want * want);
    double sum_r2 = 0;
    for (int k = 1; k < 100000; ++k) {
      const double rk = share_gm * std::pow(rho, double(n) * k);
      if (rk < 1e-9) break;
      sum_r2 += rk * rk;
    }
    const double n_eff = frames / (1 + 2 * sum_r2);
    const double bound = 1.96 / std::sqrt(2 * n_eff);
    const double got = (*json_)["accelerometer"]["sigma"][a].get<double>();
    EXPECT_NEAR(got, want, bound * want) << "axis " << a << " n_eff " << n_eff;
  }
  // The paper's figures, which the default sensor is built to reproduce.
  EXPECT_NEAR((*json_)["accelerometer"]["sigma"][0].get<double>(), paper::sigma_x, 0.1 * paper::sigma_x);
}

TEST_F(CliNoiseOnSimulatedRecord, ReportsTheLowFrequencyComponentInTheAllanDeviation) {
  ASSERT_NE(json_, nullptr);
  for (const auto& axis : (*json_)["accelerometer"]["axes"]) {
    EXPECT_TRUE(axis["allan_floor"]["low_frequency"].get<bool>()) << axis["name"];
    EXPECT_LT(axis["allan_floor"]["departs_at_s"].get<double>(), 200.0);
    // ADEV at tau0 is the white noise per raw sample
    EXPECT_NEAR(axis["allan"][0]["tau_s"].get<double>(), paper::sample_period_s, 1e-9);
  }
}

TEST_F(CliNoiseOnSimulatedRecord, AxesAreUncorrelatedAndNormal) {
  ASSERT_NE(json_, nullptr);
  const auto& c = (*json_)["accelerometer"]["correlation"];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) EXPECT_LT(std::fabs(c[a][b].get<double>()), 0.15);
  for (const auto& axis : (*json_)["accelerometer"]["axes"])
    EXPECT_GT(axis["anderson_darling"]["p_value"].get<double>(), 1e-4) << axis["name"];
}

TEST_F(CliNoiseOnSimulatedRecord, NoiseJsonFeedsModelLikeTheSameSigmas) {
  ASSERT_NE(json_, nullptr);
  const auto& sg = (*json_)["accelerometer"]["sigma"];
  char sigma[200];
  std::snprintf(sigma, sizeof sigma, "%.17g,%.17g,%.17g", sg[0].get<double>(), sg[1].get<double>(),
                sg[2].get<double>());
  const std::vector<std::string> common{"--inc", "1", "--samples", "2000", "--json"};
  auto a = std::vector<std::string>{"model", "--noise", dir_->file("NOISE.json")};
  auto b = std::vector<std::string>{"model", "--sigma", sigma};
  a.insert(a.end(), common.begin(), common.end());
  b.insert(b.end(), common.begin(), common.end());
  // The record has a magnetometer: its sigmas are the model's --mag-sigma.
  ASSERT_TRUE(json_->contains("magnetometer"));
  const auto& mg = (*json_)["magnetometer"]["sigma"];
  char mag_sigma[200];
  std::snprintf(mag_sigma, sizeof mag_sigma, "%.17g,%.17g,%.17g", mg[0].get<double>(), mg[1].get<double>(),
                mg[2].get<double>());
  auto c = b;  // --sigma alone: a noise-free magnetometer
  b.insert(b.end(), {"--mag-sigma", mag_sigma});
  const auto ra = run_plumb(a), rb = run_plumb(b), rc = run_plumb(c);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  EXPECT_EQ(nlohmann::json::parse(ra.out)["rows"], nlohmann::json::parse(rb.out)["rows"]);
  // The magnetometer's noise adds to the azimuth's (the same draws of the
  // accelerometer's, seed 1): above the noise-free one's, the other angles the same.
  const auto with_mag = nlohmann::json::parse(ra.out)["rows"][0], without = nlohmann::json::parse(rc.out)["rows"][0];
  EXPECT_GT(with_mag["sigma_azi_deg"].get<double>(), without["sigma_azi_deg"].get<double>());
  EXPECT_EQ(with_mag["sigma_tf_deg"], without["sigma_tf_deg"]);
}

TEST_F(CliNoiseOnSimulatedRecord, ABadNoiseFileIsADataErrorNamingTheFileAndTheField) {
  ASSERT_NE(json_, nullptr);
  auto model_with = [&](const std::string& name, const std::string& text) {
    const auto path = dir_->write(name, text);
    return std::make_pair(path, run_plumb({"model", "--noise", path, "--inc", "1", "--samples", "100"}));
  };
  nlohmann::json missing = *json_;
  missing["accelerometer"]["axes"][1].erase("sigma");
  const auto [p1, r1] = model_with("missing.json", missing.dump(2));
  EXPECT_EQ(r1.exit_code, 1);
  EXPECT_EQ(r1.err, "plumb: error: " + p1 + ": field 'accelerometer.axes[1].sigma': missing\n");
  nlohmann::json wrong = *json_;
  wrong["accelerometer"]["sweep"][0]["frames"] = "many";
  const auto [p2, r2] = model_with("wrong.json", wrong.dump(2));
  EXPECT_EQ(r2.exit_code, 1);
  EXPECT_EQ(r2.err, "plumb: error: " + p2 + ": field 'accelerometer.sweep[0].frames': expected an integer >= 0\n");
  const std::string text = std::regex_replace(json_->dump(2), std::regex("\"period_s\": [0-9.e+-]+"),
                                              "\"period_s\": 1e999", std::regex_constants::format_first_only);
  const auto [p3, r3] = model_with("overflow.json", text);
  EXPECT_EQ(r3.exit_code, 1);
  EXPECT_EQ(r3.err.rfind("plumb: error: " + p3 + ":", 0), 0u) << r3.err;
  EXPECT_NE(r3.err.find(": field 'period_s': number overflow parsing '1e999'\n"), std::string::npos) << r3.err;
}

TEST(CliNoise, TextReportNamesTheFloorAndBadInputExitsOne) {
  TempDir dir;
  const auto rec = dir.file("s.csv");
  ASSERT_EQ(run_plumb({"simulate", "stationary", "--seed", "3", "--duration", "600", "-o", rec}).exit_code, 0);
  const auto r = run_plumb({"noise", rec, "--average", "50"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Allan deviation"), std::string::npos);
  EXPECT_NE(r.out.find("1/sqrt(tau)"), std::string::npos);
  const auto bad = dir.write("bad.csv", "gx,gy,gz\n0,0,1\n0,x,1\n");
  const auto e = run_plumb({"noise", bad});
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_NE(e.err.find("bad.csv:3"), std::string::npos) << e.err;
  const auto zero = run_plumb({"noise", rec, "--average", "0"});
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(zero.err, "plumb: usage: --average: the number of samples per frame must be at least 1, got 0\n");
  const auto period = run_plumb({"noise", rec, "--period", "0"});
  EXPECT_EQ(period.exit_code, 2);
  EXPECT_EQ(period.err, "plumb: usage: --period: the sample period must be in [1e-06, 86400] s, got 0 s\n");
  const auto short_record = run_plumb({"noise", rec, "--average", "5000"});
  EXPECT_EQ(short_record.exit_code, 1);
  EXPECT_NE(short_record.err.find("at least 8 are needed (average fewer samples per frame)"), std::string::npos)
      << short_record.err;
}

}  // namespace
