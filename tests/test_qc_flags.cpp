// The per-frame QC flags gtotal_off, btotal_off, dip_off (plumb/core/qc.hpp):
// frames of a tool oriented by rotation matrices (tests/forward_model.hpp),
// clean or with |G|, |B| or the dip perturbed, through the library and
// through `plumb angles` / `plumb correct` on both of their paths.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include <plumb/core/correction.hpp>
#include <plumb/core/frame_block.hpp>
#include <plumb/core/qc.hpp>

#include "cli_runner.hpp"
#include "forward_model.hpp"
#include "parameter_error.hpp"

namespace plumb {
namespace {

using test::run_plumb;
using test::TempDir;

constexpr double kG = 9.80665, kB = 50000.0, kDip = 67.5;
constexpr unsigned kG_off = unsigned(CorrectionFlag::gtotal_off), kB_off = unsigned(CorrectionFlag::btotal_off),
                   kDip_off = unsigned(CorrectionFlag::dip_off);

// One frame of the forward model: |G| g, a field of |B| b and dip `dip`.
struct Case {
  double g, b, dip;
  unsigned expected;  // the QC bits with the default tolerances
};

// Perturbations inside and outside the default tolerances (0.6 %, 0.6 %, 0.45 deg).
const std::vector<Case> kCases{
    {kG, kB, kDip, 0},
    {kG * 1.005, kB, kDip, 0},
    {kG * 0.995, kB * 1.005, kDip - 0.4, 0},
    {kG * 1.007, kB, kDip, kG_off},
    {kG * 0.99, kB, kDip, kG_off},
    {kG, kB * 1.01, kDip, kB_off},
    {kG, kB * 0.99, kDip, kB_off},
    {kG, kB, kDip + 0.5, kDip_off},
    {kG, kB, kDip - 1.0, kDip_off},
    {kG * 1.02, kB * 0.98, kDip + 3, kG_off | kB_off | kDip_off},
};

FrameQc expectations() {
  FrameQc qc;
  qc.g_total = kG;
  qc.b_total = kB;
  qc.dip_deg = kDip;
  return qc;
}

// Each case at several orientations near vertical and far from it.
TriadBlock frames(std::vector<unsigned>* expected) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> inc(0.05, 120.0), ang(0.0, 360.0);
  TriadBlock b;
  for (int k = 0; k < 20; ++k)
    for (const Case& c : kCases) {
      const test::Orientation o{inc(rng), ang(rng), ang(rng)};
      const auto g = test::gravity_reading(o, c.g);
      const auto m = test::magnetic_reading(o, c.dip, c.b);
      b.gx.push_back(g.x());
      b.gy.push_back(g.y());
      b.gz.push_back(g.z());
      b.bx.push_back(m.x());
      b.by.push_back(m.y());
      b.bz.push_back(m.z());
      if (expected) expected->push_back(c.expected);
    }
  return b;
}

TEST(QcFlags, DipFromTheTriadsIsTheForwardModelsDip) {
  const TriadBlock in = frames(nullptr);
  AnglesBlock out;
  station_angles_block(in, out);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Case& c = kCases[i % kCases.size()];
    EXPECT_NEAR(out.dip_deg[i], c.dip, 1e-9) << i;
    EXPECT_NEAR(out.g_total[i], c.g, 1e-12 * c.g) << i;
    EXPECT_NEAR(out.b_total[i], c.b, 1e-12 * c.b) << i;
  }
}

TEST(QcFlags, PerturbedFramesAreFlaggedCleanOnesNot) {
  std::vector<unsigned> expected;
  const TriadBlock in = frames(&expected);
  AnglesBlock out;
  station_angles_block(in, out);
  const std::vector<unsigned> before = out.flags;
  apply_qc(expectations(), out);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out.flags[i], before[i] | expected[i]) << i;
  // Without expectations nothing is flagged; each check alone flags its own.
  AnglesBlock none = out;
  none.flags = before;
  apply_qc(FrameQc{}, none);
  EXPECT_EQ(none.flags, before);
  FrameQc dip_only;
  dip_only.dip_deg = kDip;
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(qc_flags(dip_only, out.g_total[i], out.b_total[i], out.dip_deg[i]), expected[i] & kDip_off) << i;
}

TEST(QcFlags, TolerancesAreRelativeAndNotComputedIsNotOff) {
  FrameQc qc = expectations();
  qc.g_tol = 0.02;
  qc.dip_tol_deg = 0.1;
  EXPECT_EQ(qc_flags(qc, kG * 1.019, kB, kDip), 0u);
  EXPECT_EQ(qc_flags(qc, kG * 1.021, kB, kDip), kG_off);
  EXPECT_EQ(qc_flags(qc, kG, kB, kDip + 0.11), kDip_off);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(qc_flags(qc, nan, nan, nan), 0u);  // no magnetometer, a NULL input: not computed, not flagged
  EXPECT_EQ(qc_flags(qc, kG * 2, nan, nan), kG_off);
}

