// Minimum curvature (plumb/core/survey.hpp) against the ISCWSA clearance
// wells' published positions (tests/data/survey) and closed forms (a straight
// hole, a circular build), and `plumb survey` end to end: columns, formats,
// true north, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/survey.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

using test::CsvTable;
using test::parse_csv;
using test::read_file;
using test::run_plumb;
using test::TempDir;

constexpr double kRad = std::numbers::pi / 180.0;

CsvTable well(const std::string& name) { return parse_csv(read_file(std::string(PLUMB_SURVEY_DATA) + "/" + name)); }

std::vector<SurveyStation> stations_of(const CsvTable& t) {
  std::vector<SurveyStation> s;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    s.push_back({t.num(r, "md"), t.num(r, "inc_deg"), t.num(r, "azi_deg")});
  return s;
}

class IscwsaWell : public testing::TestWithParam<const char*> {};

TEST_P(IscwsaWell, PublishedPositionsWithinOneCentimetreAtEveryStation) {
  const CsvTable t = well(GetParam());
  ASSERT_GT(t.rows.size(), 50u);
  SurveyOptions o;
  o.start_north = t.num(0, "n");
  o.start_east = t.num(0, "e");
  o.start_tvd = t.num(0, "tvd");
  const std::vector<StationPosition> p = minimum_curvature(stations_of(t), o);
  ASSERT_EQ(p.size(), t.rows.size());
  double worst = 0;
  for (std::size_t r = 0; r < p.size(); ++r) {
    SCOPED_TRACE(testing::Message() << GetParam() << " md " << t.num(r, "md"));
    EXPECT_NEAR(p[r].tvd, t.num(r, "tvd"), 0.01);
    EXPECT_NEAR(p[r].north, t.num(r, "n"), 0.01);
    EXPECT_NEAR(p[r].east, t.num(r, "e"), 0.01);
    worst = std::max({worst, std::abs(p[r].tvd - t.num(r, "tvd")), std::abs(p[r].north - t.num(r, "n")),
                      std::abs(p[r].east - t.num(r, "e"))});
  }
  std::cout << GetParam() << ": worst |diff| " << worst << " m over " << p.size() << " stations\n";
}

INSTANTIATE_TEST_SUITE_P(Survey, IscwsaWell,
                         testing::Values("iscwsa_reference.csv", "iscwsa_01.csv", "iscwsa_02.csv", "iscwsa_03.csv",
                                         "iscwsa_04.csv", "iscwsa_05.csv"));

// A straight hole: the position is md along one direction.
TEST(MinimumCurvature, StraightHoleIsALine) {
  const std::vector<SurveyStation> s{{100, 30, 45.0}, {250, 30, 45.0}, {400, 30, 405.0}};
  const auto p = minimum_curvature(s, {});
  EXPECT_DOUBLE_EQ(p[0].tvd, 100.0);  // default: the first station at its md
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double along = s[k].md - 100;
    EXPECT_NEAR(p[k].tvd, 100 + along * std::cos(30 * kRad), 1e-9);
    EXPECT_NEAR(p[k].north, along * std::sin(30 * kRad) * std::cos(45 * kRad), 1e-9);
    EXPECT_NEAR(p[k].east, along * std::sin(30 * kRad) * std::sin(45 * kRad), 1e-9);
    EXPECT_NEAR(p[k].dogleg_deg, 0.0, 1e-6);
    EXPECT_NEAR(p[k].closure, along * std::sin(30 * kRad), 1e-9);
  }
  EXPECT_NEAR(*p[2].closure_azi_deg, 45.0, 1e-9);
  EXPECT_FALSE(p[0].closure_azi_deg);  // no displacement: no direction
}

// A build at a constant rate in one vertical plane is a circle of radius R:
// minimum curvature is exact on it. From vertical at md 0, inclination
// I = md / R: TVD = R sin I, horizontal = R (1 - cos I).
TEST(MinimumCurvature, ConstantBuildIsExactOnItsCircle) {
  const double build_per_30m = 3.0, r = 30.0 / (build_per_30m * kRad), azi = 120.0;
  std::vector<SurveyStation> s;
  for (double md = 0; md <= 900.0; md += 37.5)
    s.push_back({md, md / r / kRad, md == 0 ? std::nullopt : std::optional(azi)});
  SurveyOptions o;
  o.start_tvd = 0;
  o.vs_azimuth_deg = azi;
  const auto p = minimum_curvature(s, o);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double i = s[k].md / r, h = r * (1 - std::cos(i));
    EXPECT_NEAR(p[k].tvd, r * std::sin(i), 1e-9);
    EXPECT_NEAR(p[k].north, h * std::cos(azi * kRad), 1e-9);
    EXPECT_NEAR(p[k].east, h * std::sin(azi * kRad), 1e-9);
    EXPECT_NEAR(p[k].vs, h, 1e-9);
    if (k == 0) continue;
    EXPECT_NEAR(p[k].dls_deg_per_30m, build_per_30m, 1e-9);
    EXPECT_NEAR(p[k].dls_deg_per_100ft, build_per_30m * 30.48 / 30.0, 1e-9);
  }
  // In feet: the same stations' severity per 100 ft is the build per 100 units x 0.3048 ...
  o.md_unit_m = 0.3048;
  const auto f = minimum_curvature(s, o);
  EXPECT_NEAR(f[3].dls_deg_per_100ft, build_per_30m / 30.0 * 100.0, 1e-9);
}

