// las.cpp - the LAS 1.2 / 2.0 reader and writer (docs/las.md).
#include "plumb/las.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <iterator>
#include <memory>
#include <ostream>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "plumb/error.hpp"

namespace plumb {
namespace {

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// CP1252's 0x80..0x9F (0 = undefined: kept as the C1 control of that number,
// as Windows' MultiByteToWideChar does); 0xA0..0xFF are U+00A0..U+00FF.
constexpr std::array<std::uint16_t, 32> cp1252_high = {0x20AC, 0x0081, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021,
                                                       0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0x008D, 0x017D, 0x008F,
                                                       0x0090, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014,
                                                       0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x009D, 0x017E, 0x0178};

// Length of the valid UTF-8 sequence at s[i], or 0.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  std::uint32_t min = 0;
  if (b < 0x80) return 1;
  if ((b & 0xE0) == 0xC0) {
    n = 2;
    min = 0x80;
  } else if ((b & 0xF0) == 0xE0) {
    n = 3;
    min = 0x800;
  } else if ((b & 0xF8) == 0xF0) {
    n = 4;
    min = 0x10000;
  } else
    return 0;
  if (i + n > s.size()) return 0;
  std::uint32_t cp = b & (0x7F >> n);
  for (std::size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(s[i + k]);
    if ((c & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (c & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

// Asks the kernel to back [p, p + bytes) with huge pages where it can (a
// hint; Linux transparent huge pages in "madvise" mode). A buffer of tens of
// megabytes is then a few dozen page faults instead of thousands, which is
// most of the cost of filling it the first time on a virtual machine.
void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(2) << 20;
  if (bytes < 2 * huge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// Offset of the first byte >= 0x80 in s[from, size), or size (8 bytes at a time).
std::size_t first_non_ascii(std::string_view s, std::size_t from) {
  std::size_t i = from;
  for (; i + 8 <= s.size(); i += 8) {
    std::uint64_t word;
    std::memcpy(&word, s.data() + i, 8);
    if (word & 0x8080808080808080ULL) break;
  }
  while (i < s.size() && static_cast<unsigned char>(s[i]) < 0x80) ++i;
  return i;
}

// The file's bytes as UTF-8 text: a view of `bytes` when they are valid UTF-8
// (after a BOM), else the text decoded into `decoded`.
std::string_view decode(std::string_view bytes, std::string& decoded, const std::string& file) {
  if (bytes.size() >= 2 && ((bytes[0] == '\xFF' && bytes[1] == '\xFE') || (bytes[0] == '\xFE' && bytes[1] == '\xFF'))) {
    const bool le = bytes[0] == '\xFF';
    if (bytes.size() % 2 != 0) throw DataError(file, 0, "UTF-16 file with an odd number of bytes (truncated?)");
    std::string out;
    out.reserve(bytes.size() / 2);
    auto unit = [&](std::size_t i) {
      const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
      return static_cast<std::uint32_t>(le ? (a | (b << 8)) : ((a << 8) | b));
    };
    for (std::size_t i = 2; i < bytes.size(); i += 2) {
      std::uint32_t cp = unit(i);
      if (cp >= 0xD800 && cp <= 0xDBFF && i + 3 < bytes.size()) {
        const std::uint32_t lo = unit(i + 2);
        if (lo >= 0xDC00 && lo <= 0xDFFF) {
          cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          i += 2;
        } else {
          throw DataError(file, 0, "UTF-16 file with an unpaired surrogate");
        }
      } else if (cp >= 0xD800 && cp <= 0xDFFF) {
        throw DataError(file, 0, "UTF-16 file with an unpaired surrogate");
      }
      append_utf8(out, cp);
    }
    decoded = std::move(out);
    return decoded;
  }
  std::size_t start = 0;
  if (bytes.size() >= 3 && bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;
  bool valid = true;  // valid UTF-8 (after a BOM) is the text as it is
  for (std::size_t i = first_non_ascii(bytes, start); i < bytes.size() && valid; i = first_non_ascii(bytes, i)) {
    const std::size_t n = utf8_sequence(bytes, i);
    valid = n > 0;
    i += n;
  }
  if (valid) return bytes.substr(start);
  std::string out;
  out.reserve(bytes.size() - start);
  for (std::size_t i = start; i < bytes.size();) {
    const std::size_t ascii = first_non_ascii(bytes, i);  // a run of ASCII bytes is copied at once
    if (ascii > i) {
      out.append(bytes, i, ascii - i);
      i = ascii;
      continue;
    }
    const std::size_t n = utf8_sequence(bytes, i);
    if (n > 0) {
      out.append(bytes, i, n);
      i += n;
    } else {  // not UTF-8: CP1252
      const auto b = static_cast<unsigned char>(bytes[i]);
      append_utf8(out, b < 0xA0 ? cp1252_high[b - 0x80] : b);
      ++i;
    }
  }
  decoded = std::move(out);
  return decoded;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_space(s.front()) || s.front() == '\v' || s.front() == '\f')) s.remove_prefix(1);
  while (!s.empty() && (is_space(s.back()) || s.back() == '\v' || s.back() == '\f')) s.remove_suffix(1);
  return s;
}

char upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }

bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return upper(x) == upper(y); });
}

// The header: the lines of `text` (views into it, without their ends) up to
// and including the first section line "~A..." (or all lines when there is
// none); `data` is set to the text after that line's end.
std::vector<std::string_view> split_header(std::string_view text, std::string_view& data) {
  std::vector<std::string_view> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t i = begin;
    while (i < text.size() && text[i] != '\n' && text[i] != '\r') ++i;
    const std::string_view line = text.substr(begin, i - begin);
    lines.push_back(line);
    if (i < text.size() && text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    begin = std::min(i + 1, text.size());
    const std::string_view head = trim(line);
    if (head.size() > 1 && head[0] == '~' && upper(head[1]) == 'A') break;
  }
  data = text.substr(begin);
  return lines;
}

// Character classes of the ~A scanner.
enum : unsigned char { token_char = 0, blank_char = 1, end_char = 2 };
constexpr std::array<unsigned char, 256> data_classes = [] {
  std::array<unsigned char, 256> t{};
  t[' '] = t['\t'] = t['\v'] = t['\f'] = blank_char;
  t['\n'] = t['\r'] = end_char;
  return t;
}();
unsigned char data_class(char c) { return data_classes[static_cast<unsigned char>(c)]; }

constexpr std::array<double, 23> powers_of_ten = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// A plain decimal "123", "12.345" (digits, at most one '.' with a digit on
// each side, at most 15 digits in all) as its digits m and the number of
// them after the '.', or false for any other text.
bool plain_decimal(std::string_view r, std::uint64_t& m, std::size_t& frac) {
  const char* p = r.data();
  const char* const e = p + r.size();
  m = 0;
  for (; p < e && is_digit(*p); ++p) m = 10 * m + static_cast<std::uint64_t>(*p - '0');
  std::size_t digits = static_cast<std::size_t>(p - r.data());
  frac = 0;
  if (digits == 0) return false;
  if (p < e && *p == '.') {
    const char* const frac_begin = ++p;
    for (; p < e && is_digit(*p); ++p) m = 10 * m + static_cast<std::uint64_t>(*p - '0');
    frac = static_cast<std::size_t>(p - frac_begin);
    if (frac == 0) return false;
    digits += frac;
  }
  return p == e && digits <= 15;
}

// The number a LAS value stands for: what std::from_chars reads (after an
// optional '+'), finite. The common case of a log, a plain decimal "-12.345"
// of at most 15 digits, is read directly: its digits as an integer m (exact,
// m < 2^53) divided by 10^k (exact for k <= 22) is one correctly rounded
// division, the double nearest the decimal, as from_chars gives it.
[[gnu::noinline]] std::optional<double> parse_other_number(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

inline std::optional<double> parse_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const bool negative = !s.empty() && s.front() == '-';
  std::uint64_t m = 0;
  std::size_t frac = 0;
  if (plain_decimal(s.substr(negative), m, frac)) {  // a sign without a branch: the sign bit set or not
    const double v = static_cast<double>(m) / powers_of_ten[frac];
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) | (std::uint64_t(negative) << 63));
  }
  return parse_other_number(s);
}

