// las.cpp - the LAS 1.2 / 2.0 reader and writer (docs/las.md).
#include "plumb/io/las.hpp"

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
#include <set>

#include "io/input_file.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>

#include "core/ascii_text.hpp"
#include "io/plain_decimal.hpp"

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

// Offset of the first byte >= 0x80 in s[from, size), or size (64 bytes at a
// time on SSE2, then 8).
std::size_t first_non_ascii(std::string_view s, std::size_t from) {
  std::size_t i = from;
#if defined(__SSE2__)
  const auto load = [&s](std::size_t at) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.data() + at)); };
  for (; i + 64 <= s.size(); i += 64)
    if (_mm_movemask_epi8(_mm_or_si128(_mm_or_si128(load(i), load(i + 16)), _mm_or_si128(load(i + 32), load(i + 48)))))
      break;
#endif
  for (; i + 8 <= s.size(); i += 8) {
    std::uint64_t word;
    std::memcpy(&word, s.data() + i, 8);
    if (word & 0x8080808080808080ULL) break;
  }
  while (i < s.size() && static_cast<unsigned char>(s[i]) < 0x80) ++i;
  return i;
}

// UTF-16 bytes (after their byte-order mark, which says the byte order) as
// UTF-8 text.
std::string decode_utf16(std::string_view bytes, const std::string& file) {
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
  return out;
}

bool is_utf16(std::string_view bytes) {
  return bytes.size() >= 2 &&
         ((bytes[0] == '\xFF' && bytes[1] == '\xFE') || (bytes[0] == '\xFE' && bytes[1] == '\xFF'));
}

// True when `bytes` are valid UTF-8 (then they are their text as they are).
bool valid_utf8(std::string_view bytes) {
  bool valid = true;
  for (std::size_t i = first_non_ascii(bytes, 0); i < bytes.size() && valid; i = first_non_ascii(bytes, i)) {
    const std::size_t n = utf8_sequence(bytes, i);
    valid = n > 0;
    i += n;
  }
  return valid;
}

// Appends `bytes` to `out` as UTF-8: as they are when they are valid UTF-8,
// else each valid UTF-8 sequence as it is and every other byte taken as
// CP1252. Byte by byte, so a file may be decoded in pieces cut at line ends.
void append_decoded(std::string& out, std::string_view bytes) {
  if (valid_utf8(bytes)) {
    out.append(bytes);
    return;
  }
  for (std::size_t i = 0; i < bytes.size();) {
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
}
constexpr auto is_space = ascii::is_blank;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_space(s.front()) || s.front() == '\v' || s.front() == '\f')) s.remove_prefix(1);
  while (!s.empty() && (is_space(s.back()) || s.back() == '\v' || s.back() == '\f')) s.remove_suffix(1);
  return s;
}

using ascii::iequal;
using ascii::upper;

// Character classes of the ~A scanner.
enum : unsigned char { token_char = 0, blank_char = 1, end_char = 2 };
constexpr std::array<unsigned char, 256> data_classes = [] {
  std::array<unsigned char, 256> t{};
  t[' '] = t['\t'] = t['\v'] = t['\f'] = blank_char;
  t['\n'] = t['\r'] = end_char;
  return t;
}();
unsigned char data_class(char c) { return data_classes[static_cast<unsigned char>(c)]; }

