// The WMM2025 field (plumb/core/geomagnetic.hpp) against the model's official
// test values (tests/data/wmm/values.csv, the WMM2025 report's 100 points),
// the decimal-year convention and the refusals; `plumb field` end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/geomagnetic.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

struct TestValue {
  double year, alt_km, lat, lon, x, y, z, h, f, incl, decl;
};

// The WMM2025 rows of the file: dated 2025.0 and later (the earlier rows
// are WMM2015's and WMM2020's).
std::vector<TestValue> wmm2025_test_values() {
  const test::CsvTable t = test::parse_csv(test::read_file(PLUMB_WMM_TEST_VALUES));
  EXPECT_EQ(t.header,
            (std::vector<std::string>{"date", "alt", "lat", "lon", "x", "y", "z", "h", "f", "incl", "decl", "gv"}));
  std::vector<TestValue> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.num(r, "date") < 2025.0) continue;
    out.push_back({t.num(r, "date"), t.num(r, "alt"), t.num(r, "lat"), t.num(r, "lon"), t.num(r, "x"), t.num(r, "y"),
                   t.num(r, "z"), t.num(r, "h"), t.num(r, "f"), t.num(r, "incl"), t.num(r, "decl")});
  }
  return out;
}

TEST(Wmm2025, AllOfficialTestValuesWithinTheirPrintedPrecision) {
  const std::vector<TestValue> values = wmm2025_test_values();
  ASSERT_EQ(values.size(), 100u);
  double worst_nt = 0, worst_deg = 0;
  for (const TestValue& t : values) {
    const MagneticElements e = magnetic_field({t.lat, t.lon, t.alt_km * 1000.0}, t.year);
    SCOPED_TRACE(testing::Message() << t.year << " " << t.alt_km << " km " << t.lat << " " << t.lon);
    // The angles are printed to 0.01 deg: the model's value rounds to them.
    EXPECT_NEAR(e.declination_deg, t.decl, 0.005 + 1e-9);
    EXPECT_NEAR(e.dip_deg, t.incl, 0.005 + 1e-9);
    // The intensities: within 0.1 nT (the report's printed precision).
    for (auto [got, want] : {std::pair{e.north_nt, t.x}, std::pair{e.east_nt, t.y}, std::pair{e.down_nt, t.z},
                             std::pair{e.horizontal_nt, t.h}, std::pair{e.total_nt, t.f}}) {
      EXPECT_NEAR(got, want, 0.1);
      worst_nt = std::max(worst_nt, std::abs(got - want));
    }
    worst_deg = std::max({worst_deg, std::abs(e.declination_deg - t.decl), std::abs(e.dip_deg - t.incl)});
  }
  RecordProperty("worst_nt", std::to_string(worst_nt));
  RecordProperty("worst_deg", std::to_string(worst_deg));
  std::cout << "worst |diff|: " << worst_nt << " nT, " << worst_deg << " deg\n";
}

// The secular variation is the derivative of the field in time: against a
// central difference of the field itself, and the model's linear change
// (the field at epoch + 4.5 is the field at epoch + 4.5 x the variation).
TEST(Wmm2025, SecularVariationIsTheFieldsRateOfChange) {
  for (const GeodeticPosition where : {GeodeticPosition{45, -109, 1500}, GeodeticPosition{-33, 109, 0},
                                       GeodeticPosition{80, -96, 48000}, GeodeticPosition{0, 21, 0}}) {
    const double year = 2027.3, dt = 1e-3;
    const MagneticElements e = magnetic_field(where, year);
    const MagneticElements a = magnetic_field(where, year - dt), b = magnetic_field(where, year + dt);
    EXPECT_NEAR(e.north_nt_per_year, (b.north_nt - a.north_nt) / (2 * dt), 1e-6);
    EXPECT_NEAR(e.east_nt_per_year, (b.east_nt - a.east_nt) / (2 * dt), 1e-6);
    EXPECT_NEAR(e.down_nt_per_year, (b.down_nt - a.down_nt) / (2 * dt), 1e-6);
    EXPECT_NEAR(e.horizontal_nt_per_year, (b.horizontal_nt - a.horizontal_nt) / (2 * dt), 1e-4);
    EXPECT_NEAR(e.total_nt_per_year, (b.total_nt - a.total_nt) / (2 * dt), 1e-4);
    EXPECT_NEAR(e.declination_deg_per_year, (b.declination_deg - a.declination_deg) / (2 * dt), 1e-6);
    EXPECT_NEAR(e.dip_deg_per_year, (b.dip_deg - a.dip_deg) / (2 * dt), 1e-6);
    const MagneticElements start = magnetic_field(where, 2025.0), later = magnetic_field(where, 2029.5);
    EXPECT_NEAR(later.north_nt, start.north_nt + 4.5 * start.north_nt_per_year, 1e-6);
    EXPECT_NEAR(later.down_nt, start.down_nt + 4.5 * start.down_nt_per_year, 1e-6);
  }
}