// "MNEM.UNIT VALUE : DESCRIPTION" (LAS 2.0): the mnemonic up to the first
// '.', the unit from there to the first space, the value up to the colon
// that delimits the description: the first ':' after the unit followed by a
// space or the line's end (so that times like 21:30 stay in the value and a
// description may hold colons), else the last ':'.
LasHeaderItem parse_item(std::string_view raw, const std::string& file, std::size_t line) {
  const std::string_view s = trim(raw);
  const std::size_t dot = s.find('.');
  if (dot == std::string_view::npos)
    throw DataError(file, line, fmt::format("header line '{}' is not MNEM.UNIT VALUE : DESCRIPTION (no '.')", s));
  LasHeaderItem item;
  item.line = line;
  item.mnemonic = std::string(trim(s.substr(0, dot)));
  if (item.mnemonic.empty())
    throw DataError(file, line, fmt::format("header line '{}' has no mnemonic before the '.'", s));
  std::size_t unit_end = dot + 1;
  while (unit_end < s.size() && !is_space(s[unit_end])) ++unit_end;
  std::string_view rest = s.substr(unit_end);
  std::string_view unit = s.substr(dot + 1, unit_end - dot - 1);
  std::size_t colon = std::string_view::npos;
  for (std::size_t i = 0; i < rest.size(); ++i)
    if (rest[i] == ':' && (i + 1 == rest.size() || is_space(rest[i + 1]))) {
      colon = i;
      break;
    }
  if (colon == std::string_view::npos) colon = rest.rfind(':');
  if (colon == std::string_view::npos) {
    // the unit ran into the colon ("STRT.M:" or "NULL.:")
    const std::size_t ucolon = unit.rfind(':');
    if (ucolon == std::string_view::npos)
      throw DataError(file, line, fmt::format("header line '{}' has no ':' before its description", s));
    rest = s.substr(dot + 1 + ucolon);
    unit = unit.substr(0, ucolon);
    colon = 0;
  }
  item.unit = std::string(unit);
  item.value = std::string(trim(rest.substr(0, colon)));
  item.description = std::string(trim(rest.substr(colon + 1)));
  return item;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

std::vector<std::string> LasText::strings() const {
  std::vector<std::string> out;
  out.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) out.emplace_back((*this)[i]);
  return out;
}

