// Internal: the ASCII text helpers the readers share (CSV, LAS, axis
// mappings, well logs): blanks trimmed, case folded without a locale.
#pragma once

#include <algorithm>
#include <string_view>

namespace plumb::ascii {

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// `s` without leading and trailing spaces and tabs.
inline std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

inline char upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }
inline char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

/// Equal but for the case of ASCII letters.
inline bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return upper(x) == upper(y); });
}

}  // namespace plumb::ascii
