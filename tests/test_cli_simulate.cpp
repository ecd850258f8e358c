// `plumb simulate` run as a user runs it: with errors and noise off, the
// built `plumb angles` returns the set values of every simulated file; the
// stand file has the paper's pattern (docs/simulator.md); seeds make the
// bytes; bad sensor files and impossible requests fail with the documented
// exit codes, an impossible plan naming the flag that set it.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

using test::read_file;
using test::run_plumb;
using test::TempDir;

constexpr double kAngleTolDeg = 1e-9;  // ideal readings give the set angles (docs/simulator.md)

using Table = test::CsvTable;
const auto parse = test::parse_csv;

// `plumb angles` on FILE; every row's inc/tf/azi against set values.
void expect_angles_equal_set(const std::string& file, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"angles", file, "--digits", "12"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_plumb(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_FALSE(t.rows.empty());
  double worst = 0.0;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    worst = std::max(worst, std::abs(t.num(k, "inc_deg") - t.num(k, "set_inc")));
    worst = std::max(worst, std::abs(wrap_180(t.num(k, "tf_deg") - t.num(k, "set_tf"))));
    worst = std::max(worst, std::abs(wrap_180(t.num(k, "azi_deg") - t.num(k, "set_azi"))));
  }
  EXPECT_LT(worst, kAngleTolDeg) << file;
}

TEST(CliSimulate, IdealStandThroughAnglesGivesTheSetValues) {
  TempDir dir;
  const auto f = dir.file("stand.csv");
  const auto r = run_plumb({"simulate", "stand", "--ideal", "--seed", "5", "-o", f});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_angles_equal_set(f);
  expect_angles_equal_set(f, {"--average", "100"});
}

TEST(CliSimulate, IdealCheckThroughAnglesGivesTheSetValues) {
  TempDir dir;
  const auto f = dir.file("check.csv");
  ASSERT_EQ(run_plumb({"simulate", "check", "--ideal", "--samples", "3", "-o", f}).exit_code, 0);
  expect_angles_equal_set(f);
}

// The clean readings of a check file (gx_clean..bz_clean): the mean of the
// position's noisy rows tends to them (a sensor with white noise only, so
// that averaging removes the noise), they keep the systematic errors (far
// from the ideal sensor's reading), an ideal sensor's rows equal them, and
// --no-clean leaves the rest of the file as it was.
TEST(CliSimulate, CheckFileCarriesEachPositionsCleanReading) {
  TempDir dir;
  auto sensor = nlohmann::json::parse(run_plumb({"simulate", "sensor"}).out);
  for (const char* triad : {"accelerometer", "magnetometer"})
    sensor[triad]["gm_sigma"] = std::vector<double>{0.0, 0.0, 0.0};
  const auto s = dir.write("white.json", sensor.dump());
  const std::vector<std::string> one{"--incs", "2", "--tfs", "40", "--azimuths", "30"};
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> a{"simulate", "check", "-o", "-"};
    a.insert(a.end(), one.begin(), one.end());
    a.insert(a.end(), extra.begin(), extra.end());
    const auto r = run_plumb(a);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  const std::size_t n = 20000;
  const Table t = parse(check({"--sensor", s, "--samples", std::to_string(n)}));
  ASSERT_EQ(t.rows.size(), n);
  const char* ch[] = {"gx", "gy", "gz", "bx", "by", "bz"};
  const double magnitude[] = {9.81, 9.81, 9.81, 50000, 50000, 50000};
  for (int k = 0; k < 6; ++k) {
    const std::string clean = std::string(ch[k]) + "_clean";
    double mean = 0;
    for (std::size_t i = 0; i < n; ++i) {
      mean += t.num(i, ch[k]) / n;
      ASSERT_EQ(t.num(i, clean), t.num(0, clean)) << "one clean reading per position";
    }
    const double sd =
        sensor[k < 3 ? "accelerometer" : "magnetometer"]["white_sigma"][k % 3].get<double>() * magnitude[k];
    EXPECT_NEAR(mean, t.num(0, clean), 5 * sd / std::sqrt(double(n))) << clean;
  }
  // The systematic errors are in it: the accelerometer's bias alone moves gx by 3e-4 g.
  const Table ideal = parse(check({"--ideal", "--samples", "3"}));
  EXPECT_GT(std::abs(t.num(0, "gx_clean") - ideal.num(0, "gx_clean")), 1e-4 * 9.81);
  for (std::size_t i = 0; i < ideal.rows.size(); ++i)
    for (const char* c : ch) EXPECT_NEAR(ideal.num(i, c), ideal.num(i, std::string(c) + "_clean"), 1e-9) << c;
  // Without the clean readings: the same rows, the columns of older files.
  const Table with = parse(check({"--samples", "5"})), without = parse(check({"--samples", "5", "--no-clean"}));
  ASSERT_EQ(without.header.size(), 13u);
  EXPECT_EQ(with.header.size(), 19u);
  ASSERT_EQ(with.rows.size(), without.rows.size());
  for (std::size_t i = 0; i < with.rows.size(); ++i)
    EXPECT_EQ(std::vector<std::string>(with.rows[i].begin(), with.rows[i].begin() + 13), without.rows[i]);
}

