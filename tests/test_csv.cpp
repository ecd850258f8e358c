// Samples CSV reading and writing (docs/formats.md), frames, axis mapping.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <tuple>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "cli_runner.hpp"
#include "parameter_error.hpp"

namespace plumb::csv {
namespace {

std::string message_of(const std::string& text) {
  std::istringstream in(text);
  try {
    Reader r(in, "f.csv");
    Row row;
    while (r.next(row))
      for (std::size_t c = 0; c < row.fields.size(); ++c) (void)r.number(row, c);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvReader, HeaderCommentsCrlfAndQuotes) {
  std::istringstream in(
      "# made by hand\r\n\r\nstation,gx,gy,gz,note\r\n# mid comment\r\nA, 1,2,3,\"x, \"\"y\"\"\"\r\n");
  Reader r(in, "f.csv");
  EXPECT_EQ(r.header(), (std::vector<std::string>{"station", "gx", "gy", "gz", "note"}));
  EXPECT_EQ(r.leading_comments(), std::vector<std::string>{"made by hand"});
  EXPECT_EQ(r.header_line(), 3u);
  Row row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 5u);
  EXPECT_EQ(row.fields[1], "1");
  EXPECT_EQ(row.fields[4], "x, \"y\"");
  EXPECT_EQ(r.number(row, 3), 3.0);
  EXPECT_FALSE(r.next(row));
}

TEST(CsvReader, NumbersAreParsedExactly) {
  // from_chars rounds correctly: the shortest round-trip text reads back bit-exact.
  for (double v : {0.1, 1.0 / 3.0, 1.274e-4, -2.2250738585072014e-308, 9.8066500000000001, 123456789.123456789}) {
    const auto text = format_number(v);
    const auto back = parse_number(text);
    ASSERT_TRUE(back) << text;
    EXPECT_EQ(*back, v) << text;
  }
  EXPECT_EQ(*parse_number("+1.5e3"), 1500.0);
  EXPECT_EQ(*parse_number(" 2 "), 2.0);
  for (const char* bad : {"", "abc", "1.0x", "nan", "NaN", "inf", "-inf", "0x10", "1e999", "1,5", "--1"})
    EXPECT_FALSE(parse_number(bad)) << bad;
}

TEST(CsvReader, MissingColumnNamesTheColumnAndHeaderLine) {
  std::istringstream in("gx,gy\n1,2\n");
  Reader r(in, "f.csv");
  try {
    (void)r.require("gz");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "f.csv:1: missing required column 'gz'");
  }
}

TEST(CsvReader, TextInNumberFieldNamesLineColumnAndValue) {
  EXPECT_EQ(message_of("gx,gy,gz\n1,2,3\n1,abc,3\n"), "f.csv:3: column 'gy': 'abc' is not a finite number");
}

// An integer column (tilt, roll) holds a 64-bit integer: beyond it the
// value is out of range, not "not an integer".
TEST(CsvReader, IntegerBeyond64BitsIsOutOfRange) {
  auto integer_message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      Reader r(in, "f.csv");
      Row row;
      while (r.next(row)) (void)r.integer(row, 0);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(integer_message("roll\n9223372036854775807\n"), "");
  EXPECT_EQ(integer_message("roll\n9223372036854775808\n"),
            "f.csv:2: column 'roll': '9223372036854775808' is out of range (an integer from -9223372036854775808 to "
            "9223372036854775807)");
  EXPECT_EQ(integer_message("roll\n1.5\n"), "f.csv:2: column 'roll': '1.5' is not an integer");
}

TEST(CsvReader, NanAndInfAreRefused) {
  EXPECT_EQ(message_of("gx,gy,gz\n1,2,nan\n"), "f.csv:2: column 'gz': 'nan' is not a finite number");
  EXPECT_EQ(message_of("gx,gy,gz\ninf,2,3\n"), "f.csv:2: column 'gx': 'inf' is not a finite number");
}

TEST(CsvReader, ShortRowIsRefused) {
  EXPECT_EQ(message_of("gx,gy,gz\n1,2,3\n1,2\n"),
            "f.csv:3: row has 2 fields, the header has 3: column 'gz' is missing");
}

TEST(CsvReader, LongRowNamesTheExtraValue) {
  EXPECT_EQ(message_of("gx,gy,gz\n1,2,3,4\n"), "f.csv:2: row has 4 fields, the header has 3: extra value '4'");
}

TEST(CsvReader, EmptyFileAndCommentsOnlyAreRefused) {
  EXPECT_EQ(message_of(""), "f.csv: empty file: expected a header row");
  EXPECT_EQ(message_of("# nothing\n"), "f.csv: no header row: the file holds only comments");
}

TEST(CsvReader, DuplicateAndEmptyHeaderNamesAreRefused) {
  EXPECT_EQ(message_of("gx,gx\n"), "f.csv:1: column 'gx' appears twice in the header");
  EXPECT_EQ(message_of("gx,,gz\n"), "f.csv:1: header column 2 has no name");
}

TEST(CsvWriter, QuotesOnlyWhenNeededAndRoundTrips) {
  std::ostringstream out;
  write_row(out, {"a", "b,c", "say \"hi\"", " pad", ""});
  EXPECT_EQ(out.str(), "a,\"b,c\",\"say \"\"hi\"\"\",\" pad\",\n");
  const auto back = split_line(out.str().substr(0, out.str().size() - 1));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, (std::vector<std::string>{"a", "b,c", "say \"hi\"", " pad", ""}));
}