// The common data line of WRAP NO, scanned 16 bytes at a time: at p (a
// line's start, p < end) exactly `n` values, the first not starting with
// '#' or '~', and a line end before `end`. Their texts go into values[0, n)
// and the result is the start of the next line (past CR, LF or CRLF); any
// other line gives nullptr, for the byte-by-byte scan of LasReader::next
// (which reads it as that scan reads every line: comments, blank lines,
// errors, the last line without its line end). On SSE2 (every x86-64);
// elsewhere every line takes the byte-by-byte scan.
const char* scan_data_line(const char* p, const char* end, std::vector<std::string_view>& values, std::size_t n) {
#if defined(__SSE2__)
  // 64 bytes at a time, as four masks of 16 in one of 64 bits: a line of a
  // log is one or two of them, and the loops over its values' starts and
  // ends leave it (a mispredicted branch each) once a 64 bytes.
  std::size_t starts = 0, ends = 0;  // the values begun and ended so far
  bool in_value = false;             // the byte before the chunk is a value's
  for (const char* chunk = p; chunk < end; chunk += 64) {
    alignas(16) char tail[64];
    const char* bytes = chunk;
    if (const auto avail = static_cast<std::size_t>(end - chunk); avail < 64) {
      std::memset(tail, ' ', sizeof tail);  // the text's last bytes, then blanks: no line end among them
      std::memcpy(tail, chunk, avail);
      bytes = tail;
    }
    std::uint64_t line_end = 0, blank = 0;
    for (int q = 0; q < 4; ++q) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + 16 * q));
      const auto eq = [&v](char c) { return _mm_cmpeq_epi8(v, _mm_set1_epi8(c)); };
      const auto e = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_or_si128(eq('\n'), eq('\r'))));
      const auto b = static_cast<std::uint32_t>(
          _mm_movemask_epi8(_mm_or_si128(_mm_or_si128(eq(' '), eq('\t')), _mm_or_si128(eq('\v'), eq('\f')))));
      line_end |= std::uint64_t(e) << (16 * q);
      blank |= std::uint64_t(b) << (16 * q);
    }
    // The bytes of the line in this chunk: up to and including its end.
    const std::uint64_t upto = line_end ? (line_end ^ (line_end - 1)) : ~std::uint64_t(0);
    const std::uint64_t value = ~(blank | line_end) & upto;
    const std::uint64_t before = (value << 1) | (in_value ? 1u : 0u);  // bit i: byte i - 1 is a value's
    for (std::uint64_t begin = value & ~before; begin; begin &= begin - 1, ++starts) {
      if (starts == n) return nullptr;  // a value too many
      values[starts] = std::string_view(chunk + std::countr_zero(begin), 0);
    }
    for (std::uint64_t stop = ~value & before & upto; stop; stop &= stop - 1, ++ends) {
      const char* const e = chunk + std::countr_zero(stop);
      values[ends] = std::string_view(values[ends].data(), static_cast<std::size_t>(e - values[ends].data()));
    }
    in_value = (value >> 63) != 0;
    if (!line_end) continue;
    const char* eol = chunk + std::countr_zero(line_end);
    if (eol >= end || starts != n || ends != n) return nullptr;  // no line end in the text, or not n values
    const char first = values[0].front();
    if (first == '#' || first == '~') return nullptr;  // a comment, a section
    if (*eol == '\r' && eol + 1 < end && eol[1] == '\n') ++eol;
    return eol + 1;
  }
#else
  (void)p;
  (void)end;
  (void)values;
  (void)n;
#endif
  return nullptr;
}

// The number a LAS value stands for: what std::from_chars reads (after an
// optional '+' not followed by another sign), finite. The common case of a log, a plain decimal "-12.345"
// of at most 15 digits, is read directly (decimal::read_plain).
[[gnu::noinline]] std::optional<double> parse_other_number(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(v)) return std::nullopt;
  return v;
}

inline std::optional<double> parse_number(std::string_view s) {
  if (!decimal::drop_plus(s)) return std::nullopt;
  // A text longer than a sign, 15 digits and a point is no plain decimal
  // read_plain takes (a 17-digit value a logger wrote in full goes straight
  // to from_chars).
  if (double v; s.size() <= 17 && decimal::read_plain(s, v)) return v;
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

std::optional<double> parse_las_number(std::string_view text) { return parse_number(text); }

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

constexpr std::size_t block_size = std::size_t(1) << 20;  // bytes read from the input at a time

// The offset just past the last line end of `s` that is known to be whole:
// the last LF, else the last CR that has a byte after it (a CR at the end
// may be the first half of a CRLF); npos when there is none.
std::size_t last_line_end(std::string_view s) {
  const std::size_t lf = s.rfind('\n');
  if (lf != std::string_view::npos) return lf + 1;
  if (s.size() < 2) return std::string_view::npos;
  const std::size_t cr = s.rfind('\r', s.size() - 2);
  return cr == std::string_view::npos ? cr : cr + 1;
}

bool is_line_end(char c) { return c == '\n' || c == '\r'; }

}  // namespace