TEST(CliSimulate, IdealSurveyThroughAnglesGivesTheSetValues) {
  TempDir dir;
  const auto f = dir.file("survey.csv");
  ASSERT_EQ(run_plumb({"simulate", "survey", "--ideal", "--length", "100", "-o", f}).exit_code, 0);
  expect_angles_equal_set(f);
}

TEST(CliSimulate, IdealStationaryThroughAnglesGivesTheOrientation) {
  TempDir dir;
  const auto f = dir.file("st.csv");
  ASSERT_EQ(run_plumb({"simulate", "stationary", "--ideal", "--duration", "1.6", "--inc", "0.3", "--tf", "-20", "--azi",
                       "-320", "-o", f})
                .exit_code,
            0);
  const Table raw = parse(read_file(f));
  EXPECT_EQ(raw.header, (std::vector<std::string>{"t", "gx", "gy", "gz", "bx", "by", "bz"}));
  ASSERT_EQ(raw.rows.size(), 100u);
  EXPECT_EQ(raw.rows[1][0], csv::format_number(paper::sample_period_s));
  const auto r = run_plumb({"angles", f});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    EXPECT_NEAR(t.num(k, "inc_deg"), 0.3, kAngleTolDeg);
    EXPECT_NEAR(wrap_180(t.num(k, "tf_deg") - 340.0), 0.0, kAngleTolDeg);
    EXPECT_NEAR(wrap_180(t.num(k, "azi_deg") - 40.0), 0.0, kAngleTolDeg);
  }
}

TEST(CliSimulate, StandFileHasThePapersPattern) {
  TempDir dir;
  const auto f = dir.file("stand.csv");
  ASSERT_EQ(run_plumb({"simulate", "stand", "-o", f}).exit_code, 0);
  const Table t = parse(read_file(f));
  EXPECT_EQ(t.header, (std::vector<std::string>{"station", "tilt", "roll", "t", "gx", "gy", "gz", "bx", "by", "bz",
                                                "set_inc", "set_tf", "set_azi"}));
  ASSERT_EQ(t.rows.size(), 8400u);
  std::map<std::string, int> per_station;
  std::map<int, std::set<int>> rolls_of_tilt;
  for (const auto& row : t.rows) {
    ++per_station[row[0]];
    rolls_of_tilt[std::stoi(row[1])].insert(std::stoi(row[2]));
  }
  EXPECT_EQ(per_station.size(), 84u);
  for (const auto& [s, n] : per_station) EXPECT_EQ(n, 100) << s;
  ASSERT_EQ(rolls_of_tilt.size(), 7u);
  for (const auto& [tilt, rolls] : rolls_of_tilt) EXPECT_EQ(rolls, rolls_of_tilt.begin()->second) << tilt;
  EXPECT_EQ(rolls_of_tilt.begin()->second.size(), 12u);
}