TEST(CsvWriter, RowWriterWritesTheBytesOfWriteRowAndFormatNumber) {
  // The same fields through both writers: numbers as format_number() spells
  // them, text quoted alike, comments and whole lines as given.
  const std::vector<double> numbers{0.016, -1.0 / 3.0, 1e-300,        9.81,
                                    0.0,   -0.0,       123456789.125, std::numeric_limits<double>::max()};
  std::ostringstream a, b;
  RowWriter w(a);
  w.comment("plumb simulate, seed 1");
  w.line("station,n,x,y");
  b << "# plumb simulate, seed 1\nstation,n,x,y\n";
  for (std::size_t k = 0; k + 1 < numbers.size(); ++k) {
    const std::string label = k % 2 ? "T0R01" : "a, \"b\"";
    w.text(label);
    w.integer(-static_cast<long long>(k));
    w.number(numbers[k]);
    w.number(numbers[k + 1]);
    w.end_row();
    write_row(b, {label, std::to_string(-static_cast<long long>(k)), format_number(numbers[k]),
                  format_number(numbers[k + 1])});
  }
  w.flush();
  EXPECT_EQ(a.str(), b.str());
  EXPECT_NE(a.str().find("\"a, \"\"b\"\"\",0,0.016,-0.3333333333333333\n"), std::string::npos) << a.str();
}

TEST(CsvWriter, RowWriterFlushesLargeOutputsInBlocks) {
  std::ostringstream out;
  RowWriter w(out);
  std::size_t rows = 0;
  while (out.str().empty()) {
    w.number(0.1234567890123);
    w.end_row();
    ++rows;
  }
  EXPECT_GT(out.str().size(), std::size_t(1) << 20);  // a block went out before flush()
  w.flush();
  EXPECT_EQ(out.str().size(), rows * std::string("0.1234567890123\n").size());
}

