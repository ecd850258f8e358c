// The column table (plumb/io/log_columns.hpp) against what follows it: the
// column list of docs/formats.md, the CSV header and the LAS ~C lines of
// `plumb angles` and `plumb correct` as a user runs them, and the kernel's
// text of a frame (src/io/frame_text.hpp).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/io/log_columns.hpp>

#include "cli_runner.hpp"
#include "io/frame_text.hpp"

namespace plumb {
namespace {

using test::run_plumb;
using test::TempDir;

std::vector<std::string> split_cells(const std::string& line) {
  // "| a | b |" -> {"a", "b"}; a cell may hold "\|".
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += "\\|";
      ++i;
    } else if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

// The rows of the table under the header `| column | LAS | unit | range | meaning |`.
std::vector<std::vector<std::string>> documented_columns() {
  std::ifstream in(PLUMB_DOCS_DIR "/formats.md");
  EXPECT_TRUE(in) << PLUMB_DOCS_DIR "/formats.md";
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line == "| column | LAS | unit | range | meaning |") {
      EXPECT_FALSE(in_table) << "two column tables";
      in_table = true;
      std::getline(in, line);  // |---|...
      continue;
    }
    if (!in_table) continue;
    if (line.empty() || line[0] != '|') break;
    rows.push_back(split_cells(line));
  }
  return rows;
}

std::string documented_unit(ColumnUnit unit) {
  switch (unit) {
    case ColumnUnit::deg:
      return "deg";
    case ColumnUnit::gravity:
      return "gx..gz";
    case ColumnUnit::magnetic:
      return "bx..bz";
    case ColumnUnit::none:
      break;
  }
  return "";
}

TEST(LogColumns, FormatsMdListsEveryColumnInTheTablesOrder) {
  const auto rows = documented_columns();
  ASSERT_EQ(rows.size(), output_columns.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const OutputColumn& c = output_columns[k];
    ASSERT_EQ(rows[k].size(), 5u) << k;
    EXPECT_EQ(rows[k][0], "`" + std::string(c.csv_name) + "`");
    EXPECT_EQ(rows[k][1], "`" + std::string(c.mnemonic) + "`");
    EXPECT_EQ(rows[k][2], documented_unit(c.unit)) << c.csv_name;
    EXPECT_EQ(rows[k][3], c.range) << c.csv_name;
  }
}

TEST(LogColumns, NamesAndMnemonicsAreUniqueAndLasSafe) {
  for (std::size_t i = 0; i < output_columns.size(); ++i) {
    const OutputColumn& c = output_columns[i];
    EXPECT_EQ(c.mnemonic.find_first_of(" \t.:"), std::string_view::npos) << c.mnemonic;
    EXPECT_EQ(c.csv_name.find_first_of(" ,\""), std::string_view::npos) << c.csv_name;
    // Exactly one source of value: the kernel's field, a smoothed column's source, or the flags / count.
    const int sources =
        (c.value != nullptr) + (c.smooths != nullptr) + (c.kind == ColumnKind::flags || c.kind == ColumnKind::count);
    EXPECT_EQ(sources, 1) << c.csv_name;
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(c.csv_name, output_columns[j].csv_name);
      EXPECT_NE(c.mnemonic, output_columns[j].mnemonic);
    }
  }
}

// The kernel's text of a frame holds the columns of its selection that the
// kernel computes, in the table's order: each value written once, where the
// table puts it.
TEST(LogColumns, FrameTextFollowsTheTable) {
  AnglesBlock b;
  double v = 1.0;
  for (const OutputColumn& c : output_columns)
    if (c.value) (b.*c.value).push_back(v++);  // each value its own number
  b.flags.push_back(0);
  const FlagWords words("none");
  for (const bool corrected : {false, true})
    for (const bool sd : {false, true})
      for (const bool located : {false, true}) {
        if (sd && !corrected) continue;
        const FrameTextFormat f{0, {false, corrected, sd, false, located}};
        struct Sink {
          std::vector<std::string> text;
          std::string& field() { return text.emplace_back(); }
        } sink;
        write_frame_text(b, 0, f, words, sink);
        std::vector<std::string> expected;
        for (const OutputColumn& c : output_columns) {
          if (c.kind == ColumnKind::count || c.smooths) continue;
          if (c.when == ColumnWhen::corrected && !corrected) continue;
          if (c.when == ColumnWhen::uncertainty && !sd) continue;
          if (c.when == ColumnWhen::located && !located) continue;
          if (c.when == ColumnWhen::located_corrected && !(located && corrected)) continue;
          expected.push_back(c.kind == ColumnKind::flags ? "none" : std::to_string(int((b.*c.value)[0])));
        }
        EXPECT_EQ(sink.text, expected) << corrected << sd << located;
        EXPECT_EQ(frame_column_count(f), expected.size());
      }
}