struct LasReader::Impl {
  Impl(std::istream& stream, std::string name) : in(stream) { las.file = std::move(name); }

  std::istream& in;
  LasFile las;  // the header
  // The input: `pending` holds bytes read and not yet decoded (the start of
  // a line whose end is not read yet); `text` the decoded text from a line's
  // start, read at `pos`. text ends at a line end, except at the input's end.
  std::string pending;
  bool input_end = false;
  std::string text;
  std::size_t pos = 0;
  bool any_data = false;       // the data section holds a character
  char last_data_char = '\n';  // its last character so far
  std::size_t line = 0;        // 1-based number of the line at pos
  std::size_t header_lines = 0;
  // The index and the checks of STRT/STOP/STEP.
  std::size_t rows = 0;
  bool done = false;
  double step_by = 0;  // STEP, 0: not checked
  double first = 0, last = 0;
  std::size_t off_step_line = 0;  // the first depth step whose step from the last is not STEP (0: none)
  double off_step_by = 0;
  std::vector<std::size_t> offsets;  // a wrapped depth step's values while the text is refilled

  void read_block() {
    const std::size_t old = pending.size();
    pending.resize(old + block_size);
    in.read(pending.data() + old, static_cast<std::streamsize>(block_size));
    const auto got = static_cast<std::size_t>(in.gcount());
    pending.resize(old + got);
    if (in.bad()) throw DataError(las.file, 0, "cannot read the file");
    if (got < block_size) input_end = true;
  }

  // The input's first bytes: a byte-order mark, and a UTF-16 file decoded whole.
  void start() {
    read_block();
    if (is_utf16(pending)) {
      while (!input_end) {
        read_block();
        if (pending.size() > max_document_bytes)
          throw DataError(las.file, 0,
                          fmt::format("UTF-16 file larger than {} MiB, the most read whole", max_document_bytes >> 20));
      }
      text = decode_utf16(pending, las.file);
      pending.clear();
      pending.shrink_to_fit();
    } else if (std::string_view(pending).substr(0, 3) == "\xEF\xBB\xBF") {
      pending.erase(0, 3);
    }
  }

  // Appends the input's next whole lines (or its rest) to `text`, decoded;
  // false when nothing is left.
  bool fill() {
    for (;;) {
      const std::size_t split = input_end ? pending.size() : last_line_end(pending);
      if (split != std::string::npos && split > 0) {
        const std::string_view bytes = std::string_view(pending).substr(0, split);
        if (text.empty() && valid_utf8(bytes)) {
          // The bytes are the text: the two change places (no copy of the
          // block), and what follows the split (a line's start) goes back.
          text.swap(pending);
          pending.assign(text, split, std::string::npos);
          text.resize(split);
        } else {
          append_decoded(text, bytes);
          pending.erase(0, split);
        }
        return true;
      }
      if (input_end) return false;
      if (pending.size() > max_line_bytes)
        throw DataError(las.file, 0, fmt::format("no line end in {} MiB: {}", pending.size() >> 20, line_too_long()));
      read_block();
    }
  }