TEST(QcFlags, OutOfRangeExpectationsAreParameterErrors) {
  auto refused = [](auto change, const char* parameter) {
    FrameQc qc = expectations();
    change(qc);
    test::expect_parameter_error([&] { validate(qc); }, parameter);
  };
  refused([](FrameQc& q) { q.g_total = 0.0; }, "g_total");
  refused([](FrameQc& q) { q.b_total = std::numeric_limits<double>::infinity(); }, "b_total");
  refused([](FrameQc& q) { q.dip_deg = 91.0; }, "dip_deg");
  refused([](FrameQc& q) { q.g_tol = 0.0; }, "g_tol");
  refused([](FrameQc& q) { q.b_tol = 1.0; }, "b_tol");
  refused([](FrameQc& q) { q.dip_tol_deg = -1.0; }, "dip_tol_deg");
  validate(expectations());
}

// ---------------------------------------------------------------- the CLI

std::string forward_csv(std::vector<unsigned>* expected) {
  const TriadBlock b = frames(expected);
  std::string text = "gx,gy,gz,bx,by,bz\n";
  for (std::size_t i = 0; i < b.size(); ++i)
    text += fmt::format("{},{},{},{},{},{}\n", b.gx[i], b.gy[i], b.gz[i], b.bx[i], b.by[i], b.bz[i]);
  return text;
}

// The flags column of a CSV output, as numbers (the words of correction_flags).
std::vector<unsigned> flag_bits(const std::string& csv) {
  const test::CsvTable t = test::parse_csv(csv);
  std::vector<unsigned> out;
  for (const auto& row : t.rows) {
    unsigned bits = 0;
    std::string words = row[t.col("flags")];
    for (const CorrectionFlagInfo& f : correction_flags) {
      const std::string w = f.word;
      for (std::size_t at = 0; (at = words.find(w, at)) != std::string::npos; at += w.size()) {
        const bool starts = at == 0 || words[at - 1] == '|';
        const bool ends = at + w.size() == words.size() || words[at + w.size()] == '|';
        if (starts && ends) bits |= unsigned(f.flag);
      }
    }
    out.push_back(bits);
  }
  return out;
}

// The FLAG curve of a LAS output.
std::vector<unsigned> las_flags(const std::string& las) {
  std::vector<unsigned> out;
  const auto data = las.find("~A");
  std::size_t pos = las.find('\n', data) + 1;
  while (pos < las.size()) {
    const std::size_t end = las.find('\n', pos);
    const std::string line = las.substr(pos, end - pos);
    pos = end == std::string::npos ? las.size() : end + 1;
    std::vector<std::string> f;
    for (std::size_t a = 0, b; a < line.size(); a = b) {
      a = line.find_first_not_of(' ', a);
      if (a == std::string::npos) break;
      b = line.find(' ', a);
      if (b == std::string::npos) b = line.size();
      f.push_back(line.substr(a, b - a));
    }
    if (!f.empty()) out.push_back(static_cast<unsigned>(std::stoul(f.back())));
  }
  return out;
}

TEST(CliQcFlags, AnglesFlagsTheSameRowsOnBothPaths) {
  TempDir dir;
  std::vector<unsigned> expected;
  const std::string in = dir.write("in.csv", forward_csv(&expected));
  const std::vector<std::string> qc{"--g-total", fmt::format("{}", kG),  "--b-total", fmt::format("{}", kB),
                                    "--dip",     fmt::format("{}", kDip)};
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), qc.begin(), qc.end());
    return a;
  };
  const auto blocks = run_plumb(args({"angles", in, "-o", "-", "--threads", "2"}));
  ASSERT_EQ(blocks.exit_code, 0) << blocks.err;
  EXPECT_NE(blocks.out.find("# QC: |G| 9.80665 +- 0.6 % (--g-total), else gtotal_off; |B| 50000 +- 0.6 %, else "
                            "btotal_off; dip 67.5 +- 0.45 deg, else dip_off\n"),
            std::string::npos)
      << blocks.out.substr(0, 300);
  EXPECT_EQ(flag_bits(blocks.out), expected);
  // The frame-by-frame path: a LAS output of the same rows.
  const auto las = run_plumb(args({"angles", in, "-o", "-", "--format", "las"}));
  ASSERT_EQ(las.exit_code, 0) << las.err;
  EXPECT_EQ(las_flags(las.out), expected);
  EXPECT_NE(las.out.find("1024 dip_off: the magnetic dip outside the tolerance"), std::string::npos);
  // Without expectations: no QC flag, and the header says so once.
  const auto plain = run_plumb({"angles", in, "-o", "-"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out.find("# QC:"), std::string::npos);
  const std::string not_applied = "# QC not applied (no expected field given: --g-total, --b-total, --dip)\n";
  const auto once = plain.out.find(not_applied);
  EXPECT_NE(once, std::string::npos) << plain.out.substr(0, 300);
  EXPECT_EQ(plain.out.find(not_applied, once + 1), std::string::npos);
  EXPECT_EQ(flag_bits(plain.out), std::vector<unsigned>(expected.size(), 0u));
  // A tolerance out of range is a usage error naming its flag.
  const auto bad = run_plumb(args({"angles", in, "-o", "-", "--dip-tol", "0"}));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("plumb: usage: --dip-tol: ", 0), 0u) << bad.err;
}

