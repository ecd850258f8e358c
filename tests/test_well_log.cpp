// A log read as rows and written back (plumb/io/well_log.hpp): formats by name
// and content, triad units, the default curve mnemonics, NULL rows, frames
// over a LAS file, and the writers. Expected values come from the unit
// definitions (1 ft = 0.3048 m, g0 = 9.80665 m/s^2, 1 G = 1e-4 T, exact by
// definition) and from the synthetic files written here, never from the code
// under test.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/well_log.hpp>

#include "parameter_error.hpp"

namespace plumb {
namespace {

LasRows las_rows(const std::string& text, const std::string& name = "t.las") {
  return LasRows(std::make_unique<std::istringstream>(text), name);
}

// A LAS 2.0 log; `curves` lines of ~C (after DEPT), `rows` data lines.
std::string las_text(const std::string& curves, const std::string& rows, const std::string& well_extra = "") {
  return "~Version\n VERS. 2.0 : CWLS\n WRAP. NO : one line\n~Well\n STRT.M 10 : start\n STOP.M 12 : stop\n"
         " STEP.M 1 : step\n NULL. -999.25 : null\n" +
         well_extra + "~Curve\n DEPT.M : depth\n" + curves + "~A\n" + rows;
}

TEST(LogFormat, ByNameAndByContent) {
  EXPECT_EQ(log_format_of_name("run.LAS"), LogFormat::las);
  EXPECT_EQ(log_format_of_name("dir.las/run.csv"), LogFormat::csv);
  EXPECT_EQ(log_format_of_name("dir.las/run"), std::nullopt);
  EXPECT_EQ(log_format_of_name("run.txt"), std::nullopt);
  EXPECT_EQ(log_format_of_text("# a comment\n\n  ~Version\n"), LogFormat::las);
  EXPECT_EQ(log_format_of_text("\xEF\xBB\xBF~V\n"), LogFormat::las);
  EXPECT_EQ(log_format_of_text("\xFF\xFE~\0V\0"), LogFormat::las);
  EXPECT_EQ(log_format_of_text("# ~V in a comment\ngx,gy,gz\n"), LogFormat::csv);
  EXPECT_EQ(parse_log_format("las"), LogFormat::las);
  EXPECT_EQ(test::expect_parameter_error([] { parse_log_format("LAS3"); }, "format"),
            "expected las or csv, got 'LAS3'");
}

TEST(TriadUnits, SpellingsAndFactorsToSI) {
  struct Case {
    const char* text;
    bool magnetic;
    const char* name;
    double to_si;
  };
  const Case cases[] = {
      {"m/s2", false, "m/s2", 1.0},    {"M/S^2", false, "m/s2", 1.0},
      {"m/s**2", false, "m/s2", 1.0},  {"FT/S2", false, "ft/s2", 0.3048},
      {"g", false, "g", 9.80665},      {"G", false, "g", 9.80665},
      {"mg", false, "mg", 9.80665e-3}, {"MG", false, "mg", 9.80665e-3},
      {"nT", true, "nT", 1e-9},        {"GAMMA", true, "nT", 1e-9},
      {"uT", true, "uT", 1e-6},        {"\xC2\xB5T", true, "uT", 1e-6},
      {"G", true, "G", 1e-4},          {"gauss", true, "G", 1e-4},
      {"mG", true, "mG", 1e-7},
  };
  for (const Case& c : cases) {
    const auto u = parse_triad_unit(c.text, c.magnetic);
    ASSERT_TRUE(u) << c.text;
    EXPECT_EQ(u->name, c.name) << c.text;
    EXPECT_DOUBLE_EQ(u->to_si, c.to_si) << c.text;
  }
  EXPECT_FALSE(parse_triad_unit("nT", false));
  EXPECT_FALSE(parse_triad_unit("m/s2", true));
  EXPECT_FALSE(parse_triad_unit("V", false));
  EXPECT_FALSE(parse_triad_unit("", true));
}

TEST(LasRows, RowsNullsAndCaseInsensitiveCurves) {
  LasRows rows = las_rows(
      las_text(" GX.G : x\n GY.G : y\n GZ.G : z\n", "10 0.1 0.2 0.9\n11 -999.250 0.2 0.9\n12 -999 -999.25e0 0.9\n"));
  EXPECT_EQ(rows.header(), (std::vector<std::string>{"DEPT", "GX", "GY", "GZ"}));
  EXPECT_EQ(rows.find("gx"), 1u);
  EXPECT_EQ(rows.header_line(), 9u);
  EXPECT_EQ(rows.curve_line(2), 12u);
  EXPECT_EQ(rows.mean_columns(), std::vector<std::size_t>{0});
  csv::Row row;
  ASSERT_TRUE(rows.next(row));
  EXPECT_EQ(row.line, 15u);
  EXPECT_EQ(row.fields[1], "0.1");
  EXPECT_FALSE(rows.is_null(row, 1));
  EXPECT_DOUBLE_EQ(rows.number(row, 3), 0.9);
  ASSERT_TRUE(rows.next(row));
  EXPECT_TRUE(rows.is_null(row, 1)) << "-999.250 is the NULL -999.25 as a number";
  ASSERT_TRUE(rows.next(row));
  EXPECT_FALSE(rows.is_null(row, 1)) << "-999 is not -999.25";
  EXPECT_TRUE(rows.is_null(row, 2)) << "an exponent is parsed";
  EXPECT_FALSE(rows.next(row));
}

TEST(LasRows, UnitsOfATriadAreConvertedToItsFirstCurves) {
  LasRows rows = las_rows(las_text(" AX.G : x\n AY.mg : y\n AZ.M/S2 : z\n MX.nT : x\n MY.uT : y\n MZ.G : z\n",
                                   "10 0.1 100 9.80665 20000 -3 0.45\n"));
  AxisMap axes = AxisMap::parse("gx=AX,gy=AY,gz=AZ,bx=MX,by=MY,bz=MZ");
  const auto units = rows.set_triads(axes);
  EXPECT_EQ(units.gravity_text, "G");
  EXPECT_EQ(units.magnetic_text, "nT");
  ASSERT_TRUE(units.gravity && units.magnetic);
  EXPECT_EQ(units.gravity->name, "g");
  FrameReader frames(rows, axes, 1);
  Frame f;
  ASSERT_TRUE(frames.next(f));
  // In the first curve's unit: 0.1 g, 100 mg = 0.1 g, 9.80665 m/s^2 = 1 g.
  EXPECT_NEAR(f.G.x, 0.1, 1e-15);
  EXPECT_NEAR(f.G.y, 0.1, 1e-15);
  EXPECT_NEAR(f.G.z, 1.0, 1e-15);
  ASSERT_TRUE(f.B);
  EXPECT_NEAR(f.B->x, 20000, 1e-9);
  EXPECT_NEAR(f.B->y, -3000, 1e-9);  // -3 uT
  EXPECT_NEAR(f.B->z, 45000, 1e-9);  // 0.45 G
}

TEST(LasRows, UnknownOrPartlyMissingUnitsAreRefusedAtTheirCurveLine) {
  {
    LasRows rows = las_rows(las_text(" GX.V : x\n GY.V : y\n GZ.V : z\n", "10 1 2 3\n"));
    try {
      rows.set_triads(AxisMap{});
      FAIL() << "a volt is not an acceleration";
    } catch (const DataError& e) {
      EXPECT_EQ(e.line(), 11u) << "GX's ~C line";
      EXPECT_EQ(e.message(), "curve GX: unit 'V' is not an acceleration unit (m/s2, ft/s2, g, mg)");
    }
  }
  {
    LasRows rows = las_rows(las_text(" GX.G : x\n GY. : y\n GZ.G : z\n", "10 1 2 3\n"));
    try {
      rows.set_triads(AxisMap{});
      FAIL() << "one curve of a triad without a unit";
    } catch (const DataError& e) {
      EXPECT_EQ(e.line(), 12u) << "GY's ~C line";
      EXPECT_NE(e.message().find("curve GY has no unit"), std::string::npos) << e.message();
    }
  }
  {
    LasRows rows = las_rows(las_text(" GX. : x\n GY. : y\n GZ. : z\n", "10 1 2 3\n"));
    const auto units = rows.set_triads(AxisMap{});
    EXPECT_FALSE(units.gravity) << "no unit on all three: accepted, unknown";
    EXPECT_EQ(rows.unit_factor(1), 1.0);
  }
}

TEST(LasRows, VendorMnemonicsAreFoundAndAmbiguityIsRefused) {
  LasRows rows = las_rows(las_text(" ACCX.G : x\n ACC_Y.G : y\n accelz.G : z\n MAGX.nT : x\n", "10 1 2 3 4\n"));
  const AxisMap axes = resolve_las_curves(rows, AxisMap::parse("bx=MAGX"));
  EXPECT_EQ(axes.channel[0].column, "ACCX");
  EXPECT_EQ(axes.channel[1].column, "ACC_Y");
  EXPECT_EQ(axes.channel[2].column, "accelz");
  EXPECT_EQ(axes.channel[3].column, "MAGX");
  EXPECT_EQ(axes.channel[4].column, "by") << "not found: left for FrameReader to report";
  LasRows two = las_rows(las_text(" GX.G : x\n ACCX.G : x again\n", "10 1 2\n"));
  EXPECT_EQ(resolve_las_curves(two, AxisMap::parse("gx=ACCX")).channel[0].column, "ACCX") << "named: no search";
  try {
    resolve_las_curves(two, AxisMap{});
    FAIL() << "GX and ACCX are two candidates for gx";
  } catch (const DataError& e) {
    EXPECT_EQ(e.line(), 12u) << "the second candidate's ~C line";
    EXPECT_EQ(e.message(), "curves GX and ACCX could both be gx: name the one to use with --curves gx=GX");
  }
  LasRows ambiguous = las_rows(las_text(" ACCX.G : x\n ACC_X.G : x again\n", "10 1 2\n"));
  EXPECT_THROW(resolve_las_curves(ambiguous, AxisMap{}), DataError);
}

TEST(FramesOverLas, ARowWithANullIsAFrameOfItsOwn) {
  LasRows rows = las_rows(las_text(" GX.G : x\n GY.G : y\n GZ.G : z\n BX.nT : x\n BY.nT : y\n BZ.nT : z\n",
                                   "1 0.1 0 1 1 0 0\n2 0.1 0 1 1 0 0\n3 -999.25 0 1 1 0 0\n"
                                   "4 0.1 0 1 1 0 -999.25\n5 0.3 0 1 1 0 0\n6 0.5 0 1 3 0 0\n"));
  rows.set_triads(AxisMap{});
  FrameReader frames(rows, AxisMap{}, 3);
  Frame f;
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(f.count, 2u) << "the NULL row ends the frame";
  EXPECT_EQ(f.fields[0], "1.5") << "the index is averaged";
  EXPECT_FALSE(f.null_input);
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(f.count, 1u);
  EXPECT_TRUE(f.null_input);
  EXPECT_FALSE(f.has_gravity);
  EXPECT_EQ(f.fields[1], "-999.25") << "kept as read";
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(f.count, 1u);
  EXPECT_TRUE(f.null_input);
  EXPECT_TRUE(f.has_gravity) << "only the magnetometer is NULL";
  EXPECT_FALSE(f.B);
  EXPECT_DOUBLE_EQ(f.G.x, 0.1);
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(f.count, 2u);
  EXPECT_DOUBLE_EQ(f.G.x, 0.4);
  ASSERT_TRUE(f.B);
  EXPECT_DOUBLE_EQ(f.B->x, 2.0);
  EXPECT_FALSE(frames.next(f));
}

TEST(LogWriter, LasFromLasKeepsEveryLineAndAppendsTheCurves) {
  const std::string input = las_text(" GX.G : x\n", "10 0.5\n11 -999.25\n12 0.25\n", " WELL. W-1 : well\n") + "";
  for (bool same_rows : {true, false}) {
    LasRows rows = las_rows(input);
    std::ostringstream out;
    auto w = make_log_writer(LogFormat::las, out, rows, {}, {{"inc_deg", "INC", "deg", "inclination"}}, same_rows);
    w->note("a note");
    const std::string inc[] = {"1.5", "", "2"};  // the computed values of the three rows ("": none)
    csv::Row row;
    for (std::size_t i = 0; rows.next(row); ++i) w->row(row.fields, {{inc[i]}, 0, row.line});
    w->finish();
    const std::string text = out.str();
    EXPECT_NE(text.find(" WELL. W-1 : well\n"), std::string::npos) << text;
    EXPECT_NE(text.find("INC     .deg      : inclination\n"), std::string::npos) << text;
    EXPECT_NE(text.find("~Other information\na note\n"), std::string::npos) << text;
    EXPECT_NE(text.find("~A\n10 0.5 1.5\n11 -999.25 -999.25\n12 0.25 2\n"), std::string::npos) << text;
    EXPECT_NE(text.find(" STRT.M 10 : start\n"), std::string::npos) << "same rows: the range as read\n" << text;
    std::istringstream back(text);
    const LasFile again = read_las(back, "back.las");
    ASSERT_EQ(again.curves.size(), 3u);
    std::istringstream original(input);
    EXPECT_EQ(again.curves[1].text, read_las(original, "t.las").curves[1].text) << "the input curve bit for bit";
    EXPECT_EQ(again.numbers(2)[1], std::nullopt);
  }
}

TEST(LogWriter, LasOfAveragedFramesSetsItsRange) {
  LasRows rows = las_rows(las_text(" GX.G : x\n", "10 0.5\n11 0.5\n12 0.25\n"));
  csv::Row row;
  while (rows.next(row)) {
  }  // the three input rows read; the two frames below are what averaging made of them
  std::ostringstream out;
  auto w = make_log_writer(LogFormat::las, out, rows, {{"n_avg", "NAVG", "", "rows"}}, {}, false);
  w->row({"10.5", "0.5", "2"}, {{}, 0});
  w->row({"12", "0.25", "1"}, {{}, 0});
  w->finish();
  const std::string text = out.str();
  EXPECT_NE(text.find("STRT .M 10.5 : start\nSTOP .M 12 : stop\nSTEP .M 1.5 : step\n"), std::string::npos) << text;
  std::istringstream back(text);
  EXPECT_TRUE(read_las(back, "back.las").warnings.empty()) << text;
}

TEST(LogWriter, LasFromCsvCodesTextColumnsAndNamesItsIndex) {
  std::istringstream in("# made by hand\nmd,station,gx\n0.5,A,1\n1.5,B,\n2.5,A,3\n");
  csv::Reader reader(in, "in.csv");
  std::ostringstream out;
  auto w = make_log_writer(LogFormat::las, out, reader, {},
                           {{"flags", "FLAG", "", "bits", [](unsigned) { return std::string("unused"); }}}, false);
  csv::Row row;
  unsigned bits = 1;
  while (reader.next(row)) w->row(row.fields, {{""}, bits++});
  w->finish();
  const std::string text = out.str();
  std::istringstream back(text);
  const LasFile las = read_las(back, "back.las");
  ASSERT_EQ(las.curves.size(), 4u) << text;
  EXPECT_EQ(las.curves[0].mnemonic, "DEPT");
  EXPECT_EQ(las.curves[0].unit, "m");
  EXPECT_EQ(las.curves[1].mnemonic, "station");
  EXPECT_EQ(las.curves[1].text.strings(), (std::vector<std::string>{"1", "2", "1"}));
  EXPECT_EQ(las.curves[2].text.strings(), (std::vector<std::string>{"1", "-999.25", "3"}));
  EXPECT_EQ(las.curves[3].text.strings(), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(las.well_item("STRT")->value, "0.5");
  EXPECT_EQ(las.well_item("STOP")->value, "2.5");
  EXPECT_EQ(las.well_item("STEP")->value, "1");
  EXPECT_TRUE(las.warnings.empty());
  EXPECT_NE(text.find("made by hand"), std::string::npos);
  EXPECT_NE(text.find("  station 2 = B\n"), std::string::npos) << text;
}

TEST(LogWriter, CsvFromLasWritesNullAsEmptyAndTheHeaderAsComments) {
  LasRows rows = las_rows(las_text(" GX.G : x\n", "10 0.5\n11 -999.25\n"));
  std::ostringstream out;
  auto w = make_log_writer(
      LogFormat::csv, out, rows, {},
      {{"flags", "FLAG", "", "bits", [](unsigned b) { return b ? std::string("corrected") : std::string("ok"); }}},
      true);
  w->note("a note");
  w->row({"10", "0.5"}, {{""}, 1});
  w->row({"11", "-999.25"}, {{""}, 0});
  w->finish();
  const std::string text = out.str();
  EXPECT_NE(text.find("#  GX.G : x\n"), std::string::npos) << text;
  EXPECT_NE(text.find("# a note\nDEPT,GX,flags\n10,0.5,corrected\n11,,ok\n"), std::string::npos) << text;
}

TEST(LogWriter, AComputedCurveThatTheInputHoldsIsRefusedAtItsLine) {
  LasRows rows = las_rows(las_text(" INC.deg : the vendor's inclination\n", "10 0.5\n"));
  std::ostringstream out;
  try {
    make_log_writer(LogFormat::las, out, rows, {}, {{"inc_deg", "INC", "deg", "inclination"}}, true);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.line(), 11u) << "the input's INC line in ~C";
    EXPECT_NE(e.message().find("already has a curve INC"), std::string::npos) << e.message();
  }
}

TEST(Magnitudes, PlausibleOnlyNearOneGAndTheEarthsField) {
  LasRows::Units units;
  units.gravity = parse_triad_unit("m/s2", false);
  units.gravity_text = "m/s2";
  units.magnetic = parse_triad_unit("nT", true);
  units.magnetic_text = "nT";
  EXPECT_FALSE(implausible_magnitudes(units, 9.81, 50000.0));
  const auto g_as_ms2 = implausible_magnitudes(units, 1.0, 50000.0);  // a log in g labelled m/s2
  ASSERT_TRUE(g_as_ms2);
  EXPECT_NE(g_as_ms2->find("accelerometer's unit"), std::string::npos) << *g_as_ms2;
  const auto ut_as_nt = implausible_magnitudes(units, 9.81, 50.0);  // a log in uT labelled nT
  ASSERT_TRUE(ut_as_nt);
  EXPECT_NE(ut_as_nt->find("magnetometer's unit"), std::string::npos) << *ut_as_nt;
  EXPECT_FALSE(implausible_magnitudes(LasRows::Units{}, 1.0, 50.0)) << "no unit given: nothing to check";
}

}  // namespace
}  // namespace plumb