void LasText::reserve(std::size_t values, std::size_t chars) {
  ends_.reserve(values);
  advise_huge_pages(ends_.data(), ends_.capacity() * sizeof(std::size_t));
  if (chars > chars_.size()) {
    chars_.reserve(chars);
    advise_huge_pages(chars_.data(), chars_.capacity());
    chars_.resize(chars);
  }
}

void LasText::grow(std::size_t more) { reserve(ends_.size(), std::max(used() + more, 2 * chars_.size() + 64)); }

std::optional<std::size_t> LasFile::find_curve(std::string_view mnemonic) const {
  for (std::size_t i = 0; i < curves.size(); ++i)
    if (iequal(curves[i].mnemonic, mnemonic)) return i;
  return std::nullopt;
}

const LasSection* LasFile::section(char kind) const {
  for (const LasSection& s : sections)
    if (s.kind == kind) return &s;
  return nullptr;
}

const LasHeaderItem* LasFile::well_item(std::string_view mnemonic) const {
  if (const LasSection* w = section('W'))
    for (const LasHeaderItem& item : w->items)
      if (iequal(item.mnemonic, mnemonic)) return &item;
  return nullptr;
}

std::vector<std::optional<double>> LasFile::numbers(std::size_t index) const {
  if (index >= curves.size())
    throw ParameterError("index", fmt::format("curve {} asked of a file with {} curves", index, curves.size()));
  const LasCurve& c = curves[index];
  std::vector<std::optional<double>> out;
  out.reserve(c.text.size());
  advise_huge_pages(out.data(), c.text.size() * sizeof(std::optional<double>));
  for (std::size_t r = 0; r < c.text.size(); ++r) {
    const std::optional<double> v = parse_number(c.text[r]);
    if (!v)
      throw DataError(file, row_lines[r],
                      fmt::format("curve {}: value '{}' is not a number (nor the NULL value)", c.mnemonic, c.text[r]));
    if (null_value && *v == *null_value)
      out.emplace_back();
    else
      out.push_back(v);
  }
  return out;
}

