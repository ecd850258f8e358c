// Metadata as one line; see src/core/text_escape.hpp.
#include "core/text_escape.hpp"

#include <fmt/format.h>

namespace plumb {

namespace {
bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && c != '\t') || u == 0x7f;
}

// The length of the well-formed UTF-8 sequence at p (1 to 4 bytes), 0 when
// the bytes there are not one. Hand-written: the table of well-formed byte
// sequences (Unicode 15, table 3-7) is a dozen lines; no Debian library plumb
// already uses checks UTF-8 (nlohmann-json only when it serializes, by
// throwing).
std::size_t utf8_length(const unsigned char* p, const unsigned char* end) {
  const auto in = [](unsigned char c, unsigned char lo, unsigned char hi) { return c >= lo && c <= hi; };
  const unsigned char c = *p;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the range of the second byte
  if (c < 0x80) return 1;
  if (in(c, 0xc2, 0xdf)) {
    n = 1;
  } else if (in(c, 0xe0, 0xef)) {
    n = 2;
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;  // no surrogates
  } else if (in(c, 0xf0, 0xf4)) {
    n = 3;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;  // up to U+10FFFF
  } else {
    return 0;
  }
  if (static_cast<std::size_t>(end - p) <= n || !in(p[1], lo, hi)) return 0;
  for (std::size_t k = 2; k <= n; ++k)
    if (!in(p[k], 0x80, 0xbf)) return 0;
  return n + 1;
}

const unsigned char* bytes(std::string_view text) { return reinterpret_cast<const unsigned char*>(text.data()); }
}  // namespace

bool has_control_characters(std::string_view text) {
  for (char c : text)
    if (is_control(c)) return true;
  return !is_valid_utf8(text);
}

std::string one_line(std::string_view text) {
  if (!has_control_characters(text)) return std::string(text);
  std::string out;
  out.reserve(text.size() + 8);
  const unsigned char* p = bytes(text);
  const unsigned char* end = p + text.size();
  while (p < end) {
    const char c = static_cast<char>(*p);
    const std::size_t n = utf8_length(p, end);
    if (n > 1) {
      out.append(reinterpret_cast<const char*>(p), n);
      p += n;
      continue;
    }
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (n == 0 || is_control(c))
      out += fmt::format("\\x{:02x}", *p);
    else
      out += c;
    ++p;
  }
  return out;
}

bool is_valid_utf8(std::string_view text) {
  const unsigned char* p = bytes(text);
  const unsigned char* end = p + text.size();
  while (p < end) {
    const std::size_t n = utf8_length(p, end);
    if (n == 0) return false;
    p += n;
  }
  return true;
}

}  // namespace plumb