TEST(FrameReader, AveragesWithinStationOnly) {
  std::istringstream in(
      "station,t,gx,gy,gz,label\n"
      "A,0,1,0,1,a0\nA,1,3,0,1,a1\nA,2,5,0,1,a2\n"
      "B,3,0,2,1,b0\nB,4,0,4,1,b1\n");
  Reader r(in, "f.csv");
  FrameReader frames(r, AxisMap{}, 2);
  Frame f;
  std::vector<std::pair<std::size_t, double>> got;  // (count, mean gx or gy)
  std::vector<std::string> labels, times;
  while (frames.next(f)) {
    got.emplace_back(f.count, f.G.x + f.G.y);
    labels.push_back(f.fields[5]);
    times.push_back(f.fields[1]);
    EXPECT_FALSE(f.B);
  }
  ASSERT_EQ(got.size(), 3u);  // A:{0,1}, A:{2} (station ends), B:{3,4}
  EXPECT_EQ(got[0], (std::pair<std::size_t, double>{2, 2.0}));
  EXPECT_EQ(got[1], (std::pair<std::size_t, double>{1, 5.0}));
  EXPECT_EQ(got[2], (std::pair<std::size_t, double>{2, 3.0}));
  EXPECT_EQ(labels, (std::vector<std::string>{"a0", "a2", "b0"}));
  EXPECT_EQ(times, (std::vector<std::string>{"0.5", "2", "3.5"}));
}

TEST(FrameReader, AxisMapAppliesColumnsAndSigns) {
  std::istringstream in("Ax,Ay,Az,Mx,My,Mz\n0.1,0.2,0.9,0.4,0.5,0.6\n");
  Reader r(in, "f.csv");
  FrameReader frames(r, AxisMap::parse("gx=-Ay,gy=Ax,gz=Az,bx=Mx,by=-My,bz=Mz"), 1, true);
  Frame f;
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(f.G.x, -0.2);
  EXPECT_EQ(f.G.y, 0.1);
  EXPECT_EQ(f.G.z, 0.9);
  ASSERT_TRUE(f.B);
  EXPECT_EQ(f.B->y, -0.5);
}

TEST(FrameReader, IncompleteMagnetometerAndZeroGravityAreRefused) {
  std::istringstream a("gx,gy,gz,bx,by\n0,0,1,1,1\n");
  Reader ra(a, "f.csv");
  EXPECT_THROW(FrameReader(ra, AxisMap{}, 1), DataError);
  std::istringstream b("gx,gy,gz\n0,0,0\n");
  Reader rb(b, "f.csv");
  FrameReader fb(rb, AxisMap{}, 1);
  Frame f;
  try {
    fb.next(f);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv:2: gravity reading (0, 0, 0) has zero length: no direction");
  }
}

TEST(FrameReader, AverageBelowOneNamesTheParameter) {
  std::istringstream in("gx,gy,gz\n0,0,1\n");
  Reader r(in, "f.csv");
  EXPECT_EQ(test::expect_parameter_error([&] { FrameReader(r, AxisMap{}, 0); }, "average"),
            "the number of rows per frame must be at least 1");
}

TEST(StationMeans, TooFewSamplesNamesTheStationAndTheQuantity) {
  std::istringstream in("station,gx,gy,gz\nA,0,0,1\nA,0,0,1\nB,0,0,1\n");
  Reader r(in, "stand.csv");
  try {
    read_station_means(r, AxisMap{}, false, 2, {});
    FAIL() << "a station with fewer samples than to average was accepted";
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "stand.csv:4: station 'B' has 1 samples, fewer than the 2 to average");
  }
}

TEST(AxisMap, ParseRejectsBadItemsWithTheirText) {
  auto parse = [](const char* text) { return [text] { AxisMap::parse(text); }; };
  EXPECT_EQ(test::expect_parameter_error(parse("gq=Ax"), "axes"),
            "axis mapping: unknown channel 'gq' (expected gx, gy, gz, bx, by or bz)");
  EXPECT_EQ(test::expect_parameter_error(parse("gx"), "axes"),
            "axis mapping: 'gx' is not of the form CHANNEL=[+|-]COLUMN");
  test::expect_parameter_error(parse("gx=Ax,gx=Ay"), "axes");
  test::expect_parameter_error(parse("gx=A,gy=A"), "axes");
  test::expect_parameter_error(parse("gx=-"), "axes");
  EXPECT_TRUE(AxisMap::parse("").is_identity());
  EXPECT_EQ(AxisMap::parse("gx=-Ay").to_string(), "gx=-Ay,gy=gy,gz=gz,bx=bx,by=by,bz=bz");
}

