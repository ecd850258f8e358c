// `plumb angles` and `plumb correct` on LAS well logs, end to end, as a
// logging engineer runs them (docs/logging.md). The LAS files are written here
// line by line from a run of `plumb simulate survey`; the truth is the same
// data through the CSV path (held against the forward model by
// test_cli_angles and test_method_end_to_end), the text this test wrote,
// unit factors applied here by hand, the simulator's set angles for an ideal
// sensor, and circular means computed here.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/las.hpp>

#include "cli_runner.hpp"

namespace {

using plumb::test::CliResult;
using plumb::test::CsvTable;
using plumb::test::run_plumb;
using plumb::test::TempDir;
using Opt = std::optional<double>;
using Strings = std::vector<std::string>;

constexpr std::size_t kRows = 301;            // the survey's frames
constexpr double kStandardGravity = 9.80665;  // m/s^2 per g (CGPM 1901)

// --- a LAS file, written here line by line -----------------------------------

struct CurveSpec {
  std::string mnemonic, unit, description;
  Strings values;  // one text per depth step
};

struct LasSpec {
  std::vector<CurveSpec> curves;  // curves[0]: the index
  std::string step = "0.2";
  std::optional<std::string> stop;  // default: the last index value
  std::string null_text = "-999.25";
  bool wrap = false;
  Strings well{" COMP.           PLUMB TEST CO : COMPANY", " WELL.              SYNTH-1 : WELL",
               " FLD .              NOWHERE : FIELD", " DATE.          15-DEC-2026 : LOG DATE",
               " SRVC.       ACME LOGGING : SERVICE COMPANY"};
  Strings params{" BHT .degC             35.5 : BOTTOM HOLE TEMPERATURE", " RUN .                   1 : RUN NUMBER",
                 " TOOL.            INC-9000 : INCLINOMETER MODEL"};
  Strings other{"Synthetic near-vertical run for plumb's tests.", "  Second line of free text: kept as written."};
  bool other_section = true;  // false: no ~O at all
};

struct LasDoc {
  std::string text;
  std::vector<std::size_t> curve_line;  // 1-based ~C line of each curve
  std::vector<std::size_t> row_line;    // 1-based first line of each depth step
  std::size_t stop_line = 0, a_line = 0;
};

LasDoc make_las(const LasSpec& s) {
  LasDoc d;
  Strings lines;
  auto add = [&](std::string l) {
    lines.push_back(std::move(l));
    return lines.size();
  };
  const CurveSpec& index = s.curves.front();
  add("~VERSION INFORMATION");
  add(" VERS.                  2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0");
  add(s.wrap ? " WRAP.                  YES : MULTIPLE LINES PER DEPTH STEP"
             : " WRAP.                   NO : ONE LINE PER DEPTH STEP");
  add("~WELL INFORMATION");
  add(fmt::format(" STRT.{:<6} {:>14} : START DEPTH", index.unit, index.values.front()));
  d.stop_line = add(fmt::format(" STOP.{:<6} {:>14} : STOP DEPTH", index.unit, s.stop.value_or(index.values.back())));
  add(fmt::format(" STEP.{:<6} {:>14} : STEP", index.unit, s.step));
  add(fmt::format(" NULL.       {:>14} : NULL VALUE", s.null_text));
  for (const auto& l : s.well) add(l);
  add("~CURVE INFORMATION");
  add("#MNEM.UNIT       API CODE   : CURVE DESCRIPTION");
  for (const auto& c : s.curves)
    d.curve_line.push_back(add(fmt::format(" {:<7}.{:<10}            : {}", c.mnemonic, c.unit, c.description)));
  add("~PARAMETER INFORMATION");
  for (const auto& l : s.params) add(l);
  if (s.other_section) {
    add("~OTHER");
    for (const auto& l : s.other) add(l);
  }
  std::string title = "~A ";
  for (const auto& c : s.curves) title += " " + c.mnemonic;
  d.a_line = add(title);
  const std::size_t rows = index.values.size();
  for (std::size_t r = 0; r < rows; ++r) {
    if (s.wrap) {  // the index alone, then the other values three to a line
      d.row_line.push_back(add(index.values[r]));
      std::string l;
      for (std::size_t k = 1; k < s.curves.size(); ++k) {
        l += (l.empty() ? "" : " ") + s.curves[k].values[r];
        if (k % 3 == 0 || k + 1 == s.curves.size()) {
          add(l);
          l.clear();
        }
      }
      continue;
    }
    std::string l;
    for (std::size_t k = 0; k < s.curves.size(); ++k)
      l += (k == 0 ? " " : (r % 2 ? "\t" : "   ")) + s.curves[k].values[r];  // spaces or tabs
    d.row_line.push_back(add(l));
  }
  for (const auto& l : lines) d.text += l + "\n";
  return d;
}

CurveSpec* curve(LasSpec& s, const std::string& mnemonic) {
  for (auto& c : s.curves)
    if (c.mnemonic == mnemonic) return &c;
  throw std::runtime_error("test: no curve " + mnemonic);
}

// The survey's triad columns and the vendor mnemonics the LAS gives them.
const std::vector<std::pair<std::string, std::string>> kTriad{{"gx", "ACCX"}, {"gy", "ACCY"}, {"gz", "ACCZ"},
                                                              {"bx", "MAGX"}, {"by", "MAGY"}, {"bz", "MAGZ"}};
const std::string kCurvesFlag = "gx=ACCX,gy=ACCY,gz=ACCZ,bx=MAGX,by=MAGY,bz=MAGZ";

// The samples CSV of `plumb simulate survey` as a vendor's LAS: DEPT, ETIM,
// ACCX..MAGZ (the CSV's texts), and a gamma-ray curve that plumb must carry.
LasSpec survey_spec(const CsvTable& csv) {
  LasSpec s;
  s.curves.push_back({"DEPT", "m", "MEASURED DEPTH", {}});
  s.curves.push_back({"ETIM", "s", "ELAPSED TIME", {}});
  const char* names[] = {"ACCELEROMETER X", "ACCELEROMETER Y", "ACCELEROMETER Z",
                         "MAGNETOMETER X",  "MAGNETOMETER Y",  "MAGNETOMETER Z"};
  for (std::size_t k = 0; k < 6; ++k) s.curves.push_back({kTriad[k].second, k < 3 ? "m/s2" : "nT", names[k], {}});
  s.curves.push_back({"GR", "gAPI", "GAMMA RAY", {}});
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    s.curves[0].values.push_back(fmt::format("{:.1f}", csv.num(r, "md")));
    s.curves[1].values.push_back(csv.rows[r][csv.col("t")]);
    for (std::size_t k = 0; k < 6; ++k) s.curves[2 + k].values.push_back(csv.rows[r][csv.col(kTriad[k].first)]);
    s.curves[8].values.push_back(fmt::format("{:.3f}", 60.0 + 25.0 * std::sin(double(r) / 7.0)));
  }
  return s;
}

// --- reading outputs back -----------------------------------------------------

plumb::LasFile read_las_text(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  return plumb::read_las(in, name);
}
plumb::LasFile read_las_path(const std::string& path) { return read_las_text(plumb::test::read_file(path), path); }

std::vector<Opt> las_curve(const plumb::LasFile& las, const std::string& mnemonic) {
  const auto k = las.find_curve(mnemonic);
  if (!k) {
    ADD_FAILURE() << "no curve " << mnemonic << " in " << las.file;
    return std::vector<Opt>(las.rows());
  }
  return las.numbers(*k);
}

std::vector<Opt> csv_column(const CsvTable& t, const std::string& col) {
  std::vector<Opt> v;
  const std::size_t c = t.col(col);
  for (const auto& row : t.rows) {
    if (row[c].empty()) {
      v.emplace_back();
      continue;
    }
    const auto x = plumb::csv::parse_number(row[c]);
    if (!x) throw std::runtime_error("test: not a number in " + col + ": " + row[c]);
    v.push_back(x);
  }
  return v;
}

Strings lines_of(const std::string& text) {
  Strings out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool has_line(const std::string& text, const std::string& line) {
  const Strings ls = lines_of(text);
  return std::find(ls.begin(), ls.end(), line) != ls.end();
}

double diff_deg(double a, double b) { return std::remainder(a - b, 360.0); }

// got[i] == want[i] (both absent, or within tol x max(1, |want|)); angles
// compared modulo 360 deg; `scale` multiplies got before the comparison.
void expect_same(const std::vector<Opt>& got, const std::vector<Opt>& want, const std::string& what, double tol = 1e-12,
                 bool angle = true, double scale = 1.0) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    bool ok = got[i].has_value() == want[i].has_value();
    if (ok && got[i]) {
      const double d = angle ? diff_deg(*got[i] * scale, *want[i]) : *got[i] * scale - *want[i];
      ok = std::abs(d) <= tol * std::max(1.0, std::abs(*want[i]));
    }
    if (!ok && ++bad <= 3)
      ADD_FAILURE() << what << " row " << i << ": got " << (got[i] ? fmt::format("{}", *got[i]) : "NULL") << ", want "
                    << (want[i] ? fmt::format("{}", *want[i]) : "NULL");
  }
  EXPECT_EQ(bad, 0u) << what << ": rows that differ";
}

