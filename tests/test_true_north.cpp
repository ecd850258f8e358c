// The well's site in angles and correct: the true azimuths (azimuth +
// declination, plumb/core/true_north.hpp) and the QC held to the field the
// model expects there, on the virtual tool logging in a field that is (or is
// not) the site's.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/geomagnetic.hpp>
#include <plumb/core/true_north.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

using test::CsvTable;
using test::parse_csv;
using test::read_file;
using test::run_plumb;
using test::TempDir;

TEST(TrueNorth, AddsTheDeclinationOnTheCircle) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  AnglesBlock b;
  b.azi_deg = {10.0, 355.0, nan, 0.0};
  true_azimuth_block(-12.5, b);
  ASSERT_EQ(b.azi_true_deg.size(), 4u);
  EXPECT_DOUBLE_EQ(b.azi_true_deg[0], 357.5);
  EXPECT_DOUBLE_EQ(b.azi_true_deg[1], 342.5);
  EXPECT_TRUE(std::isnan(b.azi_true_deg[2]));
  EXPECT_DOUBLE_EQ(b.azi_true_deg[3], 347.5);
  EXPECT_TRUE(b.azi_corr_true_deg.empty());  // not corrected
  b.azi_corr_deg = {350.0, 5.0, 1.0, nan};
  true_azimuth_block(20.0, b);
  EXPECT_DOUBLE_EQ(b.azi_corr_true_deg[0], 10.0);
  EXPECT_DOUBLE_EQ(b.azi_corr_true_deg[1], 25.0);
  EXPECT_TRUE(std::isnan(b.azi_corr_true_deg[3]));
  EXPECT_THROW(true_azimuth_block(nan, b), ParameterError);
}

// The site of the tests: 60 N 5 E at sea level, mid 2026.
const std::vector<std::string> kSite{"--lat", "60", "--lon", "5", "--date", "2026-06-01"};

std::vector<std::string> with_site(std::vector<std::string> args) {
  args.insert(args.end(), kSite.begin(), kSite.end());
  return args;
}

// The virtual tool's readings as a LAS log with its units stated (m/s2, nT).
std::string as_las(const CsvTable& t) {
  std::string out = "~V\nVERS. 2.0 :\nWRAP. NO :\n~W\nNULL. -999.25 :\n~C\nDEPT.M : depth\n";
  for (const char* c : {"gx", "gy", "gz"}) out += fmt::format("{}.M/S2 : accelerometer\n", c);
  for (const char* c : {"bx", "by", "bz"}) out += fmt::format("{}.NT : magnetometer\n", c);
  out += "~A\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    out += fmt::format("{} {} {} {} {} {} {}\n", t.rows[r][t.col("md")], t.rows[r][t.col("gx")], t.rows[r][t.col("gy")],
                       t.rows[r][t.col("gz")], t.rows[r][t.col("bx")], t.rows[r][t.col("by")], t.rows[r][t.col("bz")]);
  return out;
}

