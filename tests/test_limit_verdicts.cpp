// The limits as one verdict per inclination range (plumb/core/limits.hpp,
// limit_verdicts): the ranges of hand-built limits, and `plumb limits`
// printing them, one line each, for a simulated stand.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/core/limits.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

struct Expected {
  double from;
  std::optional<double> to;
  Verdict verdict;
};

void expect_ranges(const std::vector<InclinationVerdict>& got, const std::vector<Expected>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_DOUBLE_EQ(got[i].from_deg, want[i].from) << i;
    EXPECT_EQ(got[i].to_deg.has_value(), want[i].to.has_value()) << i;
    if (got[i].to_deg && want[i].to) EXPECT_DOUBLE_EQ(*got[i].to_deg, *want[i].to) << i;
    EXPECT_EQ(got[i].verdict, want[i].verdict) << i;
    EXPECT_FALSE(got[i].meaning.empty());
  }
}

MethodLimits limits(double lim, std::optional<double> min, std::optional<double> upper, std::string note = "") {
  MethodLimits l;
  l.inc_lim_deg = lim;
  l.inc_min_deg = min;
  l.inc_upper_deg = upper;
  l.inc_min_note = std::move(note);
  return l;
}

// The case: theta_min (0.0113) inside the dead zone (0.1643), eq. (8)
// failing again above 5.182: no range says two things.
TEST(LimitVerdicts, ThetaMinInsideTheDeadZoneGivesFourRanges) {
  expect_ranges(limit_verdicts(limits(0.1643, 0.0113, 5.182), 15.98), {{0, 0.1643, Verdict::dead_zone},
                                                                       {0.1643, 5.182, Verdict::helps},
                                                                       {5.182, 15.98, Verdict::below_noise},
                                                                       {15.98, std::nullopt, Verdict::beyond_stand}});
}

TEST(LimitVerdicts, ThetaMinAboveTheDeadZoneOpensARangeWithinTheNoise) {
  expect_ranges(limit_verdicts(limits(0.16, 0.5, std::nullopt), 16.0), {{0, 0.16, Verdict::dead_zone},
                                                                        {0.16, 0.5, Verdict::below_noise},
                                                                        {0.5, 16.0, Verdict::helps},
                                                                        {16.0, std::nullopt, Verdict::beyond_stand}});
}

TEST(LimitVerdicts, ATableBelowTheNoiseEverywhereNeverHelps) {
  const MethodLimits never = limits(0.16, std::nullopt, std::nullopt,
                                    "P_max never reaches 4 sigma_tf between 0.01 and 16 deg: the table's errors ...");
  expect_ranges(
      limit_verdicts(never, 16.0),
      {{0, 0.16, Verdict::dead_zone}, {0.16, 16.0, Verdict::below_noise}, {16.0, std::nullopt, Verdict::beyond_stand}});
  // P_max above 4 sigma_tf down to the bottom of the search: it helps everywhere above the dead zone.
  const MethodLimits always =
      limits(0.16, std::nullopt, std::nullopt, "P_max stays above 4 sigma_tf down to 0.01 deg, the bottom");
  expect_ranges(
      limit_verdicts(always, 16.0),
      {{0, 0.16, Verdict::dead_zone}, {0.16, 16.0, Verdict::helps}, {16.0, std::nullopt, Verdict::beyond_stand}});
}

// plumb limits: one line per range, in order, and none of the old lines that
// contradicted each other ("trustworthy from", "eq. (8) fails").
TEST(CliLimitVerdicts, LimitsPrintsOneVerdictPerRange) {
  test::TempDir dir;
  const std::string stand = dir.file("stand.csv"), table = dir.file("table.json");
  ASSERT_EQ(test::run_plumb({"simulate", "stand", "-o", stand}).exit_code, 0);
  ASSERT_EQ(test::run_plumb({"calibrate", stand, "-o", table}).exit_code, 0);
  const std::vector<std::string> args{"limits",         table, "--sigma", "1.274e-4,1.223e-4,1.211e-4",
                                      "--inc-accuracy", "0.15"};
  const auto r = test::run_plumb(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto json_args = args;
  json_args.push_back("--json");
  const auto j = nlohmann::json::parse(test::run_plumb(json_args).out);
  const double lim = j["inc_lim_deg"], upper = j["inc_upper_deg"];
  ASSERT_LT(j["inc_min_deg"].get<double>(), lim);  // the case
  const std::string expected = fmt::format(
      "verdict by inclination:\n"
      "  {:<20} dead zone: the inclination is within its own error",
      fmt::format("below {:.4g} deg", lim));
  EXPECT_EQ(r.out.rfind(expected, 0), 0u) << r.out;
  EXPECT_NE(r.out.find(fmt::format("  {:<20} correction helps: ", fmt::format("{:.4g} to {:.4g} deg", lim, upper))),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(fmt::format("{:.4g} to 15.98 deg", upper)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("  {:<20} beyond the stand: ", "above 15.98 deg")), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("trustworthy from"), std::string::npos);
  EXPECT_EQ(r.out.find("fails"), std::string::npos);
}

}  // namespace
}  // namespace plumb