TEST(CliQcFlags, CorrectHoldsGravityToTheTablesStand) {
  TempDir dir;
  const std::string stand = dir.file("stand.csv"), table = dir.file("table.json");
  ASSERT_EQ(run_plumb({"simulate", "stand", "-o", stand}).exit_code, 0);
  ASSERT_EQ(run_plumb({"calibrate", stand, "-o", table}).exit_code, 0);
  // The simulated site's gravity is 9.81 m/s^2 (docs/simulator.md); its stand's mean |G| is about that.
  std::vector<unsigned> expected;
  std::string text = "gx,gy,gz,bx,by,bz\n";
  for (const double g : {9.81, 9.80, 9.90, 9.70}) {
    const auto r = test::gravity_reading({3.0, 40.0, 10.0}, g);
    const auto m = test::magnetic_reading({3.0, 40.0, 10.0}, kDip, kB);
    text += fmt::format("{},{},{},{},{},{}\n", r.x(), r.y(), r.z(), m.x(), m.y(), m.z());
    expected.push_back(std::abs(g - 9.81) > 0.05 ? kG_off : 0u);
  }
  const std::string in = dir.write("in.csv", text);
  const auto blocks = run_plumb({"correct", table, in, "-o", "-", "--g-total", "stand"});
  ASSERT_EQ(blocks.exit_code, 0) << blocks.err;
  EXPECT_NE(blocks.out.find("(the stand of " + table + "), else gtotal_off\n"), std::string::npos) << blocks.out;
  std::vector<unsigned> got = flag_bits(blocks.out);
  for (auto& f : got) f &= kG_off | kB_off | kDip_off;
  EXPECT_EQ(got, expected);
  // The frame-by-frame path (--smooth) flags the same rows, with the site's dip too.
  const auto rows = run_plumb({"correct", table, in, "-o", "-", "--smooth", "3", "--dip", "70", "--g-total", "stand"});
  ASSERT_EQ(rows.exit_code, 0) << rows.err;
  got = flag_bits(rows.out);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i] & (kG_off | kDip_off), expected[i] | kDip_off) << i;
  // --g-total overrides the stand.
  const auto given = run_plumb({"correct", table, in, "-o", "-", "--g-total", "9.9"});
  ASSERT_EQ(given.exit_code, 0) << given.err;
  got = flag_bits(given.out);
  EXPECT_EQ(got[2] & kG_off, 0u);
  EXPECT_EQ(got[0] & kG_off, kG_off);
  // Without --g-total nothing is expected: the readings' unit is free (a log in g, a stand in m/s^2).
  const auto plain = run_plumb({"correct", table, in, "-o", "-"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out.find("# QC:"), std::string::npos);
  EXPECT_NE(plain.out.find("# QC not applied (no expected field given"), std::string::npos);
  for (unsigned f : flag_bits(plain.out)) EXPECT_EQ(f & kG_off, 0u);
  // `stand` needs a table, and a table that records the stand's |G|.
  const auto angles = run_plumb({"angles", in, "-o", "-", "--g-total", "stand"});
  EXPECT_EQ(angles.exit_code, 2) << angles.err;
  nlohmann::json old = nlohmann::json::parse(test::read_file(table));
  old["made"].erase("stand_g_total");
  old["made"].erase("content_sha256");
  const std::string old_table = dir.write("old.json", old.dump());
  const auto older = run_plumb({"correct", old_table, in, "-o", "-", "--g-total", "stand"});
  EXPECT_EQ(older.exit_code, 1);
  EXPECT_NE(older.err.find("plumb: error: " + old_table + ": the table records no stand |G|"), std::string::npos)
      << older.err;
}