// A tool logging in a field of `field_nt` and `dip_deg` (an ideal sensor):
// its readings as LAS.
std::string logged_las(const TempDir& dir, double field_nt, double dip_deg) {
  auto s = run_plumb({"simulate", "sensor"});
  EXPECT_EQ(s.exit_code, 0) << s.err;
  auto sensor = nlohmann::json::parse(s.out);
  sensor["site"]["field_nT"] = field_nt;
  sensor["site"]["dip_deg"] = dip_deg;
  const std::string file = dir.write(fmt::format("sensor_{}.json", dip_deg), sensor.dump());
  const auto r = run_plumb({"simulate", "survey", "--ideal", "--sensor", file, "--length", "30", "--md-step", "3",
                            "--inc-from", "5", "--inc-to", "40"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir.write(fmt::format("log_{}.las", dip_deg), as_las(parse_csv(r.out)));
}

TEST(CliTrueNorth, AzimuthTrueIsMagneticPlusTheSitesDeclination) {
  TempDir dir;
  const auto f = run_plumb(with_site({"field", "--json"}));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const double declination = nlohmann::json::parse(f.out).at("declination_deg").get<double>();
  const auto sim = run_plumb({"simulate", "survey", "--length", "10", "--md-step", "1"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::string in = dir.write("log.csv", sim.out);
  for (const bool blocks : {true, false}) {  // the threaded CSV path, and the frame path (--average 2)
    std::vector<std::string> args{"angles", in, "-o", "-"};
    if (!blocks) args.insert(args.end(), {"--average", "2"});
    const auto r = run_plumb(with_site(args));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const CsvTable t = parse_csv(r.out);
    ASSERT_GT(t.rows.size(), 3u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
      double want = std::fmod(t.num(k, "azi_deg") + declination + 360.0, 360.0);
      EXPECT_NEAR(t.num(k, "azi_true_deg"), want, 0.0051) << k;  // both written to 4 decimals
    }
    EXPECT_NE(r.out.find(fmt::format("declination {:.2f} deg", declination)), std::string::npos);
  }
}

TEST(CliTrueNorth, QcHoldsTheLogToTheSitesField) {
  TempDir dir;
  const GeodeticPosition site{60, 5, 0};
  const MagneticElements e = magnetic_field(site, decimal_year({2026, 6, 1}));
  // Logged in the site's field: nothing flagged; |B| checked in the log's nT.
  const std::string good = logged_las(dir, e.total_nt, e.dip_deg);
  const auto ok = run_plumb(with_site({"angles", good, "-o", "-", "--format", "csv"}));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find(fmt::format("|B| {:.9g} +- 0.6 % (WMM-2025 in NT)", e.total_nt)), std::string::npos)
      << ok.out.substr(0, 2000);
  EXPECT_NE(ok.out.find("(WMM-2025), else dip_off"), std::string::npos);
  const CsvTable a = parse_csv(ok.out);
  for (std::size_t k = 0; k < a.rows.size(); ++k) EXPECT_EQ(a.rows[k][a.col("flags")], "ok") << k;
  // Logged in a field 1 deg steeper and 2 % stronger (a magnetised string):
  // every frame flagged.
  const std::string bad = logged_las(dir, e.total_nt * 1.02, e.dip_deg + 1.0);
  const auto off = run_plumb(with_site({"angles", bad, "-o", "-", "--format", "csv"}));
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const CsvTable b = parse_csv(off.out);
  for (std::size_t k = 0; k < b.rows.size(); ++k) EXPECT_EQ(b.rows[k][b.col("flags")], "btotal_off|dip_off") << k;
  // A CSV states no unit: the dip is checked, |B| is not, and a note says so.
  const auto sim = run_plumb({"simulate", "survey", "--ideal", "--length", "6", "--md-step", "3"});
  const auto csv = run_plumb(with_site({"angles", dir.write("plain.csv", sim.out), "-o", dir.file("out.csv")}));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_NE(csv.err.find("the magnetometer's unit is not stated"), std::string::npos) << csv.err;
  // A given --dip wins over the model's.
  const auto given =
      run_plumb(with_site({"angles", bad, "-o", "-", "--format", "csv", "--dip", fmt::format("{}", e.dip_deg + 1.0),
                           "--b-total", fmt::format("{}", e.total_nt * 1.02)}));
  ASSERT_EQ(given.exit_code, 0) << given.err;
  const CsvTable g = parse_csv(given.out);
  for (std::size_t k = 0; k < g.rows.size(); ++k) EXPECT_EQ(g.rows[k][g.col("flags")], "ok") << k;
}

TEST(CliTrueNorth, SiteFlagsGoTogether) {
  TempDir dir;
  const std::string in = dir.write("log.csv", run_plumb({"simulate", "survey", "--length", "4"}).out);
  const auto r = run_plumb({"angles", in, "--lat", "60", "--lon", "5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--lat, --lon and --date go together"), std::string::npos) << r.err;
  const auto old =
      run_plumb({"angles", in, "--lat", "60", "--lon", "5", "--date", "2020-01-01", "-o", dir.file("o.csv")});
  EXPECT_EQ(old.exit_code, 2);
  EXPECT_NE(old.err.find("--date: the date 2020.000 is outside WMM-2025"), std::string::npos) << old.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.csv")));
}

}  // namespace
}  // namespace plumb
