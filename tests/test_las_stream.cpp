// LasReader (plumb/io/las.hpp) on logs longer than its 1 MiB block: the depth
// steps, their lines and their texts come out as the generator wrote them,
// whatever falls on a block's edge (a CRLF cut between its two bytes, a
// wrapped depth step, a CP1252 byte, lone CR line ends). The expected values
// are the generator's own records of what it wrote, not the reader's output.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/las.hpp>

namespace plumb {
namespace {

constexpr std::size_t kBlock = std::size_t(1) << 20;  // the reader's block, docs/las.md

// A log as written: its text, and each depth step's values and first line.
struct Written {
  std::string text;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;
  std::size_t line_count = 0;  // lines of the text
};

std::string header(bool wrapped, const std::string& eol) {
  const std::vector<std::string> lines = {"~Version",
                                          " VERS. 2.0 : CWLS",
                                          wrapped ? " WRAP. YES : wrapped" : " WRAP. NO : one line",
                                          "~Well",
                                          " STRT.M 0 : start",
                                          " STOP.M 0 : stop (not the last depth: a warning)",
                                          " STEP.M 1 : step",
                                          " NULL. -999.25 : null",
                                          "~Curve",
                                          " DEPT.M : depth",
                                          " A. : a",
                                          " B. : b",
                                          " C. : c",
                                          "~A"};
  std::string out;
  for (const std::string& l : lines) out += l + eol;
  return out;
}
constexpr std::size_t kHeaderLines = 14;

// Depth steps of fixed width ("%08d"), one line each or over `wrap` lines,
// with a comment line every 7th step; `pad` (>= 3 bytes) is a comment line
// written first, to put a chosen byte on the block's edge.
Written write_log(std::size_t rows, const std::string& eol, std::size_t wrap, std::size_t pad, bool cp1252) {
  Written w;
  w.text = header(wrap > 1, eol);
  std::size_t line = kHeaderLines + 1;
  if (pad > 0) {
    w.text += "#" + std::string(pad - 1 - eol.size(), '-') + eol;
    ++line;
  }
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<std::string> values = {fmt::format("{:08d}", r), fmt::format("{:08d}", 3 * r),
                                       fmt::format("{:08d}", 5 * r), fmt::format("{:08d}", 7 * r)};
    std::vector<std::string> as_read = values;
    if (cp1252 && r % 1000 == 999) {  // a byte invalid in UTF-8: CP1252 0xBA, U+00BA
      values[3] = "\xBA" + values[3].substr(1);
      as_read[3] = "\xC2\xBA" + values[3].substr(1);
    }
    w.lines.push_back(line);
    w.rows.push_back(as_read);
    if (wrap == 1) {
      w.text += values[0] + " " + values[1] + " " + values[2] + " " + values[3] + eol;
      ++line;
    } else {  // the index alone, then the rest over wrap - 1 lines
      w.text += values[0] + eol;
      ++line;
      for (std::size_t k = 1; k < 4; ++k) {
        w.text += " " + values[k];
        if (k == 3 || k % (wrap - 1) == 0) {
          w.text += eol;
          ++line;
        }
      }
    }
    if (r % 7 == 6) {
      w.text += "# comment" + eol;
      ++line;
    }
  }
  w.line_count = line - 1;
  return w;
}

void expect_read_as_written(const Written& w, const std::string& what) {
  std::istringstream in(w.text);
  LasReader reader(in, "s.las");
  EXPECT_TRUE(reader.header().curves[1].text.empty()) << "the header holds no values";
  std::vector<std::string_view> values;
  std::size_t line = 0, r = 0;
  while (reader.next(values, line)) {
    ASSERT_LT(r, w.rows.size()) << what;
    ASSERT_EQ(values.size(), 4u) << what;
    for (std::size_t k = 0; k < 4; ++k) ASSERT_EQ(values[k], w.rows[r][k]) << what << ": row " << r << " curve " << k;
    ASSERT_EQ(line, w.lines[r]) << what << ": row " << r;
    ++r;
  }
  EXPECT_EQ(r, w.rows.size()) << what;
  EXPECT_EQ(reader.rows(), w.rows.size()) << what;
  ASSERT_EQ(reader.warnings().size(), 1u) << what;
  EXPECT_EQ(reader.warnings()[0], fmt::format("s.las:6: STOP is 0 but the last index value is {}", w.rows.size() - 1))
      << what;
  EXPECT_FALSE(reader.next(values, line)) << "the end stays the end";
}

TEST(LasStream, OneLinePerStepOverManyBlocksWithEveryLineEnd) {
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    const Written w = write_log(150'000, eol, 1, 0, false);
    ASSERT_GT(w.text.size(), 5 * kBlock);
    expect_read_as_written(w, fmt::format("line end {}", eol == "\n" ? "LF" : eol == "\r" ? "CR" : "CRLF"));
  }
}

TEST(LasStream, ACrlfCutByTheBlocksEdge) {
  // Pad the log's start so that a line's CR is the block's last byte and
  // its LF the next block's first.
  const std::string eol = "\r\n";
  const Written first = write_log(60'000, eol, 1, 3, false);
  const std::size_t cr = first.text.rfind("\r\n", kBlock - 1);
  const std::size_t pad = 3 + (kBlock - 1 - cr);
  const Written w = write_log(60'000, eol, 1, pad, false);
  ASSERT_EQ(w.text.substr(kBlock - 1, 2), "\r\n") << "the test's own arithmetic";
  expect_read_as_written(w, "CRLF on the edge");
}

TEST(LasStream, WrappedStepsAcrossBlocksAndCp1252Bytes) {
  for (std::size_t wrap : {2, 4}) {
    for (std::size_t pad : {0, 3, 17, 29}) {  // the block's edge at different places in the steps
      const Written w = write_log(60'000, "\n", wrap, pad, true);
      expect_read_as_written(w, fmt::format("wrap over {} lines, pad {}", wrap, pad));
    }
  }
}

TEST(LasStream, ReadLasCollectsWhatTheReaderGives) {
  const Written w = write_log(40'000, "\r\n", 4, 0, true);
  std::istringstream in(w.text);
  const LasFile las = read_las(in, "s.las");
  ASSERT_EQ(las.rows(), w.rows.size());
  EXPECT_EQ(las.row_lines, w.lines);
  for (std::size_t r = 0; r < w.rows.size(); r += 997)
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(las.curves[k].text[r], w.rows[r][k]);
  EXPECT_EQ(las.warnings.size(), 1u);
}

// Reads `text` depth step by depth step until the reader throws: the steps
// read before, and the error (empty when none came).
struct ReadToError {
  std::size_t rows = 0;
  std::optional<DataError> error;
};
ReadToError read_to_error(const std::string& text) {
  std::istringstream in(text);
  LasReader reader(in, "s.las");
  std::vector<std::string_view> values;
  std::size_t line = 0;
  ReadToError r;
  try {
    while (reader.next(values, line)) ++r.rows;
  } catch (const DataError& e) {
    r.error = e;
  }
  return r;
}

TEST(LasStream, ATruncatedWrappedStepAtTheEndNamesTheLastLine) {
  Written w = write_log(60'000, "\n", 4, 0, false);
  w.text += "00999999\n 1";  // a depth step cut after two of its four values, no final line end
  const ReadToError r = read_to_error(w.text);
  ASSERT_TRUE(r.error.has_value()) << "a cut depth step";
  EXPECT_EQ(r.error->line(), w.line_count + 2) << "the file's last line";
  EXPECT_EQ(r.error->message(),
            fmt::format("truncated: the depth step from line {} has 2 of 4 values", w.line_count + 1));
  EXPECT_EQ(r.rows, w.rows.size()) << "every whole depth step before it";
}

TEST(LasStream, AnIndexErrorIsMetWhereItIs) {
  Written w = write_log(60'000, "\n", 1, 0, false);
  const std::size_t at = w.text.find("\n00050000 ");  // the index of step 50000
  ASSERT_NE(at, std::string::npos);
  w.text.replace(at + 1, 8, "-999.250");  // NULL as the index
  const ReadToError r = read_to_error(w.text);
  ASSERT_TRUE(r.error.has_value()) << "an index that is NULL";
  EXPECT_EQ(r.error->line(), w.lines[50000]);
  EXPECT_EQ(r.error->message(), "index DEPT value '-999.250' is the NULL value: the depth step has no index");
  EXPECT_EQ(r.rows, 50000u);
}

// One line per depth step written with every blank the reader takes (' ',
// tab, vertical tab, form feed, several of them, before the first value and
// after the last), values of 1 to 40 bytes ('#' and '~' inside them, a
// control byte, UTF-8), blank and comment lines between, CR, LF and CRLF
// line ends: the reader gives each step's values and line as they were
// written, whether its scan of 16 bytes at a time takes the line or it
// falls back to its scan byte by byte (a comment, a blank line, the last
// line without its line end).
TEST(LasStream, OneLineStepsWithEveryBlankAndValueShape) {
  std::mt19937_64 rng(23);
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::string blanks[] = {" ", "  ", "\t", " \t ", "\v", "\f", "        "};
  const std::string eols[] = {"\n", "\r\n", "\r"};
  const std::string inner = "0123456789.+-eE#~xA\x01\xC3\xA9";  // a value's bytes ("\xC3\xA9": U+00E9)
  for (const bool final_eol : {true, false}) {
    Written w;
    w.text = header(false, "\n");
    std::size_t line = kHeaderLines + 1;
    for (std::size_t r = 0; r < 20'000; ++r) {
      const std::string& eol = eols[pick(3)];
      if (pick(9) == 0) {  // a blank line or a comment between steps
        w.text += (pick(2) ? std::string(" \t") : std::string("  # a comment, ~ and all")) + eol;
        ++line;
      }
      std::vector<std::string> values = {fmt::format("{}", r)};
      for (std::size_t k = 1; k < 4; ++k) {
        std::string v;
        for (std::size_t n = 1 + pick(pick(4) ? 12 : 40); v.size() < n;) {
          const std::size_t c = pick(inner.size() - 1);
          v += inner[c] == '\xC3' ? std::string("\xC3\xA9") : std::string(1, inner[c]);
        }
        values.push_back(v);
      }
      std::string l = pick(4) ? "" : blanks[pick(7)];
      for (std::size_t k = 0; k < 4; ++k) l += (k ? blanks[pick(7)] : "") + values[k];
      if (pick(5) == 0) l += blanks[pick(7)];
      w.text += l + (r + 1 < 20'000 || final_eol ? eol : "");
      w.rows.push_back(values);
      w.lines.push_back(line++);
    }
    w.line_count = line - 1;
    expect_read_as_written(w, final_eol ? "the last line ended" : "the last line without its end");
  }
}

// A data line with a value too many or too few, however it is spaced, is
// refused at its line with its count.
TEST(LasStream, AWrongValueCountOnALineIsMetWhereItIs) {
  for (const std::string bad : {"1 2 3", "1\t2 3 4 5", "  1 2 3 4 5  ", "1 2\v3"}) {
    Written w = write_log(30'000, "\n", 1, 0, false);
    const std::size_t at = w.text.find("\n00020000 ");
    w.text.replace(at + 1, w.text.find('\n', at + 1) - at - 1, bad);
    const ReadToError r = read_to_error(w.text);
    ASSERT_TRUE(r.error.has_value()) << bad;
    EXPECT_EQ(r.error->line(), w.lines[20000]) << bad;
    const std::size_t count = bad.find('5') != std::string::npos ? 5 : 3;
    EXPECT_EQ(r.error->message(), fmt::format("{} values on a data line; the ~C section defines 4 curves", count));
    EXPECT_EQ(r.rows, 20000u);
  }
}

}  // namespace
}  // namespace plumb