// The summary line on stderr ("plumb: note: IN: N rows: ..."): the counts
// the forward model's perturbations give, on the CSV block path, the frame
// path (CSV in, LAS out) and the LAS block path (LAS in and out).
TEST(CliQcFlags, TheSummaryLineCountsTheFlaggedRows) {
  TempDir dir;
  std::vector<unsigned> expected;
  const std::string in = dir.write("in.csv", forward_csv(&expected));
  const auto flagged = static_cast<std::size_t>(std::count_if(expected.begin(), expected.end(), [](unsigned f) { return f != 0; }));
  ASSERT_EQ(expected.size(), 200u);
  ASSERT_EQ(flagged, 140u);  // 7 of the 10 cases, 20 orientations each
  const std::vector<std::string> qc{"--g-total", fmt::format("{}", kG), "--b-total", fmt::format("{}", kB), "--dip",
                                    fmt::format("{}", kDip)};
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), qc.begin(), qc.end());
    return a;
  };
  const std::string line = fmt::format(
      "plumb: note: {{}}: 200 rows: 0 without a toolface (vertical), 0 without an azimuth (no magnetometer), {} "
      "flagged by QC\n",
      flagged);
  const auto blocks = run_plumb(args({"angles", in, "-o", "-", "--threads", "2"}));
  ASSERT_EQ(blocks.exit_code, 0) << blocks.err;
  EXPECT_NE(blocks.err.find(fmt::format(fmt::runtime(line), in)), std::string::npos) << blocks.err;
  const std::string las = dir.file("out.las");
  const auto frames = run_plumb(args({"angles", in, "-o", las}));
  ASSERT_EQ(frames.exit_code, 0) << frames.err;
  EXPECT_NE(frames.err.find(fmt::format(fmt::runtime(line), in)), std::string::npos) << frames.err;
  const auto las_blocks = run_plumb(args({"angles", las, "-o", "-", "--suffix", "_2", "--threads", "2"}));
  ASSERT_EQ(las_blocks.exit_code, 0) << las_blocks.err;
  EXPECT_NE(las_blocks.err.find(fmt::format(fmt::runtime(line), las)), std::string::npos) << las_blocks.err;
  // Without expectations the line says QC was not applied.
  const auto plain = run_plumb({"angles", in, "-o", "-"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.err.find(": 200 rows: 0 without a toolface (vertical), 0 without an azimuth (no magnetometer), "
                           "QC not applied (no expected field given)\n"),
            std::string::npos)
      << plain.err;
}

// correct's summary: each count is the number of rows whose flags column
// holds that word.
TEST(CliQcFlags, CorrectsSummaryLineCountsItsFlagsColumn) {
  TempDir dir;
  const std::string stand = dir.file("stand.csv"), table = dir.file("table.json"), survey = dir.file("survey.csv");
  ASSERT_EQ(run_plumb({"simulate", "stand", "-o", stand}).exit_code, 0);
  ASSERT_EQ(run_plumb({"calibrate", stand, "-o", table, "--sigma", "1.274e-4,1.223e-4,1.211e-4", "--inc-accuracy",
                       "0.15"})
                .exit_code,
            0);
  // Inclinations from the dead zone to far above the stand.
  std::string text = "gx,gy,gz,bx,by,bz\n";
  for (const double inc : {0.05, 0.1, 0.3, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0, 60.0})
    for (const double tf : {10.0, 130.0, 250.0}) {
      const auto g = test::gravity_reading({inc, tf, 10.0}, kG * (inc == 2.0 ? 1.02 : 1.0));
      const auto m = test::magnetic_reading({inc, tf, 10.0}, kDip, kB);
      text += fmt::format("{},{},{},{},{},{}\n", g.x(), g.y(), g.z(), m.x(), m.y(), m.z());
    }
  const std::string in = dir.write("in.csv", text);
  const auto r = run_plumb({"correct", table, in, "-o", "-", "--g-total", fmt::format("{}", kG)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<unsigned> bits = flag_bits(r.out);
  ASSERT_EQ(bits.size(), 30u);
  const auto with = [&](CorrectionFlag f) {
    return std::count_if(bits.begin(), bits.end(), [&](unsigned b) { return (b & unsigned(f)) != 0; });
  };
  const std::string line =
      fmt::format("plumb: note: {}: 30 rows: {} corrected, {} extrapolated below the lowest row, {} passed through, {} "
                  "in the dead zone, {} beyond the stand, {} flagged by QC\n",
                  in, with(CorrectionFlag::corrected), with(CorrectionFlag::extrapolated),
                  with(CorrectionFlag::passed_through), with(CorrectionFlag::dead_zone),
                  with(CorrectionFlag::beyond_stand), with(CorrectionFlag::gtotal_off));
  EXPECT_NE(r.err.find(line), std::string::npos) << r.err << "\nexpected: " << line;
  // Every kind is there: the counts are not all zero by accident.
  EXPECT_EQ(with(CorrectionFlag::gtotal_off), 3);
  EXPECT_GT(with(CorrectionFlag::corrected), 0);
  EXPECT_GT(with(CorrectionFlag::dead_zone), 0);
  EXPECT_GT(with(CorrectionFlag::beyond_stand), 0);
}

}  // namespace
}  // namespace plumb