std::vector<std::string> csv_header(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') break;
  std::vector<std::string> names;
  std::stringstream fields(line);
  for (std::string f; std::getline(fields, f, ',');) names.push_back(f);
  return names;
}

// The mnemonic and unit of every ~C line.
std::vector<std::pair<std::string, std::string>> las_curves(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::pair<std::string, std::string>> curves;
  std::string line;
  bool in_c = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '~') {
      in_c = line.rfind("~C", 0) == 0;
      continue;
    }
    if (!in_c || line.empty() || line[0] == '#') continue;
    const auto dot = line.find('.');
    const auto blank = line.find_first_of(" :", dot);
    std::string mnemonic = line.substr(0, dot);
    mnemonic.erase(mnemonic.find_last_not_of(' ') + 1);
    curves.emplace_back(mnemonic, line.substr(dot + 1, blank - dot - 1));
  }
  return curves;
}

// What the table says a run's added columns are.
std::vector<const OutputColumn*> selected(const ColumnSelection& s) {
  std::vector<const OutputColumn*> out;
  for (const OutputColumn& c : output_columns)
    if (s.has(c.when)) out.push_back(&c);
  return out;
}

class LogColumnsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    auto r = run_plumb({"simulate", "stand", "--seed", "5", "-o", dir_->file("stand.csv")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_plumb({"calibrate", dir_->file("stand.csv"), "-o", dir_->file("table.json")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_plumb({"simulate", "survey", "--seed", "3", "--length", "20", "-o", dir_->file("survey.csv")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* LogColumnsCli::dir_ = nullptr;

TEST_F(LogColumnsCli, CsvHeaderAndLasCurvesAreTheTablesSelection) {
  const std::string survey = dir_->file("survey.csv"), table = dir_->file("table.json");
  const auto input_columns = csv_header(test::read_file(survey));
  struct Run {
    std::vector<std::string> args;
    ColumnSelection selection;
  };
  const std::vector<Run> runs{
      {{"angles", survey}, {}},
      {{"angles", survey, "--average", "3"}, {true}},
      {{"correct", table, survey, "--method", "spline"}, {false, true}},
      {{"correct", table, survey, "--method", "model", "--smooth", "3", "--average", "auto"},
       {true, true, false, true}},
      {{"correct", table, survey, "--method", "spline", "--sigma", "1e-4,1e-4,1e-4", "--mag-sigma", "1e-4,1e-4,1e-4"},
       {false, true, true, false}},
      {{"angles", survey, "--lat", "10", "--lon", "20", "--date", "2026-03-01"}, {false, false, false, false, true}},
      {{"correct", table, survey, "--method", "spline", "--sigma", "1e-4,1e-4,1e-4", "--mag-sigma", "1e-4,1e-4,1e-4",
        "--lat", "10", "--lon", "20", "--date", "2026-03-01"},
       {false, true, true, false, true}},
  };
  for (const Run& run : runs) {
    const auto expected = selected(run.selection);
    for (const bool las : {false, true}) {
      std::vector<std::string> args = run.args;
      const std::string out = dir_->file(las ? "out.las" : "out.csv");
      args.insert(args.end(), {"-o", out});
      const auto r = run_plumb(args);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const std::string text = test::read_file(out);
      if (!las) {
        const auto header = csv_header(text);
        ASSERT_EQ(header.size(), input_columns.size() + expected.size()) << args[0];
        for (std::size_t k = 0; k < input_columns.size(); ++k) EXPECT_EQ(header[k], input_columns[k]);
        for (std::size_t k = 0; k < expected.size(); ++k)
          EXPECT_EQ(header[input_columns.size() + k], expected[k]->csv_name);
        continue;
      }
      const auto curves = las_curves(text);
      ASSERT_GE(curves.size(), expected.size());
      const std::size_t first = curves.size() - expected.size();
      for (std::size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(curves[first + k].first, expected[k]->mnemonic);
        // A CSV input states no unit for the triads: GTOT and BTOT have none.
        EXPECT_EQ(curves[first + k].second, expected[k]->unit == ColumnUnit::deg ? "deg" : "") << expected[k]->mnemonic;
      }
    }
  }
}

TEST_F(LogColumnsCli, HelpListsEveryColumnOfTheCommand) {
  for (const bool corrected : {false, true}) {
    const auto r = run_plumb({corrected ? "correct" : "angles", "--help"});
    ASSERT_EQ(r.exit_code, 0);
    std::size_t at = 0;
    for (const OutputColumn& c : output_columns) {
      const bool has =
          c.when == ColumnWhen::always || c.when == ColumnWhen::averaged || c.when == ColumnWhen::located || corrected;
      const auto found = r.out.find("  " + std::string(c.csv_name) + " (LAS " + std::string(c.mnemonic), at);
      EXPECT_EQ(found != std::string::npos, has) << c.csv_name;
      if (found != std::string::npos) at = found;  // in the table's order
    }
  }
}

}  // namespace
}  // namespace plumb