TEST(CliSimulate, OverridesChangeThePlan) {
  const auto r = run_plumb({"simulate", "stand", "--incs", "0.3,2,16", "--rolls", "8", "--roll-step", "45", "--samples",
                            "10", "--azimuth", "30", "--roll-jitter", "0", "-o", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_EQ(t.rows.size(), 3u * 8u * 10u);
  EXPECT_EQ(t.num(0, "set_azi"), 30.0);
  EXPECT_EQ(t.num(10, "set_tf"), 45.0);
  EXPECT_NEAR(t.num(3 * 8 * 10 - 1, "set_inc"), 16.0, 0.1);
}

TEST(CliSimulate, SameSeedSameBytesDifferentSeedDifferentBytes) {
  for (const char* what : {"stand", "check", "survey", "stationary"}) {
    std::vector<std::string> extra;
    if (std::string(what) == "stationary") extra = {"--duration", "60"};
    if (std::string(what) == "survey") extra = {"--length", "50"};
    auto args = [&](const char* seed) {
      std::vector<std::string> a{"simulate", what, "--seed", seed, "-o", "-"};
      a.insert(a.end(), extra.begin(), extra.end());
      return a;
    };
    const auto a = run_plumb(args("7")), b = run_plumb(args("7")), c = run_plumb(args("8"));
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(a.out, b.out) << what;
    EXPECT_NE(a.out, c.out) << what;
  }
}

TEST(CliSimulate, WrittenDefaultSensorReproducesTheBuiltIn) {
  TempDir dir;
  const auto s = dir.file("sensor.json");
  ASSERT_EQ(run_plumb({"simulate", "sensor", "-o", s}).exit_code, 0);
  const auto a = run_plumb({"simulate", "stand", "--incs", "1,16", "--sensor", s, "-o", "-"});
  const auto b = run_plumb({"simulate", "stand", "--incs", "1,16", "-o", "-"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  // Reading and writing again gives the same file.
  const auto s2 = dir.file("sensor2.json");
  ASSERT_EQ(run_plumb({"simulate", "sensor", "--sensor", s, "-o", s2}).exit_code, 0);
  EXPECT_EQ(read_file(s), read_file(s2));
}

TEST(CliSimulate, BadSensorFileExits1NamingTheFieldAndLeavesNoOutput) {
  TempDir dir;
  const auto s = dir.write("bad.json", R"({"schema":"plumb.sensor","version":1,"sample_period_s":"fast",
    "site":{"gravity_mps2":9.81,"field_nT":50000,"dip_deg":70},"accelerometer":{},"magnetometer":{}})");
  const auto out = dir.file("stand.csv");
  const auto r = run_plumb({"simulate", "stand", "--sensor", s, "-o", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("plumb: error: " + s + ": field 'sample_period_s'"), std::string::npos) << r.err;
  EXPECT_EQ(test::list_dir(dir.path()), (std::vector<std::string>{"bad.json"}));
  const auto missing = run_plumb({"simulate", "stand", "--sensor", dir.file("nope.json"), "-o", out});
  EXPECT_EQ(missing.exit_code, 1);
}

TEST(CliSimulate, ImpossiblePlanIsAUsageErrorNamingTheFlag) {
  // The library names the plan's field (plumb::ParameterError); the command
  // line names the flag that set it and leaves no output.
  TempDir dir;
  const auto out = dir.file("out.csv");
  const auto r = run_plumb({"simulate", "stand", "--samples", "0", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --samples: the number of rows per position must be at least 1, got 0\n");
  EXPECT_TRUE(test::list_dir(dir.path()).empty());
  const auto incs = run_plumb({"simulate", "stand", "--incs", "0.5,-1", "-o", "-"});
  EXPECT_EQ(incs.exit_code, 2);
  EXPECT_EQ(incs.err, "plumb: usage: --incs: the stand's inclination setting -1 deg is outside (0, 180)\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"stand", "--rolls", "0"}, "--rolls"},
      {{"stand", "--roll-jitter=-1"}, "--roll-jitter"},
      {{"stand", "--frame-samples", "0"}, "--frame-samples"},
      {{"check", "--tf-jitter=-0.1"}, "--tf-jitter"},
      {{"check", "--settle=-5"}, "--settle"},
      {{"stationary", "--duration", "0.001"}, "--duration"},
      {{"stationary", "--inc", "181"}, "--inc"},
      {{"survey", "--md-step", "0"}, "--md-step"},
      {{"survey", "--inc-to", "180"}, "--inc-to"},
  };
  for (const auto& [args, flag] : cases) {
    std::vector<std::string> argv{"simulate"};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"-o", "-"});
    const auto e = run_plumb(argv);
    EXPECT_EQ(e.exit_code, 2) << flag;
    EXPECT_EQ(e.err.rfind("plumb: usage: " + flag + ": ", 0), 0u) << e.err;
    EXPECT_TRUE(e.out.empty()) << flag;
  }
  EXPECT_EQ(run_plumb({"simulate"}).exit_code, 2);
}

}  // namespace
}  // namespace plumb