// FLAG's bits, as the LAS output's ~O lists them.
const std::vector<std::pair<unsigned, std::string>> kFlagBits{
    {1, "corrected"},  {2, "extrapolated"}, {4, "passed_through"}, {8, "dead_zone"},
    {16, "below_min"}, {32, "vertical"},    {64, "no_magnetic"},   {128, "null_input"}};

std::set<std::string> words_of_bits(Opt flag) {
  std::set<std::string> w;
  if (!flag || *flag < 0 || *flag > 255 || *flag != std::floor(*flag)) {
    ADD_FAILURE() << "FLAG is not a number 0..255: " << (flag ? fmt::format("{}", *flag) : "NULL");
    return {"?"};
  }
  for (const auto& [bit, word] : kFlagBits)
    if (unsigned(*flag) & bit) w.insert(word);
  return w;
}

std::set<std::string> words_of_csv(const std::string& text) {
  std::set<std::string> w;
  std::istringstream in(text);
  for (std::string word; std::getline(in, word, '|');)
    if (!word.empty() && word != "ok") w.insert(word);
  return w;
}

void expect_flags_match(const plumb::LasFile& las, const CsvTable& csv, const std::string& csv_col = "flags") {
  const auto flag = las_curve(las, "FLAG");
  ASSERT_EQ(flag.size(), csv.rows.size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < flag.size(); ++i) {
    const auto want = words_of_csv(csv.rows[i][csv.col(csv_col)]);
    if (words_of_bits(flag[i]) != want && ++bad <= 3)
      ADD_FAILURE() << "row " << i << ": FLAG " << (flag[i] ? *flag[i] : -1) << ", CSV flags "
                    << csv.rows[i][csv.col(csv_col)];
  }
  EXPECT_EQ(bad, 0u) << "rows whose FLAG differs from the CSV's words";
}

struct Appended {
  std::string mnemonic, unit;
};
std::vector<Appended> appended_curves(const plumb::LasFile& out, std::size_t input_curves) {
  std::vector<Appended> a;
  for (std::size_t k = input_curves; k < out.curves.size(); ++k)
    a.push_back({out.curves[k].mnemonic, out.curves[k].unit});
  return a;
}
std::string describe(const std::vector<Appended>& a) {
  std::string s;
  for (const auto& c : a) s += c.mnemonic + "." + c.unit + " ";
  return s;
}
bool operator==(const Appended& a, const Appended& b) { return a.mnemonic == b.mnemonic && a.unit == b.unit; }

// The computed curves of correct's LAS output and the CSV columns they hold.
const std::vector<std::pair<std::string, std::string>> kAngleCurves{
    {"INC", "inc_deg"}, {"TF", "tf_deg"},   {"AZI", "azi_deg"},     {"DIP", "dip_deg"},
    {"GTF", "gtf_deg"}, {"MTF", "mtf_deg"}, {"TFREF", "tf_ref_deg"}};
const std::vector<std::pair<std::string, std::string>> kCorrectedCurves{
    {"INC_C", "inc_corr_deg"}, {"TF_C", "tf_corr_deg"},   {"AZI_C", "azi_corr_deg"},
    {"GTF_C", "gtf_corr_deg"}, {"MTF_C", "mtf_corr_deg"}, {"TFREF_C", "tf_ref_corr_deg"}};

// stderr is one line "plumb: error: FILE:LINE: ..." (LINE digits), FILE = in.
void expect_one_error_line(const CliResult& r, const std::string& in, std::optional<std::size_t> line,
                           const std::string& what) {
  EXPECT_EQ(r.exit_code, 1) << what << ": " << r.err;
  ASSERT_FALSE(r.err.empty()) << what;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << what << ": one line: " << r.err;
  const std::string prefix = "plumb: error: " + in + ":";
  ASSERT_EQ(r.err.rfind(prefix, 0), 0u) << what << ": " << r.err;
  std::size_t i = prefix.size(), j = i;
  while (j < r.err.size() && std::isdigit(static_cast<unsigned char>(r.err[j]))) ++j;
  ASSERT_GT(j, i) << what << ": no line number: " << r.err;
  EXPECT_EQ(r.err.substr(j, 2), ": ") << what << ": " << r.err;
  if (line) {
    EXPECT_EQ(std::stoul(r.err.substr(i, j - i)), *line) << what << ": " << r.err;
  }
}

// --- the shared fixture -----------------------------------------------------------