namespace {

// Reserves the curves' texts and the row lines for the ~A text `data`, from
// samples of its first and its last lines (an index widens down a log:
// 999.5 then 1000.0), each curve at the larger of its two shares, with 5 %
// to spare: a million depth steps are then read without regrowing a buffer.
void reserve_data(LasFile& las, std::string_view data) {
  const std::size_t ncurves = las.curves.size();
  constexpr std::size_t sample_bytes = std::size_t(1) << 16;
  if (data.size() <= 4 * sample_bytes) return;  // small: the buffers grow as they must
  std::vector<double> chars_per_byte(ncurves, 0.0);
  double rows_per_byte = 0;
  auto sample = [&](std::string_view s) {
    std::vector<std::size_t> chars(ncurves, 0);
    std::size_t values = 0;
    for (std::size_t i = 0; i < s.size();) {
      if (data_class(s[i]) != token_char) {
        ++i;
        continue;
      }
      const std::size_t b = i;
      while (i < s.size() && data_class(s[i]) == token_char) ++i;
      chars[values++ % ncurves] += i - b;
    }
    const double bytes = static_cast<double>(s.size());
    rows_per_byte = std::max(rows_per_byte, static_cast<double>(values / ncurves) / bytes);
    for (std::size_t k = 0; k < ncurves; ++k)
      chars_per_byte[k] = std::max(chars_per_byte[k], static_cast<double>(chars[k]) / bytes);
  };
  sample(data.substr(0, sample_bytes));
  std::string_view tail = data.substr(data.size() - sample_bytes);
  const std::size_t line_start = tail.find_first_of("\r\n");  // the tail from a line's start
  if (line_start != std::string_view::npos) sample(tail.substr(line_start));
  const double bytes = 1.05 * static_cast<double>(data.size());
  const auto rows = static_cast<std::size_t>(rows_per_byte * bytes) + 16;
  for (std::size_t k = 0; k < ncurves; ++k)
    las.curves[k].text.reserve(rows, static_cast<std::size_t>(chars_per_byte[k] * bytes) + 64);
  las.row_lines.reserve(rows);
  advise_huge_pages(las.row_lines.data(), rows * sizeof(std::size_t));
}

}  // namespace

