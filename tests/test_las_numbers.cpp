// LasFile::numbers() reads a plain decimal ("-0.123456") by its own fast
// path; every text must give what std::from_chars gives (after one optional
// '+' that no other sign follows, the whole text, finite), bit for bit, and every other text must be
// refused. The truth here is std::from_chars itself, over texts drawn at
// random: decimals of 1 to 17 digits with and without a point and a sign,
// strings of number characters and junk, and decimals with one byte damaged.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/las.hpp>

namespace plumb {
namespace {

std::optional<double> from_chars_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) return std::nullopt;  // two signs: "+-1"
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

LasFile one_curve(const std::vector<std::string>& texts) {
  LasFile las;
  las.file = "t.las";
  las.curves.push_back({"X", "", "", "", {}});
  for (std::size_t i = 0; i < texts.size(); ++i) {
    las.curves[0].text.push_back(texts[i]);
    las.row_lines.push_back(i + 1);
  }
  return las;
}

std::vector<std::string> texts() {
  std::vector<std::string> out = {"0",
                                  "-0",
                                  "0.0",
                                  "-0.0",
                                  "+1.5",
                                  "+-1.5",
                                  "++1.5",
                                  "+-0",
                                  "1.",
                                  ".5",
                                  "-.5",
                                  "00000000000000.1",
                                  "999999999999999",
                                  "9999999999999999",
                                  "123456789012345",
                                  "1234567890123456",
                                  "1.23456789012345",
                                  "12345678.9012345",
                                  "0.000000000000001",
                                  "0.0000000000000000000001",
                                  "1.2345678901234567",
                                  "-999.25",
                                  "100099.9000",
                                  "1e5",
                                  "1.5E-3",
                                  "1e400",
                                  "nan",
                                  "inf",
                                  "1..2",
                                  "1.2.3",
                                  "--1",
                                  "-",
                                  "+",
                                  ".",
                                  "1.:5",
                                  "12:30",
                                  "0x10"};
  std::mt19937_64 rng(20261215);
  const std::string alphabet = "0123456789.-+eE:/ x\x7f\xff\x80";
  for (int i = 0; i < 200000; ++i) {
    std::string s;
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) {
      const std::size_t n = 1 + rng() % 18;
      for (std::size_t k = 0; k < n; ++k) s += alphabet[rng() % alphabet.size()];
    } else {
      if (rng() % 2) s += '-';
      const std::size_t n = 1 + rng() % 17, point = rng() % (n + 2);
      for (std::size_t k = 0; k < n; ++k) {
        if (k == point) s += '.';
        s += static_cast<char>('0' + rng() % 10);
      }
      if (kind == 2) s[rng() % s.size()] = static_cast<char>(1 + rng() % 255);
    }
    out.push_back(s);
  }
  return out;
}

TEST(LasNumbers, EveryTextGivesWhatFromCharsGives) {
  std::vector<std::string> valid, refused;
  for (const std::string& s : texts()) (from_chars_number(s) ? valid : refused).push_back(s);
  ASSERT_GT(valid.size(), 50000u);
  ASSERT_GT(refused.size(), 50000u);
  const LasFile las = one_curve(valid);
  const std::vector<std::optional<double>> got = las.numbers(0);
  ASSERT_EQ(got.size(), valid.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < valid.size(); ++i) {
    const double want = *from_chars_number(valid[i]);
    if (!got[i] || std::memcmp(&want, &*got[i], sizeof want) != 0) {
      if (++wrong <= 10) ADD_FAILURE() << "'" << valid[i] << "': got " << got[i].value_or(-1) << ", want " << want;
    }
  }
  EXPECT_EQ(wrong, 0u);
  std::size_t accepted = 0;
  for (const std::string& s : refused) {
    const LasFile one = one_curve({s});
    try {
      (void)one.numbers(0);
      if (++accepted <= 10) ADD_FAILURE() << "'" << s << "' read as a number";
    } catch (const DataError&) {
    }
  }
  EXPECT_EQ(accepted, 0u);
}

TEST(LasNumbers, TheNullValueIsAbsentAndASignedZeroKeepsItsSign) {
  LasFile las = one_curve({"-999.25", "-999.250", "-0.0", "12.5"});
  las.null_value = -999.25;
  const std::vector<std::optional<double>> got = las.numbers(0);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_FALSE(got[0]);
  EXPECT_FALSE(got[1]);
  ASSERT_TRUE(got[2]);
  EXPECT_TRUE(std::signbit(*got[2]));
  EXPECT_EQ(got[3], 12.5);
}

}  // namespace
}  // namespace plumb
