// The whole chain on the virtual tool, as a calibration lab runs it: a
// tumble (plumb simulate tumble) fitted by plumb base, a stand calibrated on
// the base-calibrated readings (calibrate --base, recorded in the table),
// then check positions from near vertical to 89 deg evaluated (evaluate
// applies the table's base calibration): every angle within 1.25x of its
// noise limit (the error the check readings' own noise leaves: their clean,
// noise-free twins) in every band, for the default and the large_residual
// sensor, two seeds each (the outside_model sensor within 1.4x). The toolface is compared after the one constant
// no tumble can observe, the roll zero (docs/base.md): the mean toolface
// error of the positions from 16 deg up, which the stand's correction does
// not reference, is taken out of them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

using test::run_plumb;
using test::TempDir;

const std::string sensors_dir = PLUMB_SENSORS_DIR;

struct Band {
  double inc = 0, tf = 0, azi = 0, inc_lim = 0, tf_lim = 0, azi_lim = 0;
  std::size_t n = 0;
};

void run_ok(const std::vector<std::string>& args) {
  const auto r = run_plumb(args);
  ASSERT_EQ(r.exit_code, 0) << args[0] << " " << args[1] << ": " << r.err;
}

/// Per nominal inclination, the mean |error| of the base + stand corrected
/// angles and of the noise limit, from evaluate's positions file.
std::map<long, Band> chain(const std::string& sensor, int seed, const TempDir& dir, bool with_base) {
  const std::string s = sensors_dir + "/" + sensor + ".json";
  const auto f = [&](const std::string& n) { return dir.file(fmt::format("{}{}{}", sensor, seed, n)); };
  run_ok({"simulate", "tumble", "--sensor", s, "-o", f("shots.csv"), "--seed", std::to_string(seed * 10)});
  run_ok({"base", f("shots.csv"), "-o", f("base.json")});
  run_ok({"simulate", "stand", "--sensor", s, "-o", f("stand.csv"), "--seed", std::to_string(seed * 10 + 1)});
  run_ok({"simulate", "check", "--sensor", s, "-o", f("check.csv"), "--seed", std::to_string(seed * 10 + 2), "--incs",
          "0.1,0.3,1,3,7,12,16,30,60,89", "--azimuths", "15,45,75,105,135,165,195,225,255,285,315,345"});
  std::vector<std::string> cal{"calibrate", f("stand.csv"), "-o", f("table.json")};
  if (with_base) cal.insert(cal.end(), {"--base", f("base.json")});
  run_ok(cal);
  run_ok({"evaluate", f("table.json"), f("check.csv"), "-o", f("positions.csv")});
  const auto t = test::parse_csv(test::read_file(f("positions.csv")));
  // the roll zero: one constant of the toolface from 16 deg up
  double c = 0;
  std::size_t nc = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (t.num(i, "set_inc") >= 15.0) {
      c += t.num(i, "dtf_corr_deg");
      ++nc;
    }
  c /= double(nc);
  std::map<long, Band> bands;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    Band& b = bands[std::lround(t.num(i, "set_inc"))];
    const double roll_zero = t.num(i, "set_inc") >= 15.0 ? c : 0.0;
    b.inc += std::abs(t.num(i, "dinc_corr_deg"));
    b.tf += std::abs(t.num(i, "dtf_corr_deg") - roll_zero);
    b.azi += std::abs(t.num(i, "dazi_corr_deg"));
    b.inc_lim += std::abs(t.num(i, "dinc_clean_deg"));
    b.tf_lim += std::abs(t.num(i, "dtf_clean_deg"));
    b.azi_lim += std::abs(t.num(i, "dazi_clean_deg"));
    ++b.n;
  }
  return bands;
}

TEST(BaseAndStandChain, EveryAngleWithinAQuarterOfItsNoiseLimit) {
  TempDir dir;
  // outside_model's transverse nonlinearity (5 % at full scale) is fitted by
  // the quadratic-cubic model the cross-validation chooses, but not wholly:
  // its bound is 1.4 (measured: 1.33 at worst)
  const std::map<std::string, double> bound{{"default", 1.25}, {"large_residual", 1.25}, {"outside_model", 1.4}};
  for (const auto& [sensor, limit] : bound)
    for (int seed = 1; seed <= 2; ++seed) {
      const auto with = chain(sensor, seed, dir, true);
      const auto without = chain(sensor, seed, dir, false);
      for (const auto& [inc, b] : with) {
        const auto& w = without.at(inc);
        const double ri = b.inc / b.inc_lim, rt = b.tf / b.tf_lim, ra = b.azi / b.azi_lim;
        std::cout << fmt::format(
            "{} seed {} inc {:>2}: base + stand {:.3f} {:.3f} {:.3f} x limit (stand alone "
            "{:.3f} {:.3f} {:.3f})\n",
            sensor, seed, inc, ri, rt, ra, w.inc / w.inc_lim, w.tf / w.tf_lim, w.azi / w.azi_lim);
        EXPECT_LE(ri, limit) << sensor << " " << seed << " inc " << inc;
        EXPECT_LE(rt, limit) << sensor << " " << seed << " inc " << inc;
        EXPECT_LE(ra, limit) << sensor << " " << seed << " inc " << inc;
      }
    }
}

}  // namespace
}  // namespace plumb

namespace plumb {
namespace {

// noise --base: the stationary record's samples base-calibrated first. The
// calibration of a well-made tool is near the identity (scale 1 +- 5e-4), so
// the normalized sigmas move by less than 1 %; a BASE.json fitted under
// another axis mapping is refused (noise reads gx..bz as they stand).
TEST(BaseAndStandChain, NoiseOfTheCalibratedReadings) {
  TempDir dir;
  run_ok({"simulate", "tumble", "-o", dir.file("shots.csv"), "--seed", "3"});
  run_ok({"base", dir.file("shots.csv"), "-o", dir.file("base.json")});
  run_ok({"simulate", "stationary", "-o", dir.file("rec.csv"), "--duration", "400", "--seed", "4"});
  const auto raw = run_plumb({"noise", dir.file("rec.csv"), "--json"});
  const auto cal = run_plumb({"noise", dir.file("rec.csv"), "--json", "--base", dir.file("base.json")});
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  const auto jr = nlohmann::json::parse(raw.out), jc = nlohmann::json::parse(cal.out);
  for (int k = 0; k < 3; ++k) {
    const double sr = jr["accelerometer"]["axes"][k]["sigma"].get<double>();
    const double sc = jc["accelerometer"]["axes"][k]["sigma"].get<double>();
    EXPECT_NEAR(sc / sr, 1.0, 0.01) << k;
    EXPECT_NE(sc, sr) << k;  // the calibration was applied
  }
  run_ok({"base", dir.file("shots.csv"), "-o", dir.file("swapped.json"), "--axes",
          "gx=gy,gy=gx,gz=-gz,bx=by,by=bx,bz=-bz"});
  const auto r = run_plumb({"noise", dir.file("rec.csv"), "--base", dir.file("swapped.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("axis mapping"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace plumb
