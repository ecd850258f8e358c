// `plumb angles` end to end, as a user runs it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <sstream>

#include <plumb/core/angles.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>

#include "cli_runner.hpp"
#include "forward_model.hpp"

namespace plumb {
namespace {

using test::run_plumb;
using test::TempDir;

constexpr double kTolDeg = 1e-9;

using Table = test::CsvTable;
const auto parse = test::parse_csv;

TEST(CliAngles, ForwardModelFileRoundTripsThroughTheCommandLine) {
  TempDir dir;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> inc(0.01, 179.99), ang(0.0, 360.0);
  std::string text = "station,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi,comment,set_mtf\n";
  for (int i = 0; i < 500; ++i) {
    const test::Orientation o{inc(rng), ang(rng), ang(rng)};
    const auto g = test::gravity_reading(o, 9.80665);
    const auto b = test::magnetic_reading(o, 71.5, 52000.0);
    // The magnetic toolface of +y from the rotation: the turn from north's
    // transverse part to +y about +z.
    const Eigen::Vector3d north = test::body_to_earth(o).transpose() * Eigen::Vector3d::UnitX();
    const double mtf = std::atan2(north.x(), north.y()) * 180 / std::numbers::pi;
    text += fmt::format("S{},{},{},{},{},{},{},{},{},{},\"keep, me\",{}\n", i, g.x(), g.y(), g.z(), b.x(), b.y(), b.z(),
                        o.inc_deg, o.tf_deg, o.azi_deg, mtf);
  }
  const auto in = dir.write("in.csv", text);
  const auto out = dir.file("out.csv");
  const auto r = run_plumb({"angles", in, "-o", out, "--digits", "12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const auto t = parse(test::read_file(out));
  ASSERT_EQ(t.rows.size(), 500u);
  EXPECT_EQ(t.header.back(), "flags");
  EXPECT_EQ(t.header[10], "comment");  // pass-through columns stay in place
  for (const auto& row : t.rows) {
    auto num = [&](const char* c) { return *csv::parse_number(row[t.col(c)]); };
    EXPECT_NEAR(num("inc_deg"), num("set_inc"), kTolDeg);
    EXPECT_NEAR(wrap_180(num("tf_deg") - num("set_tf")), 0.0, kTolDeg);
    EXPECT_NEAR(wrap_180(num("azi_deg") - num("set_azi")), 0.0, kTolDeg);
    EXPECT_NEAR(num("gtotal"), 9.80665, 1e-12);
    EXPECT_NEAR(num("btotal"), 52000.0, 1e-8);
    EXPECT_NEAR(num("dip_deg"), 71.5, kTolDeg);
    EXPECT_NEAR(wrap_180(num("gtf_deg") - (num("set_tf") + 180)), 0.0, kTolDeg);
    EXPECT_NEAR(wrap_180(num("mtf_deg") - num("set_mtf")), 0.0, kTolDeg);
    EXPECT_EQ(row[t.col("tf_ref_deg")], row[t.col(num("set_inc") < 5 ? "mtf_deg" : "gtf_deg")]);
    EXPECT_EQ(row[t.col("comment")], "keep, me");
    EXPECT_EQ(row[t.col("flags")], "ok");
  }
}

TEST(CliAngles, TheToolfaceSwitchChoosesTheMagneticToolfaceBelowItAndTheGravityToolfaceFromIt) {
  const std::string text = "gx,gy,gz,bx,by,bz\n0.01,0.02,1,0.3,0.1,0.9\n0.2,0.1,0.97,0.3,0.1,0.9\n";
  for (const char* sw : {"0", "3", "180"}) {
    const auto r = run_plumb({"angles", "-", "--tf-switch", sw}, text);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto t = parse(r.out);
    ASSERT_EQ(t.rows.size(), 2u);
    for (const auto& row : t.rows) {
      const double inc = *csv::parse_number(row[t.col("inc_deg")]);
      EXPECT_EQ(row[t.col("tf_ref_deg")], row[t.col(inc < std::stod(sw) ? "mtf_deg" : "gtf_deg")]) << sw;
    }
  }
  const auto bad = run_plumb({"angles", "-", "--tf-switch", "-1"}, text);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--tf-switch"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty());
}

TEST(CliAngles, StdinToStdoutAndVerticalIsFlagged) {
  const auto r = run_plumb({"angles", "-"}, "gx,gy,gz\n0,0,1\n1,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = parse(r.out);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][t.col("tf_deg")], "");
  EXPECT_EQ(t.rows[0][t.col("flags")], "vertical|no_magnetic");
  EXPECT_EQ(t.rows[1][t.col("inc_deg")], "90.000000");  // --digits 6 by default
  EXPECT_EQ(t.rows[1][t.col("tf_deg")], "90.000000");
}

TEST(CliAngles, AverageNeverCrossesAStation) {
  const auto r = run_plumb({"angles", "-", "--average", "3"},
                           "station,gx,gy,gz\nA,0.1,0,1\nA,0.3,0,1\nB,0,0.2,1\nB,0,0.2,1\nB,0,0.2,1\nB,0,0.4,1\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = parse(r.out);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][t.col("n_avg")], "2");
  EXPECT_EQ(t.rows[0][t.col("gx")], "0.2");
  EXPECT_EQ(t.rows[1][t.col("n_avg")], "3");
  EXPECT_EQ(t.rows[2][t.col("n_avg")], "1");
  EXPECT_EQ(t.rows[2][t.col("station")], "B");
}

TEST(CliAngles, AxisMappingTurnsVendorColumnsIntoToolFrame) {
  // A vendor whose x is our -y and whose y is our x.
  const test::Orientation o{3.0, 40.0, 120.0};
  const auto g = test::gravity_reading(o);
  const auto b = test::magnetic_reading(o, 60.0);
  const std::string text =
      fmt::format("Ax,Ay,Az,Mx,My,Mz\n{},{},{},{},{},{}\n", g.y(), -g.x(), g.z(), b.y(), -b.x(), b.z());
  const auto r = run_plumb({"angles", "-", "--axes", "gx=-Ay,gy=Ax,gz=Az,bx=-My,by=Mx,bz=Mz"}, text);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = parse(r.out);
  EXPECT_NEAR(*csv::parse_number(t.rows[0][t.col("tf_deg")]), 40.0, kTolDeg);
  EXPECT_NEAR(*csv::parse_number(t.rows[0][t.col("azi_deg")]), 120.0, kTolDeg);
}

struct BadInput {
  const char* name;
  const char* text;
  const char* message;  // the whole stderr line after "plumb: error: FILE"
};

class CliAnglesBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliAnglesBadInput, ExitsOneWithOneLineAndLeavesNoOutput) {
  TempDir dir;
  const auto in = dir.write("in.csv", GetParam().text);
  const auto out = dir.file("out.csv");
  const auto r = run_plumb({"angles", in, "-o", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + in + GetParam().message + "\n");
  EXPECT_EQ(test::list_dir(dir.path()), std::vector<std::string>{"in.csv"}) << "no output, no temporary file";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliAnglesBadInput,
    ::testing::Values(BadInput{"MissingColumn", "gx,gy\n1,2\n", ":1: missing required column 'gz'"},
                      BadInput{"TextInNumber", "gx,gy,gz\n0,0,1\n0,x1,1\n",
                               ":3: column 'gy': 'x1' is not a finite number"},
                      BadInput{"NaN", "gx,gy,gz\n0,0,1\n0,0,NaN\n", ":3: column 'gz': 'NaN' is not a finite number"},
                      BadInput{"Inf", "gx,gy,gz\n-inf,0,1\n", ":2: column 'gx': '-inf' is not a finite number"},
                      BadInput{"ShortRow", "gx,gy,gz\n0,0,1\n0,1\n",
                               ":3: row has 2 fields, the header has 3: column 'gz' is missing"},
                      BadInput{"EmptyFile", "", ": empty file: expected a header row"},
                      BadInput{"HeaderOnly", "gx,gy,gz\n", ":1: header only: the file has no data rows"},
                      BadInput{"ZeroVector", "gx,gy,gz\n0,0,1\n0,0,0\n",
                               ":3: gravity reading (0, 0, 0) has zero length: no direction"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CliAngles, UsageErrorsExitTwoAndHelpExitsZero) {
  EXPECT_EQ(run_plumb({"angles"}).exit_code, 2);
  EXPECT_EQ(run_plumb({"angles", "-", "--average", "0"}, "gx,gy,gz\n0,0,1\n").exit_code, 2);
  EXPECT_EQ(run_plumb({"angles", "-", "--axes", "gq=x"}, "gx,gy,gz\n0,0,1\n").exit_code, 2);
  EXPECT_EQ(run_plumb({"no-such-command"}).exit_code, 2);
  const auto help = run_plumb({"angles", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("inc_deg"), std::string::npos);
  EXPECT_EQ(run_plumb({"--help"}).exit_code, 0);
  const auto v = run_plumb({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("plumb ", 0), 0u);
}

TEST(CliUsage, LibraryParametersAreNamedByTheirFlags) {
  // The library refuses a parameter by its own name, in quantities
  // (plumb::ParameterError); the command line names the flag that set it.
  const std::string in = "gx,gy,gz\n0,0,1\n";
  auto r = run_plumb({"angles", "-", "--axes", "gq=x"}, in);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --axes: axis mapping: unknown channel 'gq' (expected gx, gy, gz, bx, by or bz)\n");
  r = run_plumb({"angles", "-", "--average", "0"}, in);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --average: the number of rows per frame must be at least 1\n");
  // A negative count is refused as such, not read as a huge unsigned number.
  r = run_plumb({"correct", "t.json", "-", "--average", "-1"}, in);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --average: expected 'auto' or a whole number, got '-1'\n");
  const std::string sigma = fmt::format("{},{},{}", paper::sigma_x, paper::sigma_y, paper::sigma_z);
  r = run_plumb({"model", "--sigma", sigma, "--inc", "1", "--tf-step", "400"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --tf-step: the toolface grid step must be in (0, 360] deg, got 400\n");
  r = run_plumb({"model", "--sigma", sigma, "--inc", "1", "--dip", "90"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --dip: the magnetic dip must be in (-90, 90) deg, got 90\n");
  r = run_plumb({"model", "--sigma", sigma, "--inc", "1", "--samples", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --samples: the number of draws per point must be from 2 to 100000000, got 1\n");
  r = run_plumb({"model", "--sigma", sigma, "--inc", "1", "--samples", "-2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --samples: expected a whole number from 0 to 18446744073709551615, got '-2'\n");
}

TEST(CliAngles, TruncatedLasIsRefusedWithFileAndLineAndNoOutput) {
  TempDir dir;
  const auto las = dir.write("run.LAS", "~VERSION INFORMATION\n VERS. 2.0 :\n");
  const auto out = dir.file("out.las");
  const auto r = run_plumb({"angles", las, "-o", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("plumb: error: " + las + ":", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line";
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliAngles, MissingInputFileIsADataError) {
  const auto r = run_plumb({"angles", "/nonexistent/in.csv"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: /nonexistent/in.csv: cannot open for reading\n");
}

}  // namespace
}  // namespace plumb

namespace plumb {
namespace {

// --average auto (the paper's advice, "Problem statement"): a frame first
// averages 50 rows; when their mean is below 7 deg it goes on to 100. Rows
// 1-150 lie at 1 deg, 151-270 at 10 deg: frames of 100 (1 deg), 100 (50 rows
// at 1 deg decide), 50 (10 deg) and the last 20.
TEST(CliAngles, AverageAutoTakesManyRowsNearVertical) {
  TempDir dir;
  std::string csv = "gx,gy,gz\n";
  for (int i = 0; i < 270; ++i) {
    const double inc = deg_to_rad(i < 150 ? 1.0 : 10.0);
    csv += fmt::format("{},0,{}\n", std::sin(inc), std::cos(inc));
  }
  const auto r = run_plumb({"angles", dir.write("in.csv", csv), "--average", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_EQ(t.rows.size(), 4u);
  const double expected[] = {100, 100, 50, 20};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(t.num(i, "n_avg"), expected[i]) << i;
  EXPECT_NEAR(t.num(0, "inc_deg"), 1.0, 1e-12);
  EXPECT_NEAR(t.num(2, "inc_deg"), 10.0, 1e-12);
  EXPECT_NE(r.err.find("plumb: note: --average auto: 100 raw rows per frame"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("# --average auto: 100 raw rows per frame"), std::string::npos);
}

// --average auto on rows that are frames already (their t 1.6 s apart, a
// hundred raw sample periods of 0.016 s): averaged again, with a warning that
// says so; raw rows (0.016 s apart) get none.
TEST(CliAngles, AverageAutoWarnsOfAnInputInFramesAlready) {
  TempDir dir;
  auto log = [](double step) {
    std::string csv = "t,gx,gy,gz\n";
    for (int i = 0; i < 301; ++i) csv += fmt::format("{},{},0,{}\n", i * step, std::sin(deg_to_rad(0.5)), std::cos(deg_to_rad(0.5)));
    return csv;
  };
  const std::string frames = dir.write("frames.csv", log(1.6));
  const auto r = run_plumb({"angles", frames, "--average", "auto", "-o", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parse(r.out).rows.size(), 4u);  // 100, 100, 100, 1
  EXPECT_NE(r.err.find("plumb: warning: " + frames +
                       ": --average auto: the rows are 1.6 s apart (column t), 100 times the raw sample period of "
                       "0.016 s the rule averages: the input looks averaged into frames already, and was averaged "
                       "again (100 rows per frame, 4 frames written); give --average 1 to keep its rows\n"),
            std::string::npos)
      << r.err;
  const auto raw = run_plumb({"angles", dir.write("raw.csv", log(0.016)), "--average", "auto", "-o", "-"});
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  EXPECT_EQ(raw.err.find("plumb: warning:"), std::string::npos) << raw.err;
  // --average 1 keeps the rows, without a warning.
  const auto kept = run_plumb({"angles", frames, "--average", "1", "-o", "-"});
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_EQ(parse(kept.out).rows.size(), 301u);
  EXPECT_EQ(kept.err.find("plumb: warning:"), std::string::npos) << kept.err;
}

// Standard input is told LAS from CSV by its first line of text: a
// byte-order mark on a blank or comment line before it is no text (a file of
// the same bytes is LAS too).
TEST(CliAngles, StdinLasAfterAByteOrderMarkOnABlankOrCommentLineIsLas) {
  const std::string las =
      "~V\nVERS. 2.0 :\nWRAP. NO :\n~W\nNULL. -999.25 :\n~C\nDEPT.M :\nGX. :\nGY. :\nGZ. :\n~A\n1 0.1 0 9.8\n";
  for (const std::string first : {"\xEF\xBB\xBF\n", "\xEF\xBB\xBF# made by hand\n", "\xEF\xBB\xBF"}) {
    const auto r = run_plumb({"angles", "-"}, first + las);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("~V", 0), 0u) << r.out.substr(0, 40);
    EXPECT_NE(r.out.find("\n1 0.1 0 9.8 0.584631 90.000000 "), std::string::npos);
  }
}

}  // namespace
}  // namespace plumb