TEST(MinimumCurvature, RefusesStationsNoPathHas) {
  auto problem = [](SurveyStation a, SurveyStation b) { return station_problem(&a, b); };
  EXPECT_NE(problem({100, 10, 0.0}, {90, 10, 0.0}).find("increasing depth"), std::string::npos);
  EXPECT_NE(problem({100, 10, 0.0}, {100, 10, 0.0}).find("repeats"), std::string::npos);
  EXPECT_NE(problem({100, 10, 0.0}, {110, 180.5, 0.0}).find("[0, 180]"), std::string::npos);
  EXPECT_NE(problem({100, 10, 0.0}, {110, -0.1, 0.0}).find("[0, 180]"), std::string::npos);
  EXPECT_NE(problem({100, 10, 0.0}, {110, 10, NAN}).find("finite"), std::string::npos);
  EXPECT_NE(problem({100, 10, 0.0}, {110, 10, std::nullopt}).find("no azimuth"), std::string::npos);
  EXPECT_NE(problem({100, 0, std::nullopt}, {110, 180, std::nullopt}).find("opposite"), std::string::npos);
  EXPECT_EQ(problem({100, 10, 0.0}, {110, 0, std::nullopt}), "");
  EXPECT_THROW(minimum_curvature({{10, 5, 0.0}, {5, 5, 0.0}}, {}), ParameterError);
}

// ------------------------------------------------------------------ the CLI

const std::string kStations =
    "md,inc_deg,azi_deg\n"
    "0,0,\n"
    "100,0,0\n"
    "200,6,45\n"
    "300,12,45\n";