// append_fixed and append_significant against fmt's own "{:.Nf}" and
// "{:.Ng}" (exact decimal expansion of the double; the same text as printf):
// random values over the ranges plumb writes, and the halves.
TEST(CsvNumbers, AppendFixedIsFmtsFixedText) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-400.0, 400.0), exponent(-14.0, 3.0);
  for (int i = 0; i < 200000; ++i) {
    const int decimals = i % (max_fixed_decimals + 1);
    double v = i % 3 == 0 ? angle(rng) : std::pow(10.0, exponent(rng)) * (i % 2 ? 1 : -1);
    if (i % 7 == 0) v = std::round(v * std::pow(10.0, decimals) * 2.0) / (2.0 * std::pow(10.0, decimals));  // halves
    std::string got;
    append_fixed(got, v, decimals);
    std::string want = fmt::format("{:.{}f}", v, decimals);
    if (want.front() == '-' && want.find_first_not_of("-0.") == std::string::npos) want.erase(0, 1);  // no "-0"
    ASSERT_EQ(got, want) << fmt::format("{:.17g} with {} decimals", v, decimals);
  }
  for (const auto& [v, d, want] :
       std::vector<std::tuple<double, int, std::string>>{{0.5, 0, "0"},
                                                         {1.5, 0, "2"},
                                                         {2.5, 0, "2"},
                                                         {0.125, 2, "0.12"},
                                                         {0.375, 2, "0.38"},
                                                         {-1e-9, 6, "0.000000"},
                                                         {-0.0, 3, "0.000"},
                                                         {359.9999996, 6, "360.000000"},
                                                         {1e20, 2, "100000000000000000000.00"}}) {
    std::string got;
    append_fixed(got, v, d);
    EXPECT_EQ(got, want) << v;
  }
  std::string wrapped;
  append_fixed(wrapped, 359.9999996, 6, 360);
  EXPECT_EQ(wrapped, "0.000000");
  wrapped.clear();
  append_fixed(wrapped, 359.999999, 6, 360);
  EXPECT_EQ(wrapped, "359.999999");
  std::string none;
  append_fixed(none, std::numeric_limits<double>::quiet_NaN(), 6);
  append_fixed(none, std::numeric_limits<double>::infinity(), 6);
  EXPECT_EQ(none, "");
}

// parse_number reads the common form [-]DIGITS[.DIGITS] by a path of its
// own (at most 15 digits); every text must give the double std::from_chars
// gives (the correctly rounded value), and the forms outside that path must
// be read or refused as before: random decimals of 1 to 20 digits with a
// point anywhere, and the texts at the path's edges.
TEST(CsvNumbers, ParseNumberIsFromCharsForPlainDecimals) {
  const auto from_chars = [](std::string_view t) {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    EXPECT_TRUE(ec == std::errc() && ptr == t.data() + t.size()) << t;
    return v;
  };
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> digit(0, 9), count(1, 20);
  for (int i = 0; i < 200000; ++i) {
    const int n = count(rng);
    std::string t = i % 2 ? "-" : "";
    for (int k = 0; k < n; ++k) t += static_cast<char>('0' + digit(rng));
    if (n > 1 && i % 5) t.insert(t.size() - static_cast<std::size_t>(1 + i % (n - 1)), ".");
    const auto got = parse_number(t);
    ASSERT_TRUE(got) << t;
    const double want = from_chars(t);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(*got), std::bit_cast<std::uint64_t>(want)) << t;
  }
  // 2^53 + 1 (16 digits, beyond the exact path) and the 15-digit largest.
  EXPECT_EQ(*parse_number("9007199254740993"), 9007199254740992.0);
  EXPECT_EQ(*parse_number("999999999999999"), 999999999999999.0);
  EXPECT_EQ(*parse_number("0.1"), 0.1);
  EXPECT_EQ(*parse_number("-0.3"), -0.3);
  EXPECT_TRUE(std::signbit(*parse_number("-0.00")));
  for (const char* t : {"1.", ".5", "+2", " 3", "4 ", "1e3", "-.5"}) {
    const auto v = parse_number(t);
    ASSERT_TRUE(v) << t;
    std::string_view trimmed = t;
    while (trimmed.front() == ' ' || trimmed.front() == '+') trimmed.remove_prefix(1);
    while (trimmed.back() == ' ') trimmed.remove_suffix(1);
    EXPECT_EQ(*v, from_chars(trimmed)) << t;
  }
  for (const char* t : {"", "-", ".", "1..2", "1.2.3", "--1", "1-", "0x10", "1,5", "nan", "inf", "1e999"})
    EXPECT_FALSE(parse_number(t)) << "'" << t << "'";
}