class CliLas : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    // A table with limits (so dead_zone appears), as the firmware test makes it.
    auto r = run_plumb({"simulate", "stand", "--seed", "5", "-o", dir_->file("stand.csv")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    table_ = dir_->file("table.json");
    r = run_plumb({"calibrate", dir_->file("stand.csv"), "-o", table_, "--sigma", "1.274e-4,1.223e-4,1.211e-4",
                   "--inc-accuracy", "0.15"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // 60 m of a near-vertical run, 0.05 -> 8 deg: kRows frames (0 to 60 m).
    survey_csv_ = dir_->file("survey.csv");
    r = run_plumb({"simulate", "survey", "--seed", "3", "--length", "60", "--inc-from", "0.05", "-o", survey_csv_});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    survey_ = new CsvTable(plumb::test::parse_csv(plumb::test::read_file(survey_csv_)));
    ASSERT_EQ(survey_->rows.size(), kRows);
    spec_ = new LasSpec(survey_spec(*survey_));
    doc_ = new LasDoc(make_las(*spec_));
    run_las_ = dir_->write("run.las", doc_->text);
    // The CSV path's answers.
    r = run_plumb(correct_args(survey_csv_, dir_->file("ref_correct.csv"), {}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ref_correct_text_ = plumb::test::read_file(dir_->file("ref_correct.csv"));
    ref_correct_ = new CsvTable(plumb::test::parse_csv(ref_correct_text_));
    r = run_plumb({"angles", survey_csv_, "-o", dir_->file("ref_angles.csv")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ref_angles_ = new CsvTable(plumb::test::parse_csv(plumb::test::read_file(dir_->file("ref_angles.csv"))));
  }
  static void TearDownTestSuite() {
    delete ref_angles_;
    delete ref_correct_;
    delete doc_;
    delete spec_;
    delete survey_;
    delete dir_;
  }
  // correct TABLE IN -o OUT --max-inc 6 --digits 12 [--method spline]
  // EXTRA...: above 6 deg the toolface passes through, so every correction
  // flag occurs; angles to 1e-12 deg, for comparisons to 1e-9 deg.
  static Strings correct_args(const std::string& in, const std::string& out, const Strings& extra) {
    Strings a{"correct", table_, in, "-o", out, "--max-inc", "6", "--digits", "12"};
    if (std::find(extra.begin(), extra.end(), "--method") == extra.end()) a.insert(a.end(), {"--method", "spline"});
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static CliResult correct(const std::string& in, const std::string& out, const Strings& extra = {}) {
    return run_plumb(correct_args(in, out, extra));
  }
  // A LAS of `spec` in the suite's directory, corrected to LAS; exit 0 expected.
  static plumb::LasFile correct_las(const LasSpec& spec, const std::string& name, const Strings& extra = {},
                                    CliResult* result = nullptr) {
    const std::string in = dir_->write(name + ".las", make_las(spec).text);
    const std::string out = dir_->file(name + "_out.las");
    const CliResult r = correct(in, out, extra);
    if (result) *result = r;
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    if (r.exit_code != 0) return {};
    return read_las_path(out);
  }
  // The computed curves of `out` against correct's CSV output (angles to
  // 1e-12 deg, GTOT x g_scale and BTOT x b_scale to 1e-12 relative).
  static void expect_correct_curves(const plumb::LasFile& out, double tol = 1e-12, double g_scale = 1.0,
                                    double b_scale = 1.0) {
    for (const auto& [m, c] : kAngleCurves) expect_same(las_curve(out, m), csv_column(*ref_correct_, c), m, tol);
    for (const auto& [m, c] : kCorrectedCurves) expect_same(las_curve(out, m), csv_column(*ref_correct_, c), m, tol);
    // |G| and |B| are written to 9 significant digits: the same text in the
    // same unit, within 1e-8 relative once converted from another one.
    expect_same(las_curve(out, "GTOT"), csv_column(*ref_correct_, "gtotal"), "GTOT", g_scale == 1.0 ? 1e-12 : 1e-8,
                false, g_scale);
    expect_same(las_curve(out, "BTOT"), csv_column(*ref_correct_, "btotal"), "BTOT", b_scale == 1.0 ? 1e-12 : 1e-8,
                false, b_scale);
    expect_flags_match(out, *ref_correct_);
  }

  static TempDir* dir_;
  static std::string table_, survey_csv_, run_las_, ref_correct_text_;
  static CsvTable *survey_, *ref_correct_, *ref_angles_;
  static LasSpec* spec_;
  static LasDoc* doc_;
};
TempDir* CliLas::dir_ = nullptr;
std::string CliLas::table_, CliLas::survey_csv_, CliLas::run_las_, CliLas::ref_correct_text_;
CsvTable *CliLas::survey_ = nullptr, *CliLas::ref_correct_ = nullptr, *CliLas::ref_angles_ = nullptr;
LasSpec* CliLas::spec_ = nullptr;
LasDoc* CliLas::doc_ = nullptr;

// --- 1. LAS in, LAS out: the CSV's numbers, nothing of the input lost ----------

TEST_F(CliLas, FixtureHasEveryCorrectionFlag) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < ref_correct_->rows.size(); ++i)
    for (const auto& w : words_of_csv(ref_correct_->rows[i][ref_correct_->col("flags")])) seen.insert(w);
  for (const char* w : {"corrected", "extrapolated", "passed_through", "dead_zone"}) EXPECT_TRUE(seen.count(w)) << w;
}

TEST_F(CliLas, CorrectGivesTheCsvNumbersAndKeepsEveryInputCurve) {
  const std::string out_path = dir_->file("out.las");
  const auto r = correct(run_las_, out_path, {"--curves", kCurvesFlag});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const plumb::LasFile in = read_las_path(run_las_);
  const plumb::LasFile out = read_las_path(out_path);
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  EXPECT_EQ(out.version, "2.0");
  EXPECT_FALSE(out.wrapped);
  ASSERT_EQ(out.rows(), kRows);
  ASSERT_GE(out.curves.size(), in.curves.size());
  // Every input curve: its ~C fields and its text, value by value, bit for bit.
  for (std::size_t k = 0; k < in.curves.size(); ++k) {
    const auto& a = in.curves[k];
    const auto& b = out.curves[k];
    EXPECT_EQ(b.mnemonic, a.mnemonic);
    EXPECT_EQ(b.unit, a.unit) << a.mnemonic;
    EXPECT_EQ(b.description, a.description) << a.mnemonic;
    EXPECT_TRUE(b.text == a.text) << a.mnemonic << ": text changed";
    EXPECT_EQ(b.text.strings(), spec_->curves[k].values) << a.mnemonic << ": not the text this test wrote";
  }
  // The computed curves, their units, in the contract's order.
  const std::vector<Appended> want{{"INC", "deg"},   {"TF", "deg"},    {"AZI", "deg"},     {"GTOT", "m/s2"},
                                   {"BTOT", "nT"},   {"DIP", "deg"},   {"GTF", "deg"},     {"MTF", "deg"},
                                   {"TFREF", "deg"}, {"INC_C", "deg"}, {"TF_C", "deg"},    {"AZI_C", "deg"},
                                   {"GTF_C", "deg"}, {"MTF_C", "deg"}, {"TFREF_C", "deg"}, {"FLAG", ""}};
  EXPECT_EQ(appended_curves(out, in.curves.size()), want) << describe(appended_curves(out, in.curves.size()));
  expect_correct_curves(out);
  // ~W and ~P line for line; ~O's input lines in order, then the notes.
  for (char kind : {'W', 'P'}) {
    ASSERT_NE(out.section(kind), nullptr) << kind;
    EXPECT_EQ(out.section(kind)->lines, in.section(kind)->lines) << "~" << kind;
  }
  ASSERT_NE(out.section('O'), nullptr);
  const Strings& o = out.section('O')->lines;
  std::size_t at = 0;
  for (const auto& line : in.section('O')->lines) {
    const auto it = std::find(o.begin() + std::ptrdiff_t(std::min(at, o.size())), o.end(), line);
    EXPECT_NE(it, o.end()) << "~O line lost or moved: " << line;
    if (it != o.end()) at = std::size_t(it - o.begin()) + 1;
  }
  // ~O lists FLAG's bits: a line with each bit's number and word.
  for (const auto& [bit, word] : kFlagBits) {
    const bool listed = std::any_of(o.begin(), o.end(), [&, bit = bit, word = word](const std::string& l) {
      return l.find(word) != std::string::npos && l.find(std::to_string(bit)) != std::string::npos;
    });
    EXPECT_TRUE(listed) << "~O does not list FLAG bit " << bit << " " << word;
  }
  // ... and the run's notes, as the CSV's '#' preamble gives them.
  for (const auto& l : lines_of(ref_correct_text_))
    if (l.rfind("# below ", 0) == 0 || l.rfind("# plumb correct:", 0) == 0) {
      const std::string note = l.substr(2);
      const bool found =
          std::any_of(o.begin(), o.end(), [&](const std::string& x) { return x.find(note) != std::string::npos; });
      EXPECT_TRUE(found) << "note missing from ~O: " << note;
    }
}

TEST_F(CliLas, CorrectWithModelAndSmoothAddsTheirCurves) {
  const plumb::LasFile in = read_las_path(run_las_);
  CliResult r;
  const std::vector<std::string> with_noise{"--method",       "model",       "--sigma",
                                            "1e-4,1e-4,1e-4", "--mag-sigma", "1e-4,1e-4,1e-4"};
  const auto model = correct_las(*spec_, "model", with_noise, &r);
  const auto model_csv = plumb::test::parse_csv(plumb::test::read_file([&] {
    const auto out = dir_->file("model_ref.csv");
    EXPECT_EQ(run_plumb(correct_args(survey_csv_, out, with_noise)).exit_code, 0);
    return out;
  }()));
  auto a = appended_curves(model, in.curves.size());
  ASSERT_GE(a.size(), 3u);
  EXPECT_EQ(a[a.size() - 3], (Appended{"INC_C_SD", "deg"})) << describe(a);
  EXPECT_EQ(a[a.size() - 2], (Appended{"TF_C_SD", "deg"})) << describe(a);
  EXPECT_EQ(a.back(), (Appended{"AZI_C_SD", "deg"})) << describe(a);
  expect_same(las_curve(model, "INC_C_SD"), csv_column(model_csv, "inc_corr_sd_deg"), "INC_C_SD", 1e-12, false);
  expect_same(las_curve(model, "TF_C_SD"), csv_column(model_csv, "tf_corr_sd_deg"), "TF_C_SD", 1e-12, false);
  expect_same(las_curve(model, "AZI_C_SD"), csv_column(model_csv, "azi_corr_sd_deg"), "AZI_C_SD", 1e-12, false);
  expect_same(las_curve(model, "TF_C"), csv_column(model_csv, "tf_corr_deg"), "TF_C (model)");

  const auto smooth = correct_las(*spec_, "smooth", {"--smooth", "5"});
  const auto smooth_csv = plumb::test::parse_csv(plumb::test::read_file([&] {
    const auto out = dir_->file("smooth_ref.csv");
    EXPECT_EQ(run_plumb(correct_args(survey_csv_, out, {"--smooth", "5"})).exit_code, 0);
    return out;
  }()));
  a = appended_curves(smooth, in.curves.size());
  ASSERT_GE(a.size(), 2u);
  EXPECT_EQ(a[a.size() - 2], (Appended{"TF_C_SM", "deg"})) << describe(a);
  EXPECT_EQ(a[a.size() - 1], (Appended{"AZI_C_SM", "deg"})) << describe(a);
  expect_same(las_curve(smooth, "TF_C_SM"), csv_column(smooth_csv, "tf_corr_smooth_deg"), "TF_C_SM");
  expect_same(las_curve(smooth, "AZI_C_SM"), csv_column(smooth_csv, "azi_corr_smooth_deg"), "AZI_C_SM");
}

TEST_F(CliLas, AnglesGivesTheCsvNumbersAndOnlyItsFlags) {
  const std::string out_path = dir_->file("angles.las");
  const auto r = run_plumb({"angles", run_las_, "-o", out_path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const plumb::LasFile out = read_las_path(out_path);
  const std::vector<Appended> want{{"INC", "deg"}, {"TF", "deg"},  {"AZI", "deg"}, {"GTOT", "m/s2"}, {"BTOT", "nT"},
                                   {"DIP", "deg"}, {"GTF", "deg"}, {"MTF", "deg"}, {"TFREF", "deg"}, {"FLAG", ""}};
  EXPECT_EQ(appended_curves(out, spec_->curves.size()), want) << describe(appended_curves(out, spec_->curves.size()));
  for (const auto& [m, c] : kAngleCurves) expect_same(las_curve(out, m), csv_column(*ref_angles_, c), m);
  expect_same(las_curve(out, "GTOT"), csv_column(*ref_angles_, "gtotal"), "GTOT", 1e-12, false);
  expect_same(las_curve(out, "BTOT"), csv_column(*ref_angles_, "btotal"), "BTOT", 1e-12, false);
  expect_flags_match(out, *ref_angles_);
  for (const auto& f : las_curve(out, "FLAG")) EXPECT_EQ(unsigned(f.value_or(0)) & ~(32u | 64u | 128u), 0u);
}

TEST_F(CliLas, AnglesOfAnIdealSensorAreTheSimulatorsSetAngles) {
  // Independent truth: the simulator's rotation matrices (docs/simulator.md).
  const auto csv_path = dir_->file("ideal.csv");
  ASSERT_EQ(
      run_plumb({"simulate", "survey", "--ideal", "--length", "20", "--inc-from", "0.5", "-o", csv_path}).exit_code, 0);
  const auto ideal = plumb::test::parse_csv(plumb::test::read_file(csv_path));
  const std::string in = dir_->write("ideal.las", make_las(survey_spec(ideal)).text);
  const auto r = run_plumb({"angles", in, "-o", dir_->file("ideal_out.las"), "--digits", "12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = read_las_path(dir_->file("ideal_out.las"));
  expect_same(las_curve(out, "INC"), csv_column(ideal, "set_inc"), "INC vs set_inc", 1e-9);
  expect_same(las_curve(out, "TF"), csv_column(ideal, "set_tf"), "TF vs set_tf", 1e-9);
  expect_same(las_curve(out, "AZI"), csv_column(ideal, "set_azi"), "AZI vs set_azi", 1e-9);
  for (const auto& g : las_curve(out, "GTOT")) EXPECT_NEAR(g.value_or(0), 9.81, 1e-9);
  for (const auto& b : las_curve(out, "BTOT")) EXPECT_NEAR(b.value_or(0), 50000.0, 1e-6);
  for (const auto& d : las_curve(out, "DIP")) EXPECT_NEAR(d.value_or(0), 70.0, 1e-9);
}

// --- 2. units -------------------------------------------------------------------------

// The survey's LAS with the triads in other units: value / factor (factor:
// the unit in m/s^2 or nT), written with 17 significant digits.
LasSpec in_units(const LasSpec& base, const std::vector<std::pair<std::string, double>>& units) {
  LasSpec s = base;
  for (std::size_t k = 0; k < 6; ++k) {
    CurveSpec& c = s.curves[2 + k];
    c.unit = units[k].first;
    for (auto& v : c.values) v = fmt::format("{:.17g}", *plumb::csv::parse_number(v) / units[k].second);
  }
  return s;
}

TEST_F(CliLas, AccelerationAndFieldUnitsAreConvertedToTheFirstCurvesUnit) {
  const double g = kStandardGravity, ft = 0.3048;
  struct Case {
    std::string name;
    std::vector<std::pair<std::string, double>> units;  // ACCX..MAGZ: unit, factor
    std::string gtot_unit, btot_unit;                   // the first curve's unit
  };
  const std::vector<Case> cases{
      {"g_nT", {{"g", g}, {"g", g}, {"g", g}, {"nT", 1}, {"nT", 1}, {"nT", 1}}, "g", "nT"},
      {"mg_uT", {{"mg", g / 1e3}, {"mg", g / 1e3}, {"mg", g / 1e3}, {"uT", 1e3}, {"uT", 1e3}, {"uT", 1e3}}, "mg", "uT"},
      {"fts2_gauss", {{"ft/s2", ft}, {"ft/s2", ft}, {"ft/s2", ft}, {"G", 1e5}, {"G", 1e5}, {"G", 1e5}}, "ft/s2", "G"},
      {"mixed", {{"g", g}, {"m/s2", 1}, {"mg", g / 1e3}, {"nT", 1}, {"uT", 1e3}, {"mG", 100}}, "g", "nT"},
      {"mixed_mT", {{"m/s2", 1}, {"g", g}, {"ft/s2", ft}, {"uT", 1e3}, {"mT", 1e6}, {"gamma", 1}}, "m/s2", "uT"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto out = correct_las(in_units(*spec_, c.units), c.name);
    if (out.curves.empty()) continue;
    // Angles to 1e-9 deg (the 17-digit texts round); GTOT/BTOT in the first
    // curve's unit: GTOT x factor is the m/s^2 value.
    expect_correct_curves(out, 1e-9, c.units[0].second, c.units[3].second);
    const auto gk = out.find_curve("GTOT"), bk = out.find_curve("BTOT");
    ASSERT_TRUE(gk && bk);
    EXPECT_EQ(out.curves[*gk].unit, c.gtot_unit);
    EXPECT_EQ(out.curves[*bk].unit, c.btot_unit);
  }
}

TEST_F(CliLas, UnitsAreReadCaseInsensitively) {
  // "G" on an accelerometer is g, on a magnetometer gauss; M/S2, m/s**2, NT,
  // the micro sign, Gauss.
  const double g = kStandardGravity;
  const auto out = correct_las(
      in_units(*spec_, {{"G", g}, {"M/S2", 1}, {"m/s**2", 1}, {"NT", 1}, {"\u00b5T", 1e3}, {"Gauss", 1e5}}), "cases");
  if (!out.curves.empty()) expect_correct_curves(out, 1e-9, g, 1.0);
}

// A curve in another unit than its triad's first (ACCX.G, read as g, among
// m/s2 curves) is converted, and a warning names it: a G may be a slip.
TEST_F(CliLas, ACurveInAnotherUnitThanItsTriadsIsWarnedOf) {
  const double g = kStandardGravity;
  CliResult r;
  const auto out = correct_las(in_units(*spec_, {{"m/s2", 1}, {"G", g}, {"m/s2", 1}, {"nT", 1}, {"nT", 1}, {"nT", 1}}),
                               "slip", {}, &r);
  if (!out.curves.empty()) expect_correct_curves(out, 1e-9, 1.0, 1.0);
  EXPECT_NE(r.err.find("plumb: warning: " + dir_->file("slip.las") +
                       ": curve ACCY is in 'G' (g) while ACCX is in 'm/s2' (m/s2): its values are converted to m/s2 "
                       "(x 9.80665); check the units in ~C if the curves of one sensor should share one\n"),
            std::string::npos)
      << r.err;
  CliResult same;
  (void)correct_las(in_units(*spec_, {{"g", g}, {"g", g}, {"g", g}, {"nT", 1}, {"nT", 1}, {"nT", 1}}), "same", {},
                    &same);
  EXPECT_EQ(same.err.find("plumb: warning:"), std::string::npos) << same.err;
}

TEST_F(CliLas, AnUnknownUnitIsAnErrorAtItsCurveLine) {
  LasSpec s = *spec_;
  curve(s, "ACCX")->unit = "V";
  const LasDoc d = make_las(s);
  const std::string in = dir_->write("volts.las", d.text), out = dir_->file("volts_out.las");
  auto r = correct(in, out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(has_line(r.err, fmt::format("plumb: error: {}:{}: curve ACCX: unit 'V' is not an acceleration unit "
                                          "(m/s2, ft/s2, g, mg)",
                                          in, d.curve_line[2])))
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A magnetometer curve in an acceleration unit.
  s = *spec_;
  curve(s, "MAGY")->unit = "m/s2";
  const LasDoc d2 = make_las(s);
  const std::string in2 = dir_->write("magy.las", d2.text);
  r = correct(in2, out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(fmt::format("plumb: error: {}:{}: curve MAGY: unit 'm/s2'", in2, d2.curve_line[6])),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(CliLas, EmptyUnitsOnAWholeTriadAreAcceptedNotOnPartOfIt) {
  LasSpec s = *spec_;
  for (const char* m : {"ACCX", "ACCY", "ACCZ"}) curve(s, m)->unit = "";
  CliResult r;
  const auto out = correct_las(s, "nounit", {}, &r);
  if (!out.curves.empty()) {
    expect_correct_curves(out);  // the values as given
    EXPECT_EQ(out.curves[*out.find_curve("GTOT")].unit, "");
    EXPECT_NE(r.err.find("plumb: note:"), std::string::npos) << r.err;
  }
  s = *spec_;
  curve(s, "ACCY")->unit = "";
  const std::string in = dir_->write("partunit.las", make_las(s).text), o = dir_->file("partunit_out.las");
  r = correct(in, o);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("plumb: error: " + in + ":", 0), 0u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(o));
}

TEST_F(CliLas, ImplausibleMagnitudesAreWarnedNotRefused) {
  CliResult r;
  correct_las(*spec_, "plain", {}, &r);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << "a plausible log: " << r.err;
  LasSpec s = *spec_;
  for (const char* m : {"ACCX", "ACCY", "ACCZ"}) curve(s, m)->unit = "g";  // but the values are m/s2
  correct_las(s, "gwrong", {}, &r);
  EXPECT_NE(r.err.find("plumb: warning:"), std::string::npos) << r.err;
  s = *spec_;
  for (const char* m : {"MAGX", "MAGY", "MAGZ"}) curve(s, m)->unit = "uT";  // values in nT: 50000 uT
  correct_las(s, "bwrong", {}, &r);
  EXPECT_NE(r.err.find("plumb: warning:"), std::string::npos) << r.err;
}

// --- 3. NULL rows ---------------------------------------------------------------------

TEST_F(CliLas, NullRowsAreKeptWithNullCurvesAndTheirFlag) {
  LasSpec s = *spec_;
  const std::set<std::size_t> g_null{10, 11, 150}, b_null{200};
  for (std::size_t i : g_null) curve(s, "ACCX")->values[i] = "-999.25";
  curve(s, "MAGY")->values[200] = "-999.25";
  curve(s, "GR")->values[50] = "-999.25";  // not a curve plumb uses: no effect
  const auto out = correct_las(s, "nulls");
  if (out.curves.empty()) return;
  ASSERT_EQ(out.rows(), kRows);
  EXPECT_EQ(out.curves[*out.find_curve("ACCX")].text.strings(), curve(s, "ACCX")->values);
  std::map<std::string, std::vector<Opt>> got, want;
  for (const auto& [m, c] : std::vector<std::pair<std::string, std::string>>{{"INC", "inc_deg"},
                                                                             {"TF", "tf_deg"},
                                                                             {"AZI", "azi_deg"},
                                                                             {"GTOT", "gtotal"},
                                                                             {"BTOT", "btotal"},
                                                                             {"DIP", "dip_deg"},
                                                                             {"INC_C", "inc_corr_deg"},
                                                                             {"TF_C", "tf_corr_deg"},
                                                                             {"AZI_C", "azi_corr_deg"}}) {
    got[m] = las_curve(out, m);
    want[m] = csv_column(*ref_correct_, c);
  }
  const auto flag = las_curve(out, "FLAG");
  for (std::size_t i = 0; i < kRows; ++i) {
    SCOPED_TRACE(fmt::format("row {}", i));
    const auto words = words_of_bits(flag[i]);
    const auto ref_words = words_of_csv(ref_correct_->rows[i][ref_correct_->col("flags")]);
    if (g_null.count(i)) {
      for (auto& [m, v] : got) EXPECT_FALSE(v[i].has_value()) << m << " of a row without gravity";
      EXPECT_TRUE(words.count("null_input"));
    } else if (b_null.count(i)) {
      for (const char* m : {"INC", "TF", "GTOT", "TF_C"}) {
        ASSERT_TRUE(got[m][i].has_value()) << m;
        EXPECT_NEAR(diff_deg(*got[m][i], *want[m][i]), 0.0, 1e-12) << m;
      }
      for (const char* m : {"AZI", "BTOT", "DIP", "AZI_C"}) EXPECT_FALSE(got[m][i].has_value()) << m;
      EXPECT_TRUE(words.count("null_input") && words.count("no_magnetic"));
      auto rest = words;
      rest.erase("null_input");
      rest.erase("no_magnetic");
      EXPECT_EQ(rest, ref_words) << "the correction's own flags";
    } else {
      for (auto& [m, v] : got) {
        ASSERT_EQ(v[i].has_value(), want[m][i].has_value()) << m;
        if (v[i]) {
          EXPECT_NEAR(diff_deg(*v[i], *want[m][i]), 0.0, 1e-12 * std::max(1.0, std::abs(*want[m][i]))) << m;
        }
      }
      EXPECT_EQ(words, ref_words);
    }
  }
  // The same log to CSV: a NULL is an empty field.
  const std::string in = dir_->file("nulls.las"), csv_out = dir_->file("nulls_out.csv");
  const auto r = correct(in, csv_out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = plumb::test::parse_csv(plumb::test::read_file(csv_out));
  ASSERT_EQ(t.rows.size(), kRows);
  EXPECT_EQ(t.rows[10][t.col("ACCX")], "");
  EXPECT_EQ(t.rows[50][t.col("GR")], "");
  EXPECT_EQ(t.rows[10][t.col("inc_deg")], "");
  EXPECT_EQ(t.rows[10][t.col("tf_corr_deg")], "");
  EXPECT_TRUE(words_of_csv(t.rows[10][t.col("flags")]).count("null_input")) << t.rows[10][t.col("flags")];
  EXPECT_EQ(t.rows[200][t.col("azi_corr_deg")], "");
  EXPECT_EQ(t.rows[200][t.col("tf_corr_deg")], ref_correct_->rows[200][ref_correct_->col("tf_corr_deg")]);
}

double circular_mean_deg(const std::vector<Opt>& v, std::size_t from, std::size_t to) {  // [from, to]
  double s = 0, c = 0;
  for (std::size_t i = from; i <= to; ++i) {
    s += std::sin(*v[i] * std::numbers::pi / 180);
    c += std::cos(*v[i] * std::numbers::pi / 180);
  }
  return std::atan2(s, c) * 180 / std::numbers::pi;
}

TEST_F(CliLas, SmoothingNeverCrossesANullRow) {
  LasSpec s = *spec_;
  for (std::size_t i : {10u, 11u, 150u}) curve(s, "ACCX")->values[i] = "-999.25";
  curve(s, "MAGY")->values[200] = "-999.25";
  const auto out = correct_las(s, "nulls_smooth", {"--smooth", "5"});
  if (out.curves.empty()) return;
  const auto tf = las_curve(out, "TF_C"), tf_sm = las_curve(out, "TF_C_SM");
  const auto azi = las_curve(out, "AZI_C"), azi_sm = las_curve(out, "AZI_C_SM");
  auto expect_mean = [&](const std::vector<Opt>& sm, const std::vector<Opt>& raw, std::size_t i, std::size_t from,
                         std::size_t to, const char* what) {
    ASSERT_TRUE(sm[i].has_value()) << what << " row " << i;
    EXPECT_NEAR(diff_deg(*sm[i], circular_mean_deg(raw, from, to)), 0.0, 1e-9)
        << what << " row " << i << ": the window must be rows " << from << ".." << to;
  };
  expect_mean(tf_sm, tf, 100, 98, 102, "TF_C_SM");  // a full window
  expect_mean(tf_sm, tf, 9, 7, 9, "TF_C_SM");       // truncated before the NULL rows 10, 11
  expect_mean(tf_sm, tf, 12, 12, 14, "TF_C_SM");    // ... and after them
  expect_mean(tf_sm, tf, 149, 147, 149, "TF_C_SM");
  expect_mean(tf_sm, tf, 151, 151, 153, "TF_C_SM");
  for (std::size_t i : {10u, 11u, 150u}) {
    EXPECT_FALSE(tf_sm[i].has_value()) << i;
    EXPECT_FALSE(azi_sm[i].has_value()) << i;
  }
  expect_mean(azi_sm, azi, 199, 197, 199, "AZI_C_SM");  // row 200 has no azimuth
  expect_mean(azi_sm, azi, 201, 201, 203, "AZI_C_SM");
  EXPECT_FALSE(azi_sm[200].has_value());
  // Row 200 is a NULL row (its magnetometer): no smoothing crosses it, the
  // toolface's neither.
  expect_mean(tf_sm, tf, 199, 197, 199, "TF_C_SM next to the magnetometer's NULL row");
  expect_mean(tf_sm, tf, 201, 201, 203, "TF_C_SM next to the magnetometer's NULL row");
}

TEST_F(CliLas, AveragedFramesNeverCrossANullRowAndRewriteTheIndex) {
  LasSpec s = *spec_;
  const std::set<std::size_t> null_rows{10, 11, 150, 200};
  for (std::size_t i : {10u, 11u, 150u}) curve(s, "ACCX")->values[i] = "-999.25";
  curve(s, "MAGY")->values[200] = "-999.25";
  const auto out = correct_las(s, "nulls_avg", {"--average", "4"});
  if (out.curves.empty()) return;
  EXPECT_TRUE(out.warnings.empty()) << "STRT/STOP/STEP must describe the output: " << out.warnings.front();
  const auto navg_k = out.find_curve("NAVG");
  ASSERT_TRUE(navg_k.has_value());
  EXPECT_EQ(*navg_k, spec_->curves.size()) << "NAVG right after the input curves";
  const auto navg = out.numbers(*navg_k);
  const auto dept = las_curve(out, "DEPT"), accx = las_curve(out, "ACCX"), inc = las_curve(out, "INC");
  const auto flag = las_curve(out, "FLAG");
  const auto gr = out.curves[*out.find_curve("GR")].text.strings();
  std::size_t start = 0;
  std::vector<std::size_t> starts;
  for (std::size_t f = 0; f < out.rows(); ++f) {
    ASSERT_TRUE(navg[f].has_value());
    const std::size_t n = std::size_t(*navg[f]);
    ASSERT_GE(n, 1u);
    ASSERT_LE(n, 4u);
    ASSERT_LE(start + n, kRows);
    starts.push_back(start);
    std::size_t nulls = 0;
    double depth = 0, ax = 0;
    for (std::size_t i = start; i < start + n; ++i) {
      nulls += null_rows.count(i);
      depth += *plumb::csv::parse_number(s.curves[0].values[i]);
      if (!null_rows.count(i)) ax += *plumb::csv::parse_number(curve(s, "ACCX")->values[i]);
    }
    EXPECT_TRUE(nulls == 0 || nulls == n) << "frame " << f << " (rows " << start << "..) mixes NULL and other rows";
    ASSERT_TRUE(dept[f].has_value());
    EXPECT_NEAR(*dept[f], depth / double(n), 1e-9) << "frame " << f << ": the index is the frame's mean";
    EXPECT_EQ(gr[f], curve(s, "GR")->values[start]) << "frame " << f << ": other curves, the first row's text";
    if (nulls == 0) {
      ASSERT_TRUE(accx[f].has_value());
      EXPECT_NEAR(*accx[f], ax / double(n), 1e-15) << "frame " << f;
      EXPECT_FALSE(words_of_bits(flag[f]).count("null_input"));
    } else {
      EXPECT_TRUE(words_of_bits(flag[f]).count("null_input")) << "frame " << f;
      if (start != 200) {
        EXPECT_FALSE(inc[f].has_value()) << "frame " << f;
      }
    }
    start += n;
  }
  EXPECT_EQ(start, kRows) << "every input row is in one frame";
  // Frames of 4 from row 0: 0-3, 4-7, then 8-9 ends at the NULL row 10.
  EXPECT_TRUE(std::count(starts.begin(), starts.end(), 8u) && std::count(starts.begin(), starts.end(), 12u))
      << "a frame starts at row 8 and one at row 12";
  const auto* strt = out.well_item("STRT");
  const auto* stop = out.well_item("STOP");
  ASSERT_TRUE(strt && stop);
  EXPECT_NEAR(*plumb::csv::parse_number(strt->value), *dept.front(), 1e-9);
  EXPECT_NEAR(*plumb::csv::parse_number(stop->value), *dept.back(), 1e-9);
}

TEST_F(CliLas, AverageAutoPrintsItsRuleAndKeepsEveryRow) {
  CliResult r;
  const auto out = correct_las(*spec_, "auto", {"--average", "auto"}, &r);
  if (out.curves.empty()) return;
  EXPECT_NE(r.err.find("--average auto"), std::string::npos) << r.err;
  const auto navg = las_curve(out, "NAVG");
  double sum = 0;
  for (const auto& n : navg) {
    ASSERT_TRUE(n.has_value());
    EXPECT_LE(*n, 100.0);
    sum += *n;
  }
  EXPECT_EQ(sum, double(kRows));
  const auto& o = out.section('O')->lines;
  EXPECT_TRUE(std::any_of(o.begin(), o.end(), [](const std::string& l) { return l.find("--average auto") != l.npos; }))
      << "the rule in ~O";
}

// --- 4. malformed LAS -----------------------------------------------------------------

TEST_F(CliLas, MalformedLasExitsOneWithFileAndLineAndLeavesNoOutput) {
  LasSpec small = *spec_;
  for (auto& c : small.curves) c.values.resize(20);
  const LasDoc good = make_las(small);
  const Strings good_lines = lines_of(good.text);
  auto join = [](const Strings& ls) {
    std::string t;
    for (const auto& l : ls) t += l + "\n";
    return t;
  };
  struct Case {
    std::string name, text;
    std::optional<std::size_t> line;
    std::string says = "";  // a part of the message
  };
  std::vector<Case> cases;
  {  // cut in the middle of the last data line
    std::string t = good.text;
    t.resize(t.size() - good_lines.back().size() / 2 - 1);
    cases.push_back({"truncated_row", t, good.row_line.back(), "values on a data line"});
  }
  {  // cut in the ~C section: no data
    Strings ls(good_lines.begin(), good_lines.begin() + std::ptrdiff_t(good.curve_line[3]));
    cases.push_back({"truncated_header", join(ls), std::nullopt, "~A"});
  }
  {  // row 5 lost its GR value
    Strings ls = good_lines;
    std::string& l = ls[good.row_line[5] - 1];
    l = l.substr(0, l.find_last_of(" \t"));
    cases.push_back({"wrong_count", join(ls), good.row_line[5], "8 values"});
  }
  {  // wrapped: the third step's last line has one value too many
    LasSpec w = small;
    w.wrap = true;
    const LasDoc wd = make_las(w);
    Strings ls = lines_of(wd.text);
    const std::size_t last_of_step = wd.row_line[3] - 1;  // the line before step 3 starts
    ls[last_of_step - 1] += " 1.5";
    cases.push_back({"wrap_does_not_add_up", join(ls), last_of_step, "does not add up"});
  }
  {
    std::mt19937_64 rng(99);
    std::string t(3000, '\0');
    for (auto& c : t) c = char(rng() & 0xff);
    cases.push_back({"garbage", t, std::nullopt});
    std::string h = good.text.substr(0, good.text.find("~A"));
    cases.push_back({"garbage_data", h + "~A\n" + t, std::nullopt});
  }
  // An empty file has no line: "FILE: what" (docs/cli.md: where no line applies).
  cases.push_back({"empty", "", std::nullopt, "empty file"});
  {  // ~A (with its data) before ~C
    const std::size_t c0 = good.text.find("~CURVE"), a0 = good.text.find("~A");
    const std::string t = good.text.substr(0, c0) + good.text.substr(a0) + good.text.substr(c0, a0 - c0);
    const std::size_t a_line = std::size_t(std::count(t.begin(), t.begin() + std::ptrdiff_t(t.find("~A")), '\n')) + 1;
    cases.push_back({"data_before_curves", t, a_line, "~C"});
  }
  {  // a value that is not a number in a triad curve
    Strings ls = good_lines;
    std::string& l = ls[good.row_line[7] - 1];
    const std::string accx = small.curves[2].values[7];
    l.replace(l.find(accx), accx.size(), "ERR");
    cases.push_back({"text_in_accx", join(ls), good.row_line[7], "ACCX"});
  }
  {
    std::string t = good.text;
    t.replace(t.find("2.0 : CWLS"), 3, "3.0");
    cases.push_back({"las3", t, 2, "LAS 3.0"});
  }
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir d;
    const std::string in = d.write(c.name + ".las", c.text);
    for (const Strings& cmd :
         {Strings{"correct", table_, in, "-o", d.file("out.las")}, Strings{"angles", in, "-o", d.file("out.csv")}}) {
      SCOPED_TRACE(cmd[0]);
      const auto r = run_plumb(cmd);
      if (c.name == "empty") {
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(r.err.rfind("plumb: error: " + in + ": ", 0), 0u) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
      } else {
        expect_one_error_line(r, in, c.line, c.name);
      }
      EXPECT_NE(r.err.find(c.says), std::string::npos) << c.name << ": " << r.err;
      EXPECT_EQ(plumb::test::list_dir(d.path()), Strings{c.name + ".las"}) << "no output, no temporary file";
    }
  }
}

// --- 5. formats -------------------------------------------------------------------------

TEST_F(CliLas, LasToCsvKeepsTheInputTextAndTheHeaderAsComments) {
  const std::string out = dir_->file("las_to.csv");
  auto r = correct(run_las_, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = plumb::test::read_file(out);
  const auto t = plumb::test::parse_csv(text);
  Strings header;
  for (const auto& c : spec_->curves) header.push_back(c.mnemonic);
  for (const char* c :
       {"inc_deg", "tf_deg", "azi_deg", "gtotal", "btotal", "dip_deg", "gtf_deg", "mtf_deg", "tf_ref_deg",
        "inc_corr_deg", "tf_corr_deg", "azi_corr_deg", "gtf_corr_deg", "mtf_corr_deg", "tf_ref_corr_deg", "flags"})
    header.push_back(c);
  EXPECT_EQ(t.header, header);
  ASSERT_EQ(t.rows.size(), kRows);
  for (std::size_t i = 0; i < kRows; ++i)
    for (std::size_t k = 0; k < spec_->curves.size(); ++k)
      ASSERT_EQ(t.rows[i][k], spec_->curves[k].values[i]) << spec_->curves[k].mnemonic << " row " << i;
  // The computed columns: the CSV path's texts exactly.
  for (const char* c :
       {"inc_deg", "tf_deg", "azi_deg", "gtotal", "btotal", "dip_deg", "gtf_deg", "mtf_deg", "tf_ref_deg",
        "inc_corr_deg", "tf_corr_deg", "azi_corr_deg", "gtf_corr_deg", "mtf_corr_deg", "tf_ref_corr_deg", "flags"})
    for (std::size_t i = 0; i < kRows; ++i)
      ASSERT_EQ(t.rows[i][t.col(c)], ref_correct_->rows[i][ref_correct_->col(c)]) << c << " row " << i;
  // The LAS header before the CSV header, as '#' lines.
  const Strings ls = lines_of(text);
  for (const std::string& want : {spec_->well[1], spec_->params[0], spec_->other[0]}) {
    const bool found = std::any_of(ls.begin(), ls.end(), [&](const std::string& l) {
      return !l.empty() && l[0] == '#' && l.find(want.substr(want.find_first_not_of(' '))) != l.npos;
    });
    EXPECT_TRUE(found) << "header line not in the '#' comments: " << want;
  }
}

TEST_F(CliLas, CsvToLasNamesTheIndexAndKeepsEveryColumn) {
  const std::string out = dir_->file("csv_to.las");
  auto r = correct(survey_csv_, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto las = read_las_path(out);
  EXPECT_TRUE(las.warnings.empty()) << las.warnings.front();
  ASSERT_FALSE(las.curves.empty());
  EXPECT_EQ(las.curves[0].mnemonic, "DEPT");
  EXPECT_EQ(las.curves[0].unit, "m");
  expect_same(las.numbers(0), csv_column(*survey_, "md"), "DEPT = md", 0.0, false);
  for (const auto& col : survey_->header)
    if (col != "md") expect_same(las_curve(las, col), csv_column(*survey_, col), col, 0.0, false);
  expect_correct_curves(las);
  // simulate's comments in ~O
  const auto& o = las.section('O')->lines;
  EXPECT_TRUE(std::any_of(o.begin(), o.end(),
                          [](const std::string& l) { return l.find("plumb simulate survey --seed 3") != l.npos; }));
  // To stdout with --format las: the same curves.
  r = run_plumb(correct_args(survey_csv_, "-", {"--format", "las"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto stdout_las = read_las_text(r.out, "stdout");
  ASSERT_EQ(stdout_las.curves.size(), las.curves.size());
  for (std::size_t k = 0; k < las.curves.size(); ++k) EXPECT_TRUE(stdout_las.curves[k].text == las.curves[k].text);
}

TEST_F(CliLas, CsvToLasIndexTimeOrCountAndTextColumnsAsCodes) {
  // t only: TIME .s; neither md nor t: INDEX 1, 2, ...; station: codes.
  const std::string csv_t = dir_->write("t.csv", "t,gx,gy,gz\n0.5,0.1,0,9.8\n1.5,0,0.1,9.8\n2.5,-0.1,0,9.8\n");
  auto r = run_plumb({"angles", csv_t, "-o", dir_->file("t.las")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto las = read_las_path(dir_->file("t.las"));
  EXPECT_EQ(las.curves[0].mnemonic, "TIME");
  EXPECT_EQ(las.curves[0].unit, "s");
  EXPECT_EQ(las.numbers(0), (std::vector<Opt>{0.5, 1.5, 2.5}));
  expect_same(las_curve(las, "TF"), {90.0, 0.0, 270.0}, "TF (eq. 1: atan2(gx, gy))", 1e-12);

  const std::string csv_s = dir_->write(
      "s.csv", "station,gx,gy,gz\nST_ALPHA,0.1,0,9.8\nST_ALPHA,0.1,0,9.8\nST_BETA,0,0.1,9.8\nST_ALPHA,0,-0.1,9.8\n");
  r = run_plumb({"angles", csv_s, "-o", dir_->file("s.las")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  las = read_las_path(dir_->file("s.las"));
  EXPECT_EQ(las.curves[0].mnemonic, "INDEX");
  EXPECT_EQ(las.numbers(0), (std::vector<Opt>{1.0, 2.0, 3.0, 4.0}));
  const auto st = las_curve(las, "station");
  ASSERT_EQ(st.size(), 4u);
  ASSERT_TRUE(st[0] && st[2]);
  EXPECT_EQ(st[0], st[1]);
  EXPECT_EQ(st[0], st[3]);
  EXPECT_NE(st[0], st[2]);
  const std::set<double> codes{*st[0], *st[2]};
  EXPECT_EQ(codes, (std::set<double>{1.0, 2.0}));
  const auto& o = las.section('O')->lines;
  for (const auto& [name, code] :
       {std::pair{std::string("ST_ALPHA"), *st[0]}, std::pair{std::string("ST_BETA"), *st[2]}})
    EXPECT_TRUE(std::any_of(o.begin(), o.end(),
                            [&, name = name, code = code](const std::string& l) {
                              return l.find(name) != l.npos && l.find(fmt::format("{}", code)) != l.npos;
                            }))
        << "~O has no line for code " << code << " = " << name;
}

TEST_F(CliLas, LasOnStandardInputIsRecognisedByItsContent) {
  // CSV requested on stdout; then LAS by default (the input's format).
  auto r = run_plumb({"angles", "-", "--format", "csv"}, doc_->text);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code == 0) {
    const auto t = plumb::test::parse_csv(r.out);
    EXPECT_EQ(t.header.front(), "DEPT");
    EXPECT_EQ(t.rows.size(), kRows);
  }
  r = run_plumb({"correct", table_, "-", "--method", "spline", "--max-inc", "6", "--digits", "12"}, doc_->text);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code == 0) expect_correct_curves(read_las_text(r.out, "stdout"));
  // Said explicitly, it reads.
  r = run_plumb({"angles", "-", "--input-format", "las", "--format", "csv"}, doc_->text);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CliLas, FormatsByExtensionByFlagAndByContent) {
  // LAS in, other extension with --format csv -> CSV.
  auto r = correct(run_las_, dir_->file("out.txt"), {"--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(plumb::test::parse_csv(plumb::test::read_file(dir_->file("out.txt"))).header.front(), "DEPT");
  // LAS in, other extension, no --format -> the input's format.
  r = correct(run_las_, dir_->file("out.dat"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_las_path(dir_->file("out.dat")).rows(), kRows);
  // .LAS in capitals; stdout from LAS input -> LAS.
  const std::string caps = dir_->write("RUN2.LAS", doc_->text);
  r = run_plumb({"angles", caps});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_las_text(r.out, "stdout").rows(), kRows);
  // A LAS with another extension, by content; a comment line before ~V.
  const std::string txt = dir_->write("run.txt", "# exported by the acquisition system\n\n" + doc_->text);
  r = run_plumb({"angles", txt, "-o", dir_->file("txt_out.las")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_las_path(dir_->file("txt_out.las")).rows(), kRows);
  // --input-format overrides the extension both ways.
  const std::string csv_named_las = dir_->write("really_csv.las", "gx,gy,gz\n0,0.1,9.8\n");
  r = run_plumb({"angles", csv_named_las, "--input-format", "csv", "-o", "-", "--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(plumb::test::parse_csv(r.out).rows.size(), 1u);
  const std::string las_named_csv = dir_->write("really_las.csv", doc_->text);
  r = run_plumb({"angles", las_named_csv, "--input-format", "las", "-o", dir_->file("rl.las")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_las_path(dir_->file("rl.las")).rows(), kRows);
  // CSV in, stdout: CSV (the input's format).
  r = run_plumb({"angles", survey_csv_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(plumb::test::parse_csv(r.out).header.front(), "md");
  // Bad format names are usage errors.
  EXPECT_EQ(run_plumb({"angles", run_las_, "--format", "xml"}).exit_code, 2);
  EXPECT_EQ(run_plumb({"angles", run_las_, "--input-format", "dlis"}).exit_code, 2);
  // An empty triad field in a CSV is still refused.
  const std::string gap = dir_->write("gap.csv", "gx,gy,gz\n0,,9.8\n");
  r = run_plumb({"angles", gap, "-o", dir_->file("gap.las")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_->file("gap.las")));
}

// --- 6. curve mapping ----------------------------------------------------------------

LasSpec renamed(const LasSpec& base, const Strings& names) {
  LasSpec s = base;
  for (std::size_t k = 0; k < 6; ++k) s.curves[2 + k].mnemonic = names[k];
  return s;
}

TEST_F(CliLas, DefaultMnemonicsAreRecognisedAndNamed) {
  CliResult r;
  auto out = correct_las(*spec_, "defaults", {}, &r);
  if (!out.curves.empty()) expect_correct_curves(out);
  EXPECT_TRUE(has_line(r.err, "plumb: note: " + dir_->file("defaults.las") +
                                  ": gx=ACCX [m/s2], gy=ACCY [m/s2], gz=ACCZ [m/s2], bx=MAGX [nT], by=MAGY [nT], "
                                  "bz=MAGZ [nT]"))
      << r.err;
  for (const Strings& names :
       {Strings{"GX", "GY", "GZ", "BX", "BY", "BZ"}, Strings{"ACC_X", "ACC_Y", "ACC_Z", "MAG_X", "MAG_Y", "MAG_Z"},
        Strings{"ACCELX", "ACCELY", "ACCELZ", "HX", "HY", "HZ"}, Strings{"accx", "accy", "accz", "mx", "my", "mz"}}) {
    const std::string name = "names_" + names[0];
    SCOPED_TRACE(name);
    out = correct_las(renamed(*spec_, names), name, {}, &r);
    if (out.curves.empty()) continue;
    expect_correct_curves(out);
    const std::string note = fmt::format("gx={} [m/s2], gy={} [m/s2], gz={} [m/s2], bx={} [nT], by={} [nT], bz={} [nT]",
                                         names[0], names[1], names[2], names[3], names[4], names[5]);
    EXPECT_TRUE(has_line(r.err, "plumb: note: " + dir_->file(name + ".las") + ": " + note)) << r.err;
  }
}

TEST_F(CliLas, AmbiguousOrUnknownTriadCurves) {
  // Two candidates for gx: an error naming both and --curves.
  for (const auto& [a, b] : {std::pair<std::string, std::string>{"ACCX", "ACC_X"}, {"GX", "ACCX"}}) {
    LasSpec s = renamed(*spec_, {a, "ACCY", "ACCZ", "MAGX", "MAGY", "MAGZ"});
    s.curves.push_back({b, "m/s2", "SECOND X ACCELEROMETER", s.curves[2].values});
    const std::string in = dir_->write("two_" + b + ".las", make_las(s).text), out = dir_->file("two_out.las");
    const auto r = correct(in, out);
    EXPECT_EQ(r.exit_code, 1) << a << "+" << b << ": " << r.err;
    EXPECT_EQ(r.err.rfind("plumb: error: " + in + ":", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(a), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--curves"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // AX/AY/AZ are not taken for the accelerometer (AZ is often azimuth).
  {
    const std::string in =
        dir_->write("axayaz.las", make_las(renamed(*spec_, {"AX", "AY", "AZ", "MAGX", "MAGY", "MAGZ"})).text);
    const auto r = correct(in, dir_->file("axayaz_out.las"));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_->file("axayaz_out.las")));
    // ... but --curves names them (case-insensitively).
    const auto r2 = correct(in, dir_->file("axayaz_out.las"), {"--curves", "gx=ax,gy=ay,gz=az"});
    ASSERT_EQ(r2.exit_code, 0) << r2.err;
    expect_correct_curves(read_las_path(dir_->file("axayaz_out.las")));
  }
  // No magnetometer: angles without azimuth.
  {
    LasSpec s = *spec_;
    s.curves.erase(s.curves.begin() + 5, s.curves.begin() + 8);
    CliResult r;
    const auto out = correct_las(s, "nomag", {}, &r);
    if (!out.curves.empty()) {
      expect_same(las_curve(out, "TF_C"), csv_column(*ref_correct_, "tf_corr_deg"), "TF_C without magnetometer");
      for (const auto& a : las_curve(out, "AZI_C")) EXPECT_FALSE(a.has_value());
      for (const auto& f : las_curve(out, "FLAG")) EXPECT_TRUE(words_of_bits(f).count("no_magnetic"));
    }
  }
}

TEST_F(CliLas, CurvesMapsWithSignsAndCannotBeGivenWithAxes) {
  // --curves gx=-ACCY,gy=ACCX on the LAS = --axes gx=-gy,gy=gx on the CSV.
  const std::string out = dir_->file("signed.las"), ref = dir_->file("signed_ref.csv");
  auto r = correct(run_las_, out, {"--curves", "gx=-ACCY,gy=ACCX"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = correct(survey_csv_, ref, {"--axes", "gx=-gy,gy=gx"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto las = read_las_path(out);
  const auto t = plumb::test::parse_csv(plumb::test::read_file(ref));
  for (const auto& [m, c] : kAngleCurves) expect_same(las_curve(las, m), csv_column(t, c), m);
  for (const auto& [m, c] : kCorrectedCurves) expect_same(las_curve(las, m), csv_column(t, c), m);
  // Not the unmapped answer.
  EXPECT_GT(std::abs(diff_deg(*las_curve(las, "TF")[100], *csv_column(*ref_correct_, "tf_deg")[100])), 1.0);
  // Both flags: a usage error, no output.
  r = correct(run_las_, dir_->file("both.las"), {"--curves", kCurvesFlag, "--axes", "gx=gx"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_->file("both.las")));
  r = run_plumb({"angles", run_las_, "-o", dir_->file("both.las"), "--curves", kCurvesFlag, "--axes", "gx=gx"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_->file("both.las")));
  // --curves on a CSV matches the columns exactly.
  r = correct(survey_csv_, dir_->file("csv_curves.csv"), {"--curves", "gx=-gy,gy=gx"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(plumb::test::parse_csv(plumb::test::read_file(dir_->file("csv_curves.csv"))).rows, t.rows);
}

TEST_F(CliLas, AComputedMnemonicAlreadyInTheInputIsAnErrorAtItsLine) {
  LasSpec s = *spec_;
  s.curves.push_back({"INC", "deg", "INCLINATION FROM ANOTHER TOOL", Strings(kRows, "1.0")});
  const LasDoc d = make_las(s);
  const std::string in = dir_->write("inc.las", d.text), out = dir_->file("inc_out.las");
  const auto r = correct(in, out);
  expect_one_error_line(r, in, d.curve_line.back(), "INC twice");
  EXPECT_NE(r.err.find("INC"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // To CSV there is no clash: INC stays an input column.
  const auto r2 = correct(in, dir_->file("inc_out.csv"));
  EXPECT_EQ(r2.exit_code, 0) << r2.err;
}

TEST_F(CliLas, SuffixNamesTheComputedCurvesApart) {
  LasSpec s = *spec_;
  s.curves.push_back({"INC", "deg", "INCLINATION FROM ANOTHER TOOL", Strings(kRows, "1.0")});
  const auto out = correct_las(s, "suffix", {"--suffix", "_PL"});
  if (out.curves.empty()) return;
  EXPECT_EQ(out.curves[*out.find_curve("INC")].text.strings(), Strings(kRows, "1.0"));
  for (const auto& [m, c] : kAngleCurves) expect_same(las_curve(out, m + "_PL"), csv_column(*ref_correct_, c), m);
  for (const auto& [m, c] : kCorrectedCurves) expect_same(las_curve(out, m + "_PL"), csv_column(*ref_correct_, c), m);
}

TEST_F(CliLas, WithoutAnOSectionTheNotesAndFlagBitsGetOne) {
  LasSpec s = *spec_;
  s.other_section = false;
  const auto out = correct_las(s, "no_other");
  if (out.curves.empty()) return;
  ASSERT_NE(out.section('O'), nullptr);
  const auto& o = out.section('O')->lines;
  for (const auto& [bit, word] : kFlagBits)
    EXPECT_TRUE(std::any_of(o.begin(), o.end(),
                            [&, bit = bit, word = word](const std::string& l) {
                              return l.find(word) != l.npos && l.find(std::to_string(bit)) != l.npos;
                            }))
        << bit << " " << word;
  EXPECT_TRUE(std::any_of(o.begin(), o.end(), [](const std::string& l) { return l.find("method spline") != l.npos; }));
  expect_correct_curves(out);
}

TEST_F(CliLas, WrappedAndLas12RunsGiveTheSameCurves) {
  LasSpec w = *spec_;
  w.wrap = true;
  auto out = correct_las(w, "wrapped");
  if (!out.curves.empty()) {
    EXPECT_FALSE(out.wrapped) << "written one line per depth step";
    for (std::size_t k = 0; k < spec_->curves.size(); ++k)
      EXPECT_EQ(out.curves[k].text.strings(), spec_->curves[k].values) << spec_->curves[k].mnemonic;
    expect_correct_curves(out);
  }
  // LAS 1.2: ~W items hold the description before the colon.
  LasSpec old = *spec_;
  old.well = {" WELL.              WELL : SYNTH-1", " COMP.           COMPANY : PLUMB TEST CO"};
  std::string text = make_las(old).text;
  text.replace(text.find("2.0 : CWLS"), 3, "1.2");
  const std::string in = dir_->write("las12.las", text), path = dir_->file("las12_out.las");
  const auto r = correct(in, path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  out = read_las_path(path);
  EXPECT_EQ(out.version, "2.0");
  ASSERT_NE(out.well_item("WELL"), nullptr);
  EXPECT_EQ(out.well_item("WELL")->value, "SYNTH-1");
  EXPECT_EQ(out.well_item("COMP")->value, "PLUMB TEST CO");
  expect_correct_curves(out);
}

TEST_F(CliLas, AFailedRunLeavesAnExistingOutputAsItWas) {
  LasSpec s = *spec_;
  curve(s, "ACCZ")->values[100] = "n/a";
  const std::string in = dir_->write("na.las", make_las(s).text);
  const std::string out = dir_->write("na_out.las", "the previous run\n");
  const auto r = correct(in, out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(plumb::test::read_file(out), "the previous run\n");
}

TEST_F(CliLas, ReaderWarningsArePrintedWithFileAndLine) {
  LasSpec s = *spec_;
  s.stop = "99.9";
  const LasDoc d = make_las(s);
  const std::string in = dir_->write("stop.las", d.text);
  const auto r = correct(in, dir_->file("stop_out.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(fmt::format("plumb: warning: {}:{}: STOP", in, d.stop_line)), std::string::npos) << r.err;
}

TEST_F(CliLas, ATextCurveNotUsedIsCarriedAsWritten) {
  LasSpec s = *spec_;
  Strings lith;
  for (std::size_t i = 0; i < kRows; ++i) lith.push_back(i % 3 ? "SAND" : "SHALE");
  s.curves.push_back({"LITH", "", "LITHOLOGY", lith});
  const auto out = correct_las(s, "lith");
  if (out.curves.empty()) return;
  EXPECT_EQ(out.curves[*out.find_curve("LITH")].text.strings(), lith);
  expect_correct_curves(out);
}

}  // namespace
