// `plumb angles` on hostile LAS and CSV input: what a logging engineer's worst
// day feeds it. Each case states what must happen (an error of one line with no
// output left, or an output LAS that plumb reads back with the input's values
// and meaning unchanged); the truth is the text this test wrote.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace {

using plumb::test::CsvTable;
using plumb::test::parse_csv;
using plumb::test::read_file;
using plumb::test::run_plumb;
using plumb::test::TempDir;
namespace fs = std::filesystem;

// Five depth steps of a tool near 7 deg inclination (values of a simulated
// check position), with a gamma-ray curve that is not a triad.
const std::vector<std::string> kRows = {
    "1000.0 0.3028838113705419 1.158691111884254 9.731012034065873 -13270.588 -2912.4528 48076.167 50.0",
    "1000.5 0.31228480095379824 1.1508227605811532 9.75762669794311 -13292.891 -2982.8726 48068.058 51.0",
    "1001.0 0.31573616486931366 1.1588468276555401 9.74670867331385 -13240.263 -2932.1520 48073.309 52.0",
    "1001.5 0.8276021583794234 0.8438361369905385 9.73329976027038 -12936.563 4207.3526 48135.041 53.0",
    "1002.0 0.8363951634796161 0.8408404361961015 9.73771616236981 -12981.013 4199.0044 48123.835 54.0"};

std::string las_text(const std::string& null_line, const std::vector<std::string>& rows) {
  std::string t =
      "~Version\n VERS. 2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0\n WRAP. NO : ONE LINE PER DEPTH STEP\n"
      "~Well\n STRT.M 1000.0 : START\n STOP.M 1002.0 : STOP\n STEP.M 0.5 : STEP\n" +
      null_line +
      "~Curve\n DEPT.M : depth\n ACCX.m/s2 : ax\n ACCY.m/s2 : ay\n ACCZ.m/s2 : az\n MAGX.nT : mx\n MAGY.nT : my\n"
      " MAGZ.nT : mz\n GR.GAPI : gamma\n~A\n";
  for (const std::string& r : rows) t += r + "\n";
  return t;
}