LasFile read_las(std::istream& in, const std::string& file) {
  std::unique_ptr<char[]> raw;  // the file's bytes (not zero-filled before the read)
  std::string streamed;         // or those of a stream that cannot seek
  std::string_view bytes;
  const std::istream::pos_type here = in.tellg();
  if (here != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {  // a file: one read
    const std::streamoff size = in.tellg() - here;
    in.seekg(here);
    const auto n = static_cast<std::size_t>(std::max<std::streamoff>(size, 0));
    raw = std::make_unique_for_overwrite<char[]>(std::max<std::size_t>(n, 1));
    advise_huge_pages(raw.get(), n);
    in.read(raw.get(), static_cast<std::streamsize>(n));
    bytes = std::string_view(raw.get(), static_cast<std::size_t>(in.gcount()));
  } else {
    in.clear();
    streamed.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    bytes = streamed;
  }
  if (in.bad()) throw DataError(file, 0, "cannot read the file");
  std::string decoded;
  const std::string_view text = decode(bytes, decoded, file);
  std::string_view data;  // the text after the ~A line
  const std::vector<std::string_view> lines = split_header(text, data);
  // The file's number of lines (for messages at its end).
  auto total_lines = [&] {
    std::size_t count = lines.size();
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (data[i] == '\r' && i + 1 < data.size() && data[i + 1] == '\n') ++i;
      if (data[i] == '\n' || data[i] == '\r' || i + 1 == data.size()) ++count;
    }
    return count;
  };
  LasFile las;
  las.file = file;
  std::size_t n = 0;  // 0-based index of the current line
  auto blank_or_comment = [](std::string_view s) {
    s = trim(s);
    return s.empty() || s.front() == '#';
  };
  while (n < lines.size() && blank_or_comment(lines[n])) ++n;
  if (n == lines.size()) throw DataError(file, lines.empty() ? 0 : lines.size(), "empty file: no LAS sections");
  {
    const std::string_view first = trim(lines[n]);
    if (first.size() < 2 || first[0] != '~' || upper(first[1]) != 'V')
      throw DataError(file, n + 1, "not a LAS file: the first section must be ~V (version)");
  }
  bool have_data = false;
  bool vers_checked = false;
  while (n < lines.size()) {
    const std::string_view head = trim(lines[n]);
    if (head.empty() || head.front() == '#') {  // comments between sections
      if (!las.sections.empty()) las.sections.back().lines.emplace_back(lines[n]);
      ++n;
      continue;
    }
    if (head.front() != '~') throw DataError(file, n + 1, "expected a section ('~') line");
    const char kind = head.size() > 1 ? upper(head[1]) : ' ';
    const std::size_t section_line = n + 1;
    if (kind == 'A') {
      if (!las.section('C')) throw DataError(file, section_line, "~A (data) section before the ~C (curve) section");
      las.data_title = std::string(lines[n]);
      ++n;
      have_data = true;
      break;
    }
    if (kind != 'V' && kind != 'W' && kind != 'C' && kind != 'P' && kind != 'O')
      throw DataError(file, section_line, fmt::format("unknown section '{}' (LAS 2.0 has ~V ~W ~C ~P ~O ~A)", head));
    if (las.section(kind)) throw DataError(file, section_line, fmt::format("second ~{} section", kind));
    if (kind != 'V' && !vers_checked) {
      // ~V is complete: the version decides how the rest is read.
      const LasSection& v = las.sections.front();
      const LasHeaderItem* vers = nullptr;
      const LasHeaderItem* wrap = nullptr;
      for (const LasHeaderItem& item : v.items) {
        if (iequal(item.mnemonic, "VERS")) vers = &item;
        if (iequal(item.mnemonic, "WRAP")) wrap = &item;
      }
      if (!vers) throw DataError(file, v.line, "the ~V section has no VERS item");
      const std::optional<double> version = parse_number(vers->value);
      if (version && *version >= 3.0 && *version < 4.0)
        throw DataError(file, vers->line,
                        fmt::format("LAS {} is not supported: plumb reads LAS 1.2 and 2.0", vers->value));
      if (!version || !((*version >= 1.0 && *version < 1.3) || (*version >= 2.0 && *version < 2.1)))
        throw DataError(file, vers->line, fmt::format("VERS '{}': plumb reads LAS 1.2 and 2.0", vers->value));
      las.version = vers->value;
      las.las12 = *version < 2.0;
      if (!wrap) throw DataError(file, v.line, "the ~V section has no WRAP item");
      if (iequal(wrap->value, "YES"))
        las.wrapped = true;
      else if (!iequal(wrap->value, "NO"))
        throw DataError(file, wrap->line, fmt::format("WRAP '{}' must be YES or NO", wrap->value));
      vers_checked = true;
    }
    LasSection section;
    section.kind = kind;
    section.title = std::string(lines[n]);
    section.line = section_line;
    ++n;
    for (; n < lines.size(); ++n) {
      const std::string_view s = trim(lines[n]);
      if (!s.empty() && s.front() == '~') break;
      section.lines.emplace_back(lines[n]);
      if (kind == 'O' || s.empty() || s.front() == '#') continue;
      LasHeaderItem item = parse_item(lines[n], file, n + 1);
      item.line_index = section.lines.size() - 1;
      if (kind == 'W' && las.las12 && !iequal(item.mnemonic, "STRT") && !iequal(item.mnemonic, "STOP") &&
          !iequal(item.mnemonic, "STEP") && !iequal(item.mnemonic, "NULL"))
        std::swap(item.value, item.description);  // LAS 1.2: "WELL. WELL: ANY ET AL"
      section.items.push_back(std::move(item));
    }
    if (kind == 'C') {
      for (const LasHeaderItem& item : section.items) {
        for (const LasCurve& c : las.curves)
          if (iequal(c.mnemonic, item.mnemonic))
            throw DataError(file, item.line, fmt::format("curve mnemonic {} defined twice in ~C", item.mnemonic));
        las.curves.push_back({item.mnemonic, item.unit, item.value, item.description, LasText{}});
      }
      if (las.curves.empty()) throw DataError(file, section.line, "the ~C section defines no curve");
    }
    if (kind == 'W') {
      for (const LasHeaderItem& item : section.items)
        if (iequal(item.mnemonic, "NULL") && !item.value.empty()) {
          las.null_value = parse_number(item.value);
          if (!las.null_value)
            throw DataError(file, item.line, fmt::format("NULL value '{}' is not a number", item.value));
          las.null_text = item.value;
        }
    }
    las.sections.push_back(std::move(section));
  }
  if (!vers_checked) throw DataError(file, total_lines(), "truncated: the file ends after its ~V section");
  if (!las.section('W')) throw DataError(file, total_lines(), "the file has no ~W (well) section");
  if (!have_data) throw DataError(file, total_lines(), "the file has no ~A (data) section");

  // ~A: one depth step per line (WRAP NO) or spanning lines (WRAP YES),
  // scanned in one pass over the text: values go straight into the curves.
  const std::size_t ncurves = las.curves.size();
  reserve_data(las, data);
  std::size_t filled = 0;  // values of the current depth step so far
  std::size_t row_start = 0;
  std::size_t line = lines.size() + 1;  // 1-based number of the line at p
  const char* p = data.data();
  const char* const end = data.data() + data.size();
  auto skip_blanks = [&] {
    while (p < end && data_class(*p) == blank_char) ++p;
  };
  auto end_line = [&] {  // past the line end at p (CR, LF or CRLF), if any
    while (p < end && data_class(*p) != end_char) ++p;
    if (p < end) {
      if (*p == '\r' && p + 1 < end && p[1] == '\n') ++p;
      ++p;
      ++line;
    }
  };
  while (p < end) {
    skip_blanks();
    if (p == end) break;
    if (data_class(*p) == end_char || *p == '#') {  // a blank line or a comment
      end_line();
      continue;
    }
    if (*p == '~') throw DataError(file, line, "a section after the ~A (data) section, which must be last");
    const std::size_t line_start = filled;
    if (filled == 0) row_start = line;
    while (p < end && data_class(*p) == token_char) {
      const char* const value = p;
      while (p < end && data_class(*p) == token_char) ++p;
      if (filled == ncurves) {  // one value too many: count the line's values for the message
        std::size_t count = filled - line_start + 1;
        for (skip_blanks(); p < end && data_class(*p) == token_char; skip_blanks()) {
          ++count;
          while (p < end && data_class(*p) == token_char) ++p;
        }
        if (!las.wrapped)
          throw DataError(file, line,
                          fmt::format("{} values on a data line; the ~C section defines {} curves", count, ncurves));
        throw DataError(file, line,
                        fmt::format("wrapped depth step (from line {}) does not add up: {} values, {} curves",
                                    row_start, line_start + count, ncurves));
      }
      las.curves[filled++].text.push_back(std::string_view(value, static_cast<std::size_t>(p - value)));
      skip_blanks();
    }
    if (!las.wrapped && filled != ncurves)
      throw DataError(file, line,
                      fmt::format("{} values on a data line; the ~C section defines {} curves", filled, ncurves));
    if (filled == ncurves) {
      las.row_lines.push_back(row_start);
      filled = 0;
    }
    end_line();
  }
  if (filled != 0)
    throw DataError(
        file, total_lines(),
        fmt::format("truncated: the depth step from line {} has {} of {} values", row_start, filled, ncurves));

  // The index (first curve): numbers, never NULL; STRT/STOP/STEP against it.
  const LasCurve& index = las.curves.front();
  const LasHeaderItem* step = las.well_item("STEP");
  const std::optional<double> step_value = step ? parse_number(step->value) : std::nullopt;
  const double step_by = step_value.value_or(0.0);  // 0: not checked
  double first = 0, last = 0;
  std::optional<std::size_t> off_step;  // the first depth step whose step from the last is not STEP
  double off_step_by = 0;
  for (std::size_t r = 0; r < las.rows(); ++r) {
    const std::optional<double> v = parse_number(index.text[r]);
    if (!v)
      throw DataError(file, las.row_lines[r],
                      fmt::format("index {} value '{}' is not a number", index.mnemonic, index.text[r]));
    if (las.null_value && *v == *las.null_value)
      throw DataError(file, las.row_lines[r],
                      fmt::format("index {} value '{}' is the NULL value: the depth step has no index", index.mnemonic,
                                  index.text[r]));
    if (r == 0) first = *v;
    if (r > 0 && step_by != 0.0 && !off_step && !close(*v - last, step_by)) {
      off_step = r;
      off_step_by = *v - last;
    }
    last = *v;
  }
  if (las.rows() > 0) {
    auto check = [&](const char* mnemonic, double actual, const char* what) {
      const LasHeaderItem* item = las.well_item(mnemonic);
      if (!item) {
        las.warnings.push_back(fmt::format("{}: the ~W section has no {}", file, mnemonic));
        return;
      }
      const std::optional<double> v = parse_number(item->value);
      if (!v) {
        las.warnings.push_back(fmt::format("{}:{}: {} '{}' is not a number", file, item->line, mnemonic, item->value));
      } else if (!close(*v, actual)) {
        las.warnings.push_back(fmt::format("{}:{}: {} is {} but the {} index value is {}", file, item->line, mnemonic,
                                           item->value, what, fmt::format("{}", actual)));
      }
    };
    check("STRT", first, "first");
    check("STOP", last, "last");
    if (off_step)
      las.warnings.push_back(fmt::format("{}:{}: STEP is {} but the index steps by {} at line {}", file, step->line,
                                         step->value, off_step_by, las.row_lines[*off_step]));
  }
  return las;
}