TEST(Wmm2025, DecimalYearIsTheModelsConvention) {
  EXPECT_DOUBLE_EQ(decimal_year({2025, 1, 1}), 2025.0);
  EXPECT_DOUBLE_EQ(decimal_year({2025, 7, 2}), 2025.0 + 182.0 / 365.0);    // day 183 of 365
  EXPECT_DOUBLE_EQ(decimal_year({2028, 12, 31}), 2028.0 + 365.0 / 366.0);  // a leap year
  EXPECT_DOUBLE_EQ(decimal_year({2028, 3, 1}), 2028.0 + 60.0 / 366.0);
  const CalendarDate d = parse_calendar_date("2026-12-25");
  EXPECT_EQ(d.year, 2026);
  EXPECT_EQ(d.month, 12);
  EXPECT_EQ(d.day, 25);
  for (const char* bad : {"2026-02-29", "2026-13-01", "2026-00-10", "2026-1-5", "26-01-05", "2026/01/05", "2026-01-05x",
                          "", "abcd-ef-gh", "2026-04-31"})
    EXPECT_THROW(parse_calendar_date(bad), ParameterError) << bad;
  EXPECT_NO_THROW(parse_calendar_date("2028-02-29"));
}

TEST(Wmm2025, RefusesWhatTheModelDoesNotCover) {
  auto parameter = [](const GeodeticPosition& p, double year, bool allow = false) {
    try {
      magnetic_field(p, year, allow);
    } catch (const ParameterError& e) {
      return e.parameter();
    }
    return std::string();
  };
  EXPECT_EQ(parameter({90.5, 0, 0}, 2026), "lat_deg");
  EXPECT_EQ(parameter({-91, 0, 0}, 2026), "lat_deg");
  EXPECT_EQ(parameter({NAN, 0, 0}, 2026), "lat_deg");
  EXPECT_EQ(parameter({0, INFINITY, 0}, 2026), "lon_deg");
  EXPECT_EQ(parameter({0, 0, NAN}, 2026), "height_m");
  EXPECT_EQ(parameter({0, 0, 0}, 2024.99), "date");
  EXPECT_EQ(parameter({0, 0, 0}, 2030.01), "date");
  EXPECT_EQ(parameter({0, 0, -1500}, 2026), "height_m");
  EXPECT_EQ(parameter({0, 0, 0}, NAN, true), "date");
  EXPECT_EQ(parameter({90, 0, 0}, 2026), "");
  EXPECT_EQ(parameter({0, 0, 0}, 2030.0), "");
  EXPECT_EQ(parameter({0, 0, 0}, 2031, true), "");
  EXPECT_EQ(parameter({0, 0, -3000}, 2026, true), "");
  EXPECT_FALSE(outside_magnetic_model({0, 0, 0}, 2031).empty());
  EXPECT_TRUE(outside_magnetic_model({0, 0, 0}, 2026).empty());
}

using test::run_plumb;

TEST(CliField, JsonKeysAndTheOfficialValue) {
  // 2025.5 at 6 km, 36 S 137 W (the official table: D 20.28, I -52.11, F 41280.5 nT)
  const auto r =
      run_plumb({"field", "--lat", "-36", "--lon", "-137", "--height", "6000", "--date", "2025-07-02", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  // 2025-07-02 is 2025.4986, 0.0014 years before the table's 2025.5: within
  // the printed precision still
  EXPECT_NEAR(j.at("declination_deg").get<double>(), 20.28, 0.006);
  EXPECT_NEAR(j.at("dip_deg").get<double>(), -52.11, 0.006);
  EXPECT_NEAR(j.at("total_nt").get<double>(), 41280.5, 0.5);
  EXPECT_NEAR(j.at("horizontal_nt").get<double>(), 25353.2, 0.5);
  EXPECT_NEAR(j.at("vertical_nt").get<double>(), -32577.5, 0.5);
  const auto t = run_plumb({"field", "--lat", "-36", "--lon", "-137", "--height", "6000", "--date", "2025-07-02"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("declination     20.28 deg"), std::string::npos) << t.out;
}

TEST(CliField, BadInputIsOneLine) {
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases{
      {{"--lat", "91", "--lon", "0", "--date", "2026-01-01"}, "--lat: the latitude must be within [-90, 90]"},
      {{"--lat", "10", "--lon", "0", "--date", "2024-12-31"}, "--date: the date 2024.997 is outside WMM-2025"},
      {{"--lat", "10", "--lon", "0", "--date", "2026-02-30"}, "--date: 2026-02-30 is not a date"},
      {{"--lat", "10", "--lon", "0", "--date", "26-1-1"}, "--date: the date must be YYYY-MM-DD"},
      {{"--lat", "10", "--date", "2026-01-01"}, "--lon is required"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"field"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = run_plumb(args);
    EXPECT_EQ(r.exit_code, 2) << c.says;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("plumb: usage: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const auto w = run_plumb({"field", "--lat", "10", "--lon", "0", "--date", "2031-06-01", "--allow-outside-model"});
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(w.err.rfind("plumb: warning: the date 2031.414 is outside WMM-2025", 0), 0u) << w.err;
}

}  // namespace
}  // namespace plumb