// The output LAS read back by plumb itself, as CSV (a NULL is an empty field).
CsvTable read_back(const TempDir& dir, const std::string& las) {
  const std::string csv = dir.file("readback.csv");
  const auto r = run_plumb({"angles", las, "--suffix", "_RB", "-o", csv});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? parse_csv(read_file(csv)) : CsvTable{};
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(CliLasHostile, NamedMagnetometerCurvesThatAreMissingAreAnError) {
  // A typo in every magnetometer name must not silently drop the azimuth of a
  // log that holds MAGX, MAGY, MAGZ.
  TempDir dir;
  const std::string in = dir.write("run.las", las_text(" NULL. -999.25 : NULL\n", kRows));
  const std::string out = dir.file("out.las");
  const auto r = run_plumb({"angles", in, "--curves", "bx=MAGXX,by=MAGYY,bz=MAGZZ", "-o", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLasHostile, OutputThroughASymlinkKeepsTheLink) {
  TempDir dir;
  const std::string in = dir.write("run.las", las_text(" NULL. -999.25 : NULL\n", kRows));
  const std::string target = dir.write("target.las", "old\n");
  const std::string link = dir.file("link.las");
  fs::create_symlink(target, link);
  const auto r = run_plumb({"angles", in, "-o", link});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link)) << "-o replaced the symbolic link by a regular file";
}

TEST(CliLasHostile, OutputToADeviceWritesInPlaceAndAFullOneIsAnError) {
  // -o /dev/full: the write fails (exit 1), and the device is not replaced by
  // a regular file (as renaming a temporary file over it would do).
  ASSERT_TRUE(fs::is_character_file("/dev/full"));
  TempDir dir;
  const std::string in = dir.write("run.las", las_text(" NULL. -999.25 : NULL\n", kRows));
  const auto r = run_plumb({"angles", in, "-o", "/dev/full"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("plumb: error: /dev/full: write error", 0), 0u) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(CliLasHostile, AnOutputThatIsTheInputIsRefused) {
  TempDir dir;
  const std::string text = las_text(" NULL. -999.25 : NULL\n", kRows);
  const std::string in = dir.write("run.las", text);
  const std::string link = dir.file("link.las");
  fs::create_symlink(in, link);
  for (const std::string& out : {in, link}) {
    const auto r = run_plumb({"angles", in, "-o", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err,
              "plumb: usage: -o " + out + " is also an input (the input): the output would replace its own input\n");
    EXPECT_EQ(read_file(in), text) << "the input is untouched";
  }
}

TEST(CliLasHostile, TwoHundredThousandCurvesAreReadInLinearTime) {
  // 200,000 curves: the duplicate check of ~C must not compare every pair
  // (2e10 comparisons would take minutes; ctest's timeout stops it).
  TempDir dir;
  std::string text = "~V\n VERS. 2.0 :\n WRAP. NO :\n~W\n NULL. -999.25 :\n~C\n DEPT.M :\n";
  std::string row = "1";
  for (int i = 0; i < 200000; ++i) {
    text += " C" + std::to_string(i) + ".g :\n";
    row += i % 3 == 2 ? " 1" : " 0";
  }
  text += "~A\n" + row + "\n";
  const std::string in = dir.write("wide.las", text);
  const auto r = run_plumb({"angles", in, "--curves", "gx=C0,gy=C1,gz=C2", "--format", "csv", "-o", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable t = parse_csv(r.out);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][t.col("inc_deg")], "0.000000") << "G = (0, 0, 1 g): vertical";
}

TEST(CliLasHostile, LasWithoutNullKeepsTheMeaningOfItsValues) {
  // No NULL in ~W: -999.25 is a value. The output needs a NULL (for what it
  // cannot compute) and declares -999.25 with a note; an input holding
  // -999.25 as a value would read back as absent: refused at its line.
  TempDir dir;
  const std::string plain = dir.write("plain.las", las_text("", kRows));
  const std::string out = dir.file("out.las");
  ASSERT_EQ(run_plumb({"angles", plain, "-o", out}).exit_code, 0);
  const std::string text = read_file(out);
  EXPECT_NE(text.find("NULL.     -999.25 : NULL VALUE\n"), std::string::npos) << text;
  EXPECT_NE(text.find("NULL -999.25 added: the input declares no NULL"), std::string::npos) << text;
  const CsvTable back = read_back(dir, out);
  ASSERT_EQ(back.rows.size(), 5u);
  EXPECT_EQ(back.rows[2][back.col("ACCX")], "0.31573616486931366");

  std::vector<std::string> rows = kRows;
  rows[2] = "1001.0 -999.25 1.1588468276555401 9.74670867331385 -13240.263 -2932.1520 48073.309 52.0";
  const std::string in = dir.write("run.las", las_text("", rows));
  const std::string out2 = dir.file("out2.las");
  const auto r = run_plumb({"angles", in, "-o", out2});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(
      r.err.find(in + ":20: curve ACCX: the value -999.25 would read back as the NULL value -999.25 that the output "
                      "must declare (the input declares none)"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out2));
}

TEST(CliLasHostile, NullZeroDoesNotMakeTheFlagsAbsent) {
  // NULL 0: a FLAG of 0 (a row computed without remark) must read back as 0.
  TempDir dir;
  const std::string in = dir.write("run.las", las_text(" NULL. 0 : NULL\n", kRows));
  const std::string out = dir.file("out.las");
  ASSERT_EQ(run_plumb({"angles", in, "-o", out}).exit_code, 0);
  const CsvTable back = read_back(dir, out);
  ASSERT_EQ(back.rows.size(), 5u);
  EXPECT_EQ(back.rows[0][back.col("FLAG")], "0");
}

TEST(CliLasHostile, CsvColumnNamedLikeASectionGivesAReadableLas) {
  TempDir dir;
  std::string csv = "gx,gy,gz,~A\n";
  for (int i = 0; i < 3; ++i) csv += "0.3,1.1,9.7,1\n";
  const std::string in = dir.write("run.csv", csv);
  const std::string out = dir.file("out.las");
  const auto r = run_plumb({"angles", in, "-o", out});
  if (r.exit_code == 0)
    EXPECT_EQ(read_back(dir, out).rows.size(), 3u);
  else
    EXPECT_FALSE(fs::exists(out));
}

TEST(CliLasHostile, CsvCommentLikeASectionGivesAReadableLas) {
  TempDir dir;
  std::string csv = "# ~A\ngx,gy,gz\n";
  for (int i = 0; i < 3; ++i) csv += "0.3,1.1,9.7\n";
  const std::string in = dir.write("run.csv", csv);
  const std::string out = dir.file("out.las");
  ASSERT_EQ(run_plumb({"angles", in, "-o", out}).exit_code, 0);
  EXPECT_EQ(read_back(dir, out).rows.size(), 3u);
}

// Behaviours that are right today.

TEST(CliLasHostile, NullSpelledDifferentlyIsStillNull) {
  TempDir dir;
  std::vector<std::string> rows = kRows;
  rows[1] = "1000.5 -999.250 1.1508227605811532 9.75762669794311 -13292.891 -2982.8726 48068.058 51.0";
  const std::string in = dir.write("run.las", las_text(" NULL. -999.25 : NULL\n", rows));
  const std::string out = dir.file("out.las");
  ASSERT_EQ(run_plumb({"angles", in, "-o", out}).exit_code, 0);
  const CsvTable back = read_back(dir, out);
  ASSERT_EQ(back.rows.size(), 5u);
  EXPECT_EQ(back.rows[1][back.col("INC")], "");
  EXPECT_EQ(back.rows[1][back.col("FLAG")], "128");
}

TEST(CliLasHostile, BrokenFilesFailInOneLineAndLeaveNothing) {
  TempDir dir;
  const std::string good = las_text(" NULL. -999.25 : NULL\n", kRows);
  const std::vector<std::string> bad = {
      good.substr(0, good.size() / 2),                                // truncated in the header
      good.substr(0, good.size() - 20),                               // truncated in the last row
      las_text(" NULL. -999.25 : NULL\n", {kRows[0] + " 7"}),         // a value too many
      las_text(" NULL. -999.25 : NULL\n", {"1000.0 0 0 0 1 1 1 5"}),  // zero gravity
      std::string("\xFF\xFE", 2) + "x",                               // UTF-16, odd length
      las_text(" NULL. abc : NULL\n", kRows),                         // NULL not a number
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const std::string in = dir.write("bad" + std::to_string(k) + ".las", bad[k]);
    const std::string out = dir.file("out" + std::to_string(k) + ".las");
    const auto r = run_plumb({"angles", in, "-o", out});
    EXPECT_EQ(r.exit_code, 1) << k << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << k << ": " << r.err;
    EXPECT_EQ(r.err.rfind("plumb: error: " + in, 0), 0u) << k << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << k;
  }
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path() << " left behind";
}

// Two signs ("+-1") are not a number in a LAS file, as in a CSV file: a
// curve value, an index value and the NULL value alike (the row of kRows
// starts at line 19, the NULL item is line 8).
TEST(CliLasHostile, TwoSignsAreNotANumber) {
  TempDir dir;
  struct Bad {
    std::string text, message;
  };
  const std::vector<Bad> bad = {
      {las_text(" NULL. -999.25 : NULL\n", {"1000.0 +-0.3 1.15 9.73 -13270.5 -2912.4 48076.1 50.0"}),
       ":19: curve ACCX: value '+-0.3' is not a number (nor the NULL value)"},
      {las_text(" NULL. -999.25 : NULL\n", {"1000.0 0.3 1.15 ++9.73 -13270.5 -2912.4 48076.1 50.0"}),
       ":19: curve ACCZ: value '++9.73' is not a number (nor the NULL value)"},
      {las_text(" NULL. -999.25 : NULL\n", {"+-1000.0 0.3 1.15 9.73 -13270.5 -2912.4 48076.1 50.0"}),
       ":19: index DEPT value '+-1000.0' is not a number"},
      {las_text(" NULL. +-999.25 : NULL\n", kRows), ":8: NULL value '+-999.25' is not a number"},
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const std::string in = dir.write("pm" + std::to_string(k) + ".las", bad[k].text);
    const std::string out = dir.file("out" + std::to_string(k) + ".las");
    const auto r = run_plumb({"angles", in, "--suffix", "_P", "-o", out});
    EXPECT_EQ(r.exit_code, 1) << k << ": " << r.err;
    // The error is the last line (a warning about STOP may come first).
    const std::string last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
    EXPECT_EQ(last, "plumb: error: " + in + bad[k].message + "\n") << k << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << k;
  }
}

}  // namespace