void write_las(std::ostream& out, const LasFile& las, const std::vector<LasAppendedCurve>& appended) {
  const std::size_t rows = las.rows();
  auto bad_text = [](std::string_view s, bool allow_space) {
    return std::any_of(s.begin(), s.end(), [&](char c) {
      return c == '\n' || c == '\r' || (!allow_space && (is_space(c) || c == '.' || c == ':'));
    });
  };
  for (const LasAppendedCurve& c : appended) {
    if (c.values.size() != rows)
      throw ParameterError("appended", fmt::format("curve {} has {} values; the file has {} depth steps", c.mnemonic,
                                                   c.values.size(), rows));
    if (c.mnemonic.empty() || bad_text(c.mnemonic, false))
      throw ParameterError(
          "appended", fmt::format("curve mnemonic '{}' must be non-empty, without spaces, '.' or ':'", c.mnemonic));
    if (std::any_of(c.unit.begin(), c.unit.end(),
                    [](char ch) { return is_space(ch) || ch == ':' || ch == '\n' || ch == '\r'; }))
      throw ParameterError("appended",
                           fmt::format("curve {}: unit '{}' must hold no space or ':'", c.mnemonic, c.unit));
    if (bad_text(c.description, true))
      throw ParameterError("appended", fmt::format("curve {}: the description must be one line", c.mnemonic));
    if (las.find_curve(c.mnemonic))
      throw ParameterError("appended", fmt::format("curve {} is already in the file", c.mnemonic));
  }
  const std::string null_text = las.null_text.value_or("-999.25");
  for (const LasSection& s : las.sections) {
    std::vector<std::string> lines = s.lines;
    for (const LasHeaderItem& item : s.items) {
      std::string& line = lines[item.line_index];
      if (s.kind == 'V' && iequal(item.mnemonic, "VERS") && las.las12)
        line = "VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0";
      else if (s.kind == 'V' && iequal(item.mnemonic, "WRAP") && las.wrapped)
        line = "WRAP.   NO : ONE LINE PER DEPTH STEP";
      else if (s.kind == 'W' && las.las12)
        line = fmt::format("{}.{} {} : {}", item.mnemonic, item.unit, item.value, item.description);
    }
    if (s.kind == 'W' && !las.null_text) lines.push_back(fmt::format("NULL. {} : NULL VALUE", null_text));
    if (s.kind == 'C')
      for (const LasAppendedCurve& c : appended)
        lines.push_back(fmt::format("{}.{} : {}", c.mnemonic, c.unit, c.description));
    out << s.title << '\n';
    for (const std::string& line : lines) out << line << '\n';
  }
  out << "~A\n";
  std::string block;  // rows go out about 1 MiB at a time
  constexpr std::size_t block_size = std::size_t(1) << 20;
  block.reserve(block_size + 4096);
  for (std::size_t r = 0; r < rows; ++r) {
    bool first = true;
    for (const LasCurve& c : las.curves) {
      if (!first) block += ' ';
      first = false;
      block += c.text[r];
    }
    for (const LasAppendedCurve& c : appended) {
      block += ' ';
      if (c.values[r] && std::isfinite(*c.values[r]))
        fmt::format_to(std::back_inserter(block), "{}", *c.values[r]);
      else
        block += null_text;
    }
    block += '\n';
    if (block.size() >= block_size) {
      out.write(block.data(), static_cast<std::streamsize>(block.size()));
      block.clear();
    }
  }
  out.write(block.data(), static_cast<std::streamsize>(block.size()));
  if (!out) throw DataError(las.file, 0, "cannot write the LAS file");
}

}  // namespace plumb