TEST(CliSurvey, CsvColumnsAndDefaults) {
  TempDir dir;
  const std::string in = dir.write("st.csv", kStations), out = dir.file("path.csv");
  const auto r = run_plumb({"survey", in, "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = parse_csv(read_file(out));
  EXPECT_EQ(t.header, (std::vector<std::string>{"md", "inc_deg", "azi_deg", "tvd", "north", "east", "dls_deg_30m",
                                                "dls_deg_100ft", "vs", "closure", "closure_azi_deg"}));
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.rows[0][2], "");  // the input's text kept
  EXPECT_EQ(t.num(1, "tvd"), 100.0);
  EXPECT_EQ(t.rows[1][t.col("closure_azi_deg")], "");
  // 0 -> 6 deg over 100 m: 1.8 deg/30 m; both ends straight-line checked by the closed form of one arc
  EXPECT_NEAR(t.num(2, "dls_deg_30m"), 1.8, 1e-4);
  const double r6 = 100.0 / (6 * kRad);
  EXPECT_NEAR(t.num(2, "tvd"), 100 + r6 * std::sin(6 * kRad), 1e-4);
  EXPECT_NEAR(t.num(2, "closure"), r6 * (1 - std::cos(6 * kRad)), 1e-4);
  EXPECT_NEAR(t.num(3, "closure_azi_deg"), 45.0, 1e-4);
  EXPECT_NEAR(t.num(3, "vs"), 0.0 + t.num(3, "north"), 1e-4);  // --vs-azimuth 0: the north displacement
}

TEST(CliSurvey, LasOutputAndCorrectedColumnsFirst) {
  TempDir dir;
  const std::string in = dir.write("st.csv",
                                   "md,inc_deg,azi_deg,inc_corr_deg,azi_corr_deg\n"
                                   "1000,10,30,10.5,32\n"
                                   "1030,11,30,11.5,32\n");
  const auto c = run_plumb({"survey", in, "-o", "-", "--start", "5,6,900"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("from md, inc_corr_deg, azi_corr_deg"), std::string::npos) << c.out;
  const CsvTable t = parse_csv(c.out);
  EXPECT_NEAR(t.num(0, "tvd"), 900, 1e-9);
  EXPECT_NEAR(t.num(0, "north"), 5, 1e-9);
  const auto raw = run_plumb({"survey", in, "--use", "raw"});
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  EXPECT_NE(raw.out.find("from md, inc_deg, azi_deg"), std::string::npos);
  const std::string las = dir.file("path.las");
  const auto l = run_plumb({"survey", in, "-o", las});
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const std::string text = read_file(las);
  for (const char* curve : {"TVD     .m", "NORTH   .m", "EAST    .m", "DLS     .deg/30m", "DLS_FT  .deg/100ft",
                            "VS      .m", "CLOS    .m", "CLOS_AZI.deg"})
    EXPECT_NE(text.find(std::string("\n") + curve + " "), std::string::npos) << curve << "\n" << text;
}

// A LAS log: the index is the depth, in its unit; the curves INC and AZI.
TEST(CliSurvey, LasStationsInFeet) {
  TempDir dir;
  const std::string las = dir.write("st.las",
                                    "~V\nVERS. 2.0 :\nWRAP. NO :\n~W\nNULL. -999.25 :\n~C\nDEPT.F : depth\n"
                                    "INC.deg : inclination\nAZI.deg : azimuth\n~A\n1000 0 -999.25\n1100 3 90\n"
                                    "1200 6 90\n");
  const auto r = run_plumb({"survey", las, "--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = parse_csv(r.out);
  EXPECT_NEAR(t.num(1, "dls_deg_100ft"), 3.0, 1e-4);  // 3 deg over 100 ft
  EXPECT_NEAR(t.num(2, "dls_deg_30m"), 3.0 / 30.48 * 30.0, 1e-4);
  EXPECT_NEAR(t.num(2, "north"), 0.0, 1e-4);
  EXPECT_GT(t.num(2, "east"), 0.0);
  // the path's own curves already in the log: refused, no output
  const std::string twice = dir.file("twice.las");
  ASSERT_EQ(run_plumb({"survey", las, "-o", twice}).exit_code, 0);
  const auto again = run_plumb({"survey", twice, "-o", dir.file("again.las")});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("TVD"), std::string::npos) << again.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("again.las")));
}

// True north: the magnetic azimuth plus the declination turns the whole
// plan view by the declination about the start.
TEST(CliSurvey, TrueNorthTurnsThePlanByTheDeclination) {
  TempDir dir;
  const std::string in = dir.write("st.csv", kStations);
  const auto m = run_plumb({"survey", in});
  const auto t = run_plumb({"survey", in, "--azimuth", "true", "--declination", "10"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const CsvTable a = parse_csv(m.out), b = parse_csv(t.out);
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    const double c = std::cos(10 * kRad), s = std::sin(10 * kRad);
    EXPECT_NEAR(b.num(r, "north"), a.num(r, "north") * c - a.num(r, "east") * s, 2e-4);
    EXPECT_NEAR(b.num(r, "east"), a.num(r, "north") * s + a.num(r, "east") * c, 2e-4);
    EXPECT_NEAR(b.num(r, "tvd"), a.num(r, "tvd"), 1e-9);
  }
  // the declination from the field at the site (WMM2025)
  const auto w = run_plumb({"survey", in, "--azimuth", "true", "--lat", "60", "--lon", "5", "--date", "2026-06-01"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.out.find("+ declination"), std::string::npos);
  const auto none = run_plumb({"survey", in, "--azimuth", "true"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("give the declination"), std::string::npos) << none.err;
}

TEST(CliSurvey, BadStationsAreOneLineAndNoOutput) {
  struct Case {
    std::string rows, says;
  };
  const std::vector<Case> cases{
      {"0,0,0\n200,5,10\n100,6,10\n", "st.csv:4: the measured depth 100 is less than the previous station's 200"},
      {"0,0,0\n100,5,10\n100,6,10\n", "st.csv:4: the measured depth 100 repeats"},
      {"0,0,0\n100,185,10\n", "st.csv:3: the inclination must be within [0, 180] deg, got 185"},
      {"0,0,0\n100,5,nan\n", "st.csv:3:"},
      {"0,0,0\n100,5,\n", "st.csv:3: no azimuth at inclination 5 deg"},
      {"0,0,0\n,5,3\n", "st.csv:3: no measured depth"},
  };
  for (const Case& c : cases) {
    TempDir dir;
    const std::string in = dir.write("st.csv", "md,inc_deg,azi_deg\n" + c.rows), out = dir.file("out.csv");
    const auto r = run_plumb({"survey", in, "-o", out});
    EXPECT_EQ(r.exit_code, 1) << c.says;
    EXPECT_EQ(r.err.rfind("plumb: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(test::list_dir(dir.path()).size(), 1u);  // no temporary left
  }
  TempDir dir;
  const auto missing = run_plumb({"survey", dir.write("st.csv", "md,inc_deg\n0,0\n")});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("missing required column 'azi_deg'"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace plumb

namespace plumb {
namespace {

// A simulated well that builds from vertical to 60 deg (1500 m, azimuth 60
// -> 120 deg), logged by the virtual tool, corrected by its stand's table and
// surveyed from the raw and the corrected angles, against the path of the
// set angles (the truth: the simulator's own inclination and azimuth at each
// station). An ideal tool (calibrated on an ideal stand) reproduces the
// truth; the default tool's raw and
// corrected paths are both within 0.5 m of it at every station (measured:
// 0.20 m raw, 0.21 m corrected horizontally, 0.11 m in TVD, all at TD;
// docs/survey.md says why the correction moves the path so little).
class SimulatedBuildWell : public testing::Test {
 protected:
  static std::string path_of(const TempDir& dir, const std::string& log, const std::vector<std::string>& extra,
                             const std::string& name) {
    std::vector<std::string> args{"survey", log, "-o", dir.file(name)};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_plumb(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir.file(name);
  }
  static std::vector<std::string> well_args(bool ideal) {
    std::vector<std::string> a{"simulate", "survey", "--seed",    "7",  "--inc-from", "0.1", "--inc-to", "60",
                               "--length", "1500",   "--md-step", "10", "--azi-from", "60",  "--azi-to", "120"};
    if (ideal) a.push_back("--ideal");
    return a;
  }
  // The truth: the set angles as stations.
  static std::string truth(const TempDir& dir, const CsvTable& log) {
    std::string text = "md,inc_deg,azi_deg\n";
    for (std::size_t r = 0; r < log.rows.size(); ++r)
      text += log.rows[r][log.col("md")] + "," + log.rows[r][log.col("set_inc")] + "," +
              log.rows[r][log.col("set_azi")] + "\n";
    return dir.write("truth.csv", text);
  }
  // Largest horizontal and vertical distance between two paths over their stations.
  static std::pair<double, double> worst(const CsvTable& a, const CsvTable& b) {
    double h = 0, v = 0;
    for (std::size_t r = 0; r < a.rows.size(); ++r) {
      h = std::max(h, std::hypot(a.num(r, "north") - b.num(r, "north"), a.num(r, "east") - b.num(r, "east")));
      v = std::max(v, std::abs(a.num(r, "tvd") - b.num(r, "tvd")));
    }
    return {h, v};
  }
};

TEST_F(SimulatedBuildWell, RawAndCorrectedPathsAgainstTheTrueOne) {
  TempDir dir;
  for (const bool ideal : {true, false}) {
    // the tool's own stand and table
    std::vector<std::string> stand{"simulate", "stand", "--seed", "5", "-o", dir.file("stand.csv")};
    if (ideal) stand.push_back("--ideal");
    ASSERT_EQ(run_plumb(stand).exit_code, 0);
    ASSERT_EQ(run_plumb({"calibrate", dir.file("stand.csv"), "-o", dir.file("table.json")}).exit_code, 0);
    auto args = well_args(ideal);
    args.insert(args.end(), {"-o", dir.file("well.csv")});
    ASSERT_EQ(run_plumb(args).exit_code, 0);
    const auto c = run_plumb({"correct", dir.file("table.json"), dir.file("well.csv"), "-o", dir.file("corr.csv")});
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const CsvTable log = parse_csv(read_file(dir.file("corr.csv")));
    ASSERT_EQ(log.rows.size(), 151u);
    const CsvTable t = parse_csv(read_file(path_of(dir, truth(dir, log), {}, "true.csv")));
    const CsvTable raw = parse_csv(read_file(path_of(dir, dir.file("corr.csv"), {"--use", "raw"}, "raw.csv")));
    const CsvTable corr = parse_csv(read_file(path_of(dir, dir.file("corr.csv"), {}, "corr_path.csv")));
    ASSERT_EQ(t.rows.size(), log.rows.size());
    EXPECT_NEAR(t.num(150, "tvd"), 1211.2, 0.05);  // the truth's own TD: 1500 m built to 60 deg
    const auto [raw_h, raw_v] = worst(raw, t);
    const auto [corr_h, corr_v] = worst(corr, t);
    std::cout << (ideal ? "ideal" : "default") << " tool: raw path within " << raw_h << " m horizontally, " << raw_v
              << " m in TVD; corrected within " << corr_h << " m, " << corr_v << " m\n";
    const double bound = ideal ? 0.01 : 0.5;
    EXPECT_LT(raw_h, bound);
    EXPECT_LT(raw_v, bound);
    EXPECT_LT(corr_h, bound);
    EXPECT_LT(corr_v, bound);
  }
}

}  // namespace
}  // namespace plumb
