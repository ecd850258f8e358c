// Internal: the common form of a number in a log, a plain decimal, read
// exactly without std::from_chars (the CSV and LAS readers' fast path).
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <string_view>

namespace plumb::decimal {

inline constexpr std::array<double, 16> powers_of_ten = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                         1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

/// A plain decimal "-12.345" ('-' or nothing, digits, at most one '.' with
/// a digit on each side, at most 15 digits in all) into `value`; false for
/// any other text (the caller then asks std::from_chars). Its digits as an
/// integer m < 10^15 < 2^53 and 10^k (k <= 15) are exact doubles, so m / 10^k
/// is one correctly rounded division: the double nearest the decimal, as
/// from_chars gives it (Clinger's fast path), in about half of from_chars'
/// instructions for these texts.
inline bool read_plain(std::string_view s, double& value) {
  const char* p = s.data();
  const char* const e = p + s.size();
  const bool negative = p < e && *p == '-';
  p += negative;
  const char* const first = p;
  std::uint64_t m = 0;
  for (; p < e && static_cast<unsigned char>(*p - '0') < 10; ++p) m = 10 * m + static_cast<std::uint64_t>(*p - '0');
  std::size_t digits = static_cast<std::size_t>(p - first), frac = 0;
  if (digits == 0) return false;
  if (p < e && *p == '.') {
    const char* const frac_begin = ++p;
    for (; p < e && static_cast<unsigned char>(*p - '0') < 10; ++p) m = 10 * m + static_cast<std::uint64_t>(*p - '0');
    frac = static_cast<std::size_t>(p - frac_begin);
    if (frac == 0) return false;
    digits += frac;
  }
  if (p != e || digits > 15) return false;
  const double v = static_cast<double>(m) / powers_of_ten[frac];
  value = std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) |
                                (std::uint64_t(negative) << 63));  // the sign without a branch
  return true;
}

/// Drops one leading '+' from `s` (std::from_chars reads none); false when
/// another sign follows it: "+-1" and "++1" are not numbers (from_chars
/// itself refuses "-+1" and "--1"). The CSV and LAS readers' one rule.
inline bool drop_plus(std::string_view& s) {
  if (s.empty() || s.front() != '+') return true;
  s.remove_prefix(1);
  return s.empty() || (s.front() != '-' && s.front() != '+');
}

}  // namespace plumb::decimal