// write_fixed's text fits max_fixed_chars for any double, and
// write_significant's max_significant_chars.
TEST(CsvNumbers, WrittenNumbersFitTheirRoom) {
  const double big = std::numeric_limits<double>::max();
  char buf[max_fixed_chars];
  const char* end = write_fixed(buf, -big, max_fixed_decimals);
  EXPECT_EQ(std::string(static_cast<const char*>(buf), end), fmt::format("{:.12f}", -big));
  EXPECT_LE(std::size_t(end - buf), max_fixed_chars);
  for (const double v : {-big, -std::numeric_limits<double>::denorm_min(), -1.2345678901234567e-308}) {
    char sig[max_significant_chars];
    const char* e = write_significant(sig, v, 17);
    EXPECT_EQ(std::string(static_cast<const char*>(sig), e), fmt::format("{:.17g}", v));
  }
}

TEST(CsvNumbers, AppendSignificantIsFmtsGeneralText) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> exponent(-7.0, 13.0);
  for (int i = 0; i < 200000; ++i) {
    const int digits = 1 + i % 12;
    double v = std::pow(10.0, exponent(rng)) * (i % 5 ? 1 : -1);
    if (i % 7 == 0) v = std::round(v * 1e3) / 1e3;  // short decimals: trailing zeros dropped
    std::string got;
    append_significant(got, v, digits);
    ASSERT_EQ(got, fmt::format("{:.{}g}", v, digits)) << fmt::format("{:.17g} to {} digits", v, digits);
  }
  for (const double v : {9.80665, 50000.0, 123456789.5, 123456788.5, 999999999.6, 1.0, 5.000000012e-5})
    for (const int digits : {1, 2, 6, 9}) {
      std::string got;
      append_significant(got, v, digits);
      EXPECT_EQ(got, fmt::format("{:.{}g}", v, digits)) << v << " to " << digits;
    }
}

TEST(CsvNumbers, AFieldStartingWithAHashIsQuoted) {
  // A row whose first field began with '#' would read back as a comment.
  EXPECT_EQ(quote("#7"), "\"#7\"");
  EXPECT_EQ(quote("a#7"), "a#7");
  std::istringstream in("label,gx\n" + quote("#7") + ",1\n");
  Reader r(in, "t.csv");
  Row row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.fields[0], "#7");
}

// parse_number: plain decimal text only, finite; a sign, a leading zero of
// a fraction and a negative zero kept.
TEST(CsvNumbers, ParseNumberTakesPlainFiniteDecimalsOnly) {
  for (const char* bad : {"-", ".", "1e", "1e+", "--1", "1.5.3", "0x10", "nan", "inf", "1e999", "+-"})
    EXPECT_FALSE(parse_number(bad).has_value()) << bad;
  EXPECT_EQ(*parse_number("0.000123"), 0.000123);
  EXPECT_TRUE(std::signbit(*parse_number("-0")));
}

}  // namespace
}  // namespace plumb::csv