  // The next line of the header (without its line end), or false at the end.
  bool header_line(std::string& out) {
    if (pos == text.size()) {
      text.clear();
      pos = 0;
      if (!fill()) return false;
    }
    std::size_t i = pos;
    while (i < text.size() && !is_line_end(text[i])) ++i;
    out.assign(text, pos, i - pos);
    if (i < text.size() && text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    pos = std::min(i + 1, text.size());
    return true;
  }

  // Notes what the text appended at `from` holds (for the count of lines).
  void note_data(std::size_t from) {
    if (text.size() > from) {
      any_data = true;
      last_data_char = text.back();
    }
  }

  // The file's number of lines, counted to its end from pos (for a message
  // at the end of the file).
  std::size_t total_lines() {
    std::size_t ends = 0;
    note_data(pos);
    for (;;) {
      for (std::size_t i = pos; i < text.size(); ++i) {
        if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
        if (is_line_end(text[i])) ++ends;
      }
      text.clear();
      pos = 0;
      if (!fill()) break;
      note_data(0);
    }
    return header_lines + ends + (any_data && !is_line_end(last_data_char) ? 1 : 0);
  }

  void read_header();
  void finish();
};

void LasReader::Impl::read_header() {
  start();
  // The header's lines up to and including the first section line "~A..."
  // (or all lines when there is none; or up to the first line that is not a
  // blank, a comment or ~V: the file is refused there).
  std::vector<std::string> held;
  bool seen_first = false;
  for (std::string l; header_line(l);) {
    held.push_back(std::move(l));
    const std::string_view head = trim(held.back());
    if (head.empty() || head.front() == '#') continue;
    const bool section_v = head.size() > 1 && head[0] == '~' && upper(head[1]) == 'V';
    if (!seen_first && !section_v) break;
    seen_first = true;
    if (head.size() > 1 && head[0] == '~' && upper(head[1]) == 'A') break;
  }
  const std::vector<std::string_view> lines(held.begin(), held.end());
  header_lines = lines.size();
  const std::string& file = las.file;
  std::size_t n = 0;  // 0-based index of the current line
  auto blank_or_comment = [](std::string_view s) {
    s = trim(s);
    return s.empty() || s.front() == '#';
  };
  while (n < lines.size() && blank_or_comment(lines[n])) ++n;
  if (n == lines.size()) throw DataError(file, lines.empty() ? 0 : lines.size(), "empty file: no LAS sections");
  {
    const std::string_view first_line = trim(lines[n]);
    if (first_line.size() < 2 || first_line[0] != '~' || upper(first_line[1]) != 'V')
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
      // Duplicates by an upper-cased set: a file of 200,000 curves is checked in
      // n log n, not n^2 comparisons.
      std::set<std::string> seen;
      for (const LasHeaderItem& item : section.items) {
        std::string key = item.mnemonic;
        for (char& ch : key) ch = upper(ch);
        if (!seen.insert(std::move(key)).second)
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
  note_data(pos);
  line = header_lines + 1;
  const LasHeaderItem* step = las.well_item("STEP");
  const std::optional<double> step_value = step ? parse_number(step->value) : std::nullopt;
  step_by = step_value.value_or(0.0);
}

// At the end of the data: STRT/STOP/STEP against the index values.
void LasReader::Impl::finish() {
  done = true;
  text.clear();
  text.shrink_to_fit();
  pending.clear();
  pending.shrink_to_fit();
  if (rows == 0) return;
  const std::string& file = las.file;
  // The number of `item` (the ~W item `mnemonic`); a warning and none when it
  // is missing or not a number.
  auto item_number = [&](const LasHeaderItem* item, const char* mnemonic) -> std::optional<double> {
    if (!item) {
      las.warnings.push_back(fmt::format("{}: the ~W section has no {}", file, mnemonic));
      return std::nullopt;
    }
    const std::optional<double> v = parse_number(item->value);
    if (!v)
      las.warnings.push_back(fmt::format("{}:{}: {} '{}' is not a number", file, item->line, mnemonic, item->value));
    return v;
  };
  auto check = [&](const char* mnemonic, double actual, const char* what) {
    const LasHeaderItem* item = las.well_item(mnemonic);
    const std::optional<double> v = item_number(item, mnemonic);
    if (v && !close(*v, actual)) {
      las.warnings.push_back(fmt::format("{}:{}: {} is {} but the {} index value is {}", file, item->line, mnemonic,
                                         item->value, what, csv::format_number(actual)));
    }
  };
  check("STRT", first, "first");
  check("STOP", last, "last");
  item_number(las.well_item("STEP"), "STEP");  // its steps are checked line by line (off_step_line)
  if (off_step_line != 0) {
    const LasHeaderItem* step = las.well_item("STEP");
    las.warnings.push_back(fmt::format("{}:{}: STEP is {} but the index steps by {} at line {}", file, step->line,
                                       step->value, off_step_by, off_step_line));
  }
}

LasReader::LasReader(std::istream& in, std::string file) : impl_(std::make_unique<Impl>(in, std::move(file))) {
  impl_->read_header();
}
LasReader::LasReader(LasReader&&) noexcept = default;
LasReader& LasReader::operator=(LasReader&&) noexcept = default;
LasReader::~LasReader() = default;

const LasFile& LasReader::header() const noexcept { return impl_->las; }
std::size_t LasReader::rows() const noexcept { return impl_->rows; }
const std::vector<std::string>& LasReader::warnings() const noexcept { return impl_->las.warnings; }

// ~A: one depth step per line (WRAP NO) or spanning lines (WRAP YES),
// scanned line by line in a table-driven pass over the text: the values are
// views of the text, which holds the current depth step's lines whole.
bool LasReader::next(std::vector<std::string_view>& values, std::size_t& row_line) {
  Impl& s = *impl_;
  if (s.done) return false;
  const std::string& file = s.las.file;
  const std::size_t ncurves = s.las.curves.size();
  values.resize(ncurves);
  std::size_t filled = 0;  // values of the depth step so far
  std::size_t row_start = 0;
  for (;;) {
    if (s.pos == s.text.size()) {
      // The text is read: keep the depth step's values so far, read on.
      const std::size_t keep = filled == 0 ? s.text.size() : static_cast<std::size_t>(values[0].data() - s.text.data());
      s.offsets.resize(filled);
      for (std::size_t k = 0; k < filled; ++k)
        s.offsets[k] = static_cast<std::size_t>(values[k].data() - s.text.data()) - keep;
      s.text.erase(0, keep);
      s.pos = s.text.size();
      const std::size_t from = s.text.size();
      const bool more = s.fill();
      s.note_data(from);
      for (std::size_t k = 0; k < filled; ++k)
        values[k] = std::string_view(s.text.data() + s.offsets[k], values[k].size());
      if (!more) {
        if (filled != 0) {
          const std::size_t total = s.line - 1 + (s.any_data && !is_line_end(s.last_data_char) ? 1 : 0);
          throw DataError(
              file, total,
              fmt::format("truncated: the depth step from line {} has {} of {} values", row_start, filled, ncurves));
        }
        s.finish();
        return false;
      }
    }
    const char* const base = s.text.data();
    const char* p = base + s.pos;
    const char* const end = base + s.text.size();
    if (filled == 0 && !s.las.wrapped) {
      if (const char* next = scan_data_line(p, end, values, ncurves)) {
        row_start = s.line++;
        s.pos = static_cast<std::size_t>(next - base);
        break;
      }
    }
    auto skip_blanks = [&] {
      while (p < end && data_class(*p) == blank_char) ++p;
    };
    auto end_line = [&] {  // past the line end at p (CR, LF or CRLF), if any
      while (p < end && data_class(*p) != end_char) ++p;
      if (p < end) {
        if (*p == '\r' && p + 1 < end && p[1] == '\n') ++p;
        ++p;
        ++s.line;
      }
      s.pos = static_cast<std::size_t>(p - base);
    };
    skip_blanks();
    if (p == end) {
      s.pos = s.text.size();
      continue;
    }
    if (data_class(*p) == end_char || *p == '#') {  // a blank line or a comment
      end_line();
      continue;
    }
    if (*p == '~') throw DataError(file, s.line, "a section after the ~A (data) section, which must be last");
    const std::size_t line_start = filled;
    if (filled == 0) row_start = s.line;
    while (p < end && data_class(*p) == token_char) {
      const char* const value = p;
      while (p < end && data_class(*p) == token_char) ++p;
      if (filled == ncurves) {  // one value too many: count the line's values for the message
        std::size_t count = filled - line_start + 1;
        for (skip_blanks(); p < end && data_class(*p) == token_char; skip_blanks()) {
          ++count;
          while (p < end && data_class(*p) == token_char) ++p;
        }
        if (!s.las.wrapped)
          throw DataError(file, s.line,
                          fmt::format("{} values on a data line; the ~C section defines {} curves", count, ncurves));
        throw DataError(file, s.line,
                        fmt::format("wrapped depth step (from line {}) does not add up: {} values, {} curves",
                                    row_start, line_start + count, ncurves));
      }
      values[filled++] = std::string_view(value, static_cast<std::size_t>(p - value));
      skip_blanks();
    }
    if (!s.las.wrapped && filled != ncurves)
      throw DataError(file, s.line,
                      fmt::format("{} values on a data line; the ~C section defines {} curves", filled, ncurves));
    end_line();
    if (filled == ncurves) break;
  }
  // The index (first curve): a number, never NULL; its steps against STEP.
  const std::string_view index = values[0];
  const std::optional<double> v = parse_number(index);
  if (!v)
    throw DataError(file, row_start,
                    fmt::format("index {} value '{}' is not a number", s.las.curves[0].mnemonic, index));
  if (s.las.null_value && *v == *s.las.null_value)
    throw DataError(file, row_start,
                    fmt::format("index {} value '{}' is the NULL value: the depth step has no index",
                                s.las.curves[0].mnemonic, index));
  if (s.rows == 0) s.first = *v;
  if (s.rows > 0 && s.step_by != 0.0 && s.off_step_line == 0 && !close(*v - s.last, s.step_by)) {
    s.off_step_line = row_start;
    s.off_step_by = *v - s.last;
  }
  s.last = *v;
  ++s.rows;
  row_line = row_start;
  return true;
}

LasFile read_las(std::istream& in, const std::string& file) {
  // The input's size when the stream tells it (a file), for the room the
  // texts need.
  std::optional<std::size_t> input_bytes;
  const std::istream::pos_type here = in.tellg();
  if (here != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {
    const std::streamoff size = in.tellg() - here;
    in.seekg(here);
    if (size > 0) input_bytes = static_cast<std::size_t>(size);
  }
  in.clear();
  LasReader reader(in, file);
  LasFile las = reader.header();
  const std::size_t ncurves = las.curves.size();
  constexpr std::size_t sample_rows = 4096;
  std::vector<std::string_view> values;
  std::size_t line = 0;
  while (reader.next(values, line)) {
    for (std::size_t k = 0; k < ncurves; ++k) las.curves[k].text.push_back(values[k]);
    las.row_lines.push_back(line);
    if (las.row_lines.size() == sample_rows && input_bytes) {
      // Room for the whole file at the first depth steps' rate, with 10 % to
      // spare (an index widens down a log: 999.5 then 1000.0): a million
      // depth steps are then read without regrowing a buffer.
      std::vector<std::size_t> chars(ncurves, 0);
      std::size_t sample_bytes = 0;  // their length in the file: the values and a separator after each
      for (std::size_t k = 0; k < ncurves; ++k) {
        for (std::size_t r = 0; r < sample_rows; ++r) chars[k] += las.curves[k].text[r].size();
        sample_bytes += chars[k] + sample_rows;
      }
      const double scale = 1.1 * static_cast<double>(*input_bytes) / static_cast<double>(sample_bytes);
      const auto rows = static_cast<std::size_t>(scale * static_cast<double>(sample_rows)) + 16;
      for (std::size_t k = 0; k < ncurves; ++k)
        las.curves[k].text.reserve(rows, static_cast<std::size_t>(scale * static_cast<double>(chars[k])) + 64);
      las.row_lines.reserve(rows);
      advise_huge_pages(las.row_lines.data(), rows * sizeof(std::size_t));
    }
  }
  las.warnings = reader.warnings();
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
}

}  // namespace plumb
