#include "plumb/io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <set>
#include <utility>

#include <plumb/core/error.hpp>

#include "core/ascii_text.hpp"
#include "core/text_escape.hpp"
#include "io/input_file.hpp"
#include "io/plain_decimal.hpp"

namespace plumb::csv {

namespace {

using ascii::is_blank;
constexpr auto trim = ascii::trim_blanks;

bool is_comment_or_blank(std::string_view line) {
  const auto t = trim(line);
  return t.empty() || t.front() == '#';
}

// Text shown in a message: quoted, cut short, control characters escaped.
std::string shown(std::string_view text) {
  std::string out = "'";
  std::size_t n = 0;
  for (char c : text) {
    if (++n > 40) {
      out += "...";
      break;
    }
    if (static_cast<unsigned char>(c) < 0x20)
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out + "'";
}

// split_line into `fields`, reusing its strings' storage (a data row of a
// million-row file then costs no allocation). false when a quote is left open
// or text follows a closing quote; `fields` is then unspecified.
bool split_into(std::string_view line, std::vector<std::string>& fields) {
  std::size_t used = 0;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    while (i < n && is_blank(line[i])) ++i;
    if (used == fields.size()) fields.emplace_back();
    std::string& field = fields[used++];
    field.clear();
    if (i < n && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < n) {
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            field += '"';
            i += 2;
          } else {
            ++i;
            closed = true;
            break;
          }
        } else {
          field += line[i++];
        }
      }
      if (!closed) return false;
      while (i < n && is_blank(line[i])) ++i;
      if (i < n && line[i] != ',') return false;  // junk after a closing quote
    } else {
      const std::size_t start = i;
      while (i < n && line[i] != ',') ++i;
      field.assign(trim(line.substr(start, i - start)));
    }
    if (i >= n) break;
    ++i;  // the comma
  }
  fields.resize(used);
  return true;
}

}  // namespace

std::optional<std::vector<std::string>> split_line(std::string_view line) {
  std::vector<std::string> fields;
  if (!split_into(line, fields)) return std::nullopt;
  return fields;
}

std::optional<double> parse_number(std::string_view text) {
  if (double v; decimal::read_plain(text, v)) return v;
  text = trim(text);
  if (!decimal::drop_plus(text) || text.empty()) return std::nullopt;
  // Only plain decimal text is data: from_chars in the general format reads
  // no hexadecimal, and "inf", "nan" (which it reads) are refused as not
  // finite below.
  double value = 0.0;
  const auto* first = text.data();
  const auto* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) return std::nullopt;
  return value;
}

Reader::Reader(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {
  std::string line;
  while (read_line(line)) {
    if (is_comment_or_blank(line)) {
      const auto t = trim(line);
      if (!t.empty()) comments_.emplace_back(trim(t.substr(1)));
      continue;
    }
    auto fields = split_line(line);
    if (!fields) fail(line_no_, "unterminated quote in the header");
    header_ = std::move(*fields);
    header_line_ = line_no_;
    std::set<std::string_view> seen;  // n log n: a header of 200,000 columns is no pathology
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (header_[i].empty()) fail(line_no_, fmt::format("header column {} has no name", i + 1));
      if (!seen.insert(header_[i]).second)
        fail(line_no_, fmt::format("column '{}' appears twice in the header", header_[i]));
    }
    return;
  }
  fail(0, line_no_ == 0 ? "empty file: expected a header row" : "no header row: the file holds only comments");
}

bool Reader::read_line(std::string& line) {
  if (!read_line_bounded(in_, line)) {
    if (in_.bad()) fail(line_no_, "read error");
    return false;
  }
  ++line_no_;
  if (line.size() > max_line_bytes) fail(line_no_, line_too_long());
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line_no_ == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
  return true;
}

std::optional<std::size_t> Reader::find(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::vector<std::size_t> Reader::mean_columns() const {
  std::vector<std::size_t> cols;
  for (const char* name : {"t", "md"})
    if (auto c = find(name)) cols.push_back(*c);
  return cols;
}

bool Reader::next(Row& row) {
  std::string& line = line_;
  while (read_line(line)) {
    if (is_comment_or_blank(line)) continue;
    if (!split_into(line, row.fields)) fail_quotes(line_no_);
    if (row.fields.size() != header_.size())
      fail_field_count(line_no_, row.fields.size(),
                       row.fields.size() > header_.size() ? std::string_view(row.fields[header_.size()]) : "");
    row.line = line_no_;
    ++rows_;
    return true;
  }
  return false;
}

void Reader::fail_quotes(std::size_t line) const { fail(line, "unterminated quote or text after a closing quote"); }

void Reader::fail_field_count(std::size_t line, std::size_t count, std::string_view extra) const {
  if (count < header_.size())
    fail(line, fmt::format("row has {} fields, the header has {}: column '{}' is missing", count, header_.size(),
                           header_[count]));
  fail(line, fmt::format("row has {} fields, the header has {}: extra value {}", count, header_.size(), shown(extra)));
}

bool is_comment_or_blank_line(std::string_view line) { return is_comment_or_blank(line); }

bool split_fields(std::string_view line, std::vector<std::string>& fields) { return split_into(line, fields); }

double Reader::number(const Row& row, std::size_t col) const {
  const std::string& text = row.fields.at(col);
  if (auto v = parse_number(text)) return *v;
  if (trim(text).empty()) fail(row.line, fmt::format("column '{}': empty value, expected a number", header_[col]));
  fail(row.line, fmt::format("column '{}': {} is not a finite number", header_[col], shown(text)));
}

long long Reader::integer(const Row& row, std::size_t col) const {
  const auto t = trim(row.fields.at(col));
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc::result_out_of_range && ptr == t.data() + t.size())
    fail(row.line, fmt::format("column '{}': {} is out of range (an integer from {} to {})", header_[col],
                               shown(row.fields.at(col)), std::numeric_limits<long long>::min(),
                               std::numeric_limits<long long>::max()));
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
    fail(row.line, fmt::format("column '{}': {} is not an integer", header_[col], shown(row.fields.at(col))));
  return value;
}

namespace {

// One pass over the field (find_first_of with a set of four calls memchr once
// per character).
bool needs_quotes(std::string_view field) {
  if (field.empty()) return false;
  // A row whose first field began with '#' would read back as a comment.
  if (is_blank(field.front()) || is_blank(field.back()) || field.front() == '#') return true;
  for (char c : field)
    if (c == ',' || c == '"' || c == '\r' || c == '\n') return true;
  return false;
}

void append_quoted(std::string& out, std::string_view field) {
  out += '"';
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

std::string quote(std::string_view field) {
  if (!needs_quotes(field)) return std::string(field);
  std::string out;
  append_quoted(out, field);
  return out;
}

void append_field(std::string& out, std::string_view field) {
  if (needs_quotes(field))
    append_quoted(out, field);
  else
    out += field;
}

void write_row(std::ostream& out, const std::vector<std::string>& fields) {
  // The row is assembled in a reused buffer and written at once: one stream
  // call per row instead of two per field.
  thread_local std::string line;
  line.clear();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    if (needs_quotes(fields[i]))
      append_quoted(line, fields[i]);
    else
      line += fields[i];
  }
  line += '\n';
  out.write(line.data(), static_cast<std::streamsize>(line.size()));
}

// fmt::to_string writes the same shortest round-trip text as fmt::format("{}", value)
// without parsing a format string at run time.
std::string format_number(double value) { return fmt::to_string(value); }

namespace {
constexpr std::size_t row_writer_block = std::size_t(1) << 20;
}  // namespace

namespace {
constexpr double two_pow_52 = 4503599627370496.0;
constexpr double pow10_table[max_fixed_decimals + 1] = {1e0, 1e1, 1e2, 1e3,  1e4,  1e5, 1e6,
                                                        1e7, 1e8, 1e9, 1e10, 1e11, 1e12};

// a * s rounded to the nearest integer, of the exact product (not of the
// double a * s): when the rounded product lands on a half, the product's
// rounding error (exact, by an fma) decides; an exact half goes to the even
// neighbour, as printf and fmt round. For |a * s| < 2^52.
double round_product(double a, double s) {
  const double p = a * s;
  // The nearest integer to p: p + 2^52 has no bits below 1 (|p| < 2^52), so
  // the addition rounds it (the one instruction std::round is not without
  // SSE4.1).
  const double big = std::copysign(two_pow_52, p);
  const double r = (p + big) - big;
  if (std::fabs(r - p) != 0.5) return r;
  const double err = std::fma(a, s, -p);
  const double lo = std::floor(p);
  if (err > 0) return lo + 1;
  if (err < 0) return lo;
  return std::fmod(lo, 2.0) == 0 ? lo : lo + 1;
}

constexpr char digit_pairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The N digits of u < 10^N at p[0, N), two at a time from the right.
template <int N, class U>
void put_digits(char* p, U u) {
  int k = N;
  for (; k >= 2; k -= 2) {
    const auto pair = static_cast<unsigned>(u % 100) * 2;
    u /= 100;
    p[k - 1] = digit_pairs[pair + 1];
    p[k - 2] = digit_pairs[pair];
  }
  if (k == 1) p[0] = static_cast<char>('0' + u);
}

// The decimal digits of u (no leading zeros; "0" for 0) at p; returns
// their end.
char* put_integer(char* p, std::uint64_t u) {
  if (u < 10) {
    *p = static_cast<char>('0' + u);
    return p + 1;
  }
  if (u < 100) {
    std::memcpy(p, digit_pairs + 2 * u, 2);
    return p + 2;
  }
  if (u < 1000) {
    p[0] = static_cast<char>('0' + u / 100);
    std::memcpy(p + 1, digit_pairs + 2 * (u % 100), 2);
    return p + 3;
  }
  int n = 4;  // digits of u
  for (std::uint64_t t = u / 10000; t; t /= 10) ++n;
  char* q = p + n;
  while (u >= 100) {
    q -= 2;
    std::memcpy(q, digit_pairs + 2 * (u % 100), 2);
    u /= 100;
  }
  if (u >= 10)
    std::memcpy(q - 2, digit_pairs + 2 * u, 2);
  else
    q[-1] = static_cast<char>('0' + u);
  return p + n;
}

// `q` >= 0 written with D digits after the point: q / 10^D, the point, the
// remainder with its leading zeros. D is a template argument so that the
// divisions by 10^D and 100 are multiplications.
template <int D>
char* put_scaled_d(char* p, std::uint64_t q) {
  if constexpr (D == 0) {
    return put_integer(p, q);
  } else {
    constexpr std::uint64_t scale = [] {
      std::uint64_t s = 1;
      for (int k = 0; k < D; ++k) s *= 10;
      return s;
    }();
    p = put_integer(p, q / scale);
    *p++ = '.';
    if constexpr (D <= 9)
      put_digits<D>(p, static_cast<std::uint32_t>(q % scale));
    else
      put_digits<D>(p, q % scale);
    return p + D;
  }
}

using PutScaled = char* (*)(char*, std::uint64_t);
template <int... D>
constexpr std::array<PutScaled, sizeof...(D)> put_scaled_table(std::integer_sequence<int, D...>) {
  return {&put_scaled_d<D>...};
}
constexpr auto put_scaled_by_decimals = put_scaled_table(std::make_integer_sequence<int, max_fixed_decimals + 1>{});

// put_scaled_d for 0 <= decimals <= max_fixed_decimals.
char* put_scaled(char* p, std::uint64_t q, int decimals) { return put_scaled_by_decimals[decimals](p, q); }
}  // namespace

// Integer arithmetic instead of fmt's "{:.Nf}" (which takes the exact decimal
// expansion of the double, several times slower: bench/bench_csv_io.cpp),
// with the same text: the value scaled by 10^N is rounded once, exactly
// (round_product), then written as integer digits with the point put in.
char* write_fixed(char* p, double value, int decimals, double wrap) {
  if (!std::isfinite(value)) return p;
  decimals = std::clamp(decimals, 0, max_fixed_decimals);
  const double scale = pow10_table[decimals];
  if (!(std::fabs(value) * scale < two_pow_52)) return fmt::format_to(p, "{:.{}f}", value, decimals);
  double q = round_product(value, scale);
  if (wrap > 0 && q == wrap * scale) q = 0;
  if (q < 0) *p++ = '-';  // a value that rounds to 0 has no sign
  return put_scaled(p, static_cast<std::uint64_t>(std::fabs(q)), decimals);
}

void append_fixed(std::string& out, double value, int decimals, double wrap) {
  char buf[max_fixed_chars];
  out.append(buf, write_fixed(buf, value, decimals, wrap));
}

// fmt's "{:.Pg}" for the values |G| and |B| take (>= 1 in their units, below
// 10^P), by the same exact rounding; fmt writes the others (below 1, the
// exponent form, more than 12 digits).
char* write_significant(char* p, double value, int digits) {
  if (!std::isfinite(value)) return p;
  digits = std::clamp(digits, 1, 17);
  const double a = std::fabs(value);
  if (digits <= max_fixed_decimals && a >= 1.0 && a < pow10_table[digits]) {
    int x = 0;  // the decimal exponent: 10^x <= a < 10^(x+1)
    while (x + 1 < digits && a >= pow10_table[x + 1]) ++x;
    int decimals = digits - 1 - x;
    double q = round_product(a, pow10_table[decimals]);
    if (q >= pow10_table[digits]) {  // rounded up to the next power of ten
      --decimals;
      q = round_product(a, pow10_table[std::max(decimals, 0)]);
    }
    if (decimals >= 0) {
      if (value < 0) *p++ = '-';
      p = put_scaled(p, static_cast<std::uint64_t>(q), decimals);
      if (decimals > 0) {  // %g drops the fraction's trailing zeros, and a point left alone
        while (p[-1] == '0') --p;
        if (p[-1] == '.') --p;
      }
      return p;
    }
  }
  return fmt::format_to(p, "{:.{}g}", value, digits);
}

void append_significant(std::string& out, double value, int digits) {
  char buf[max_significant_chars];
  out.append(buf, write_significant(buf, value, digits));
}

void RowWriter::separate() {
  if (row_started_) buf_ += ',';
  row_started_ = true;
}

void RowWriter::text(std::string_view field) {
  separate();
  if (needs_quotes(field))
    append_quoted(buf_, field);
  else
    buf_ += field;
}

// The text of format_number(), appended in place.
void RowWriter::number(double value) {
  separate();
  fmt::format_to(std::back_inserter(buf_), "{}", value);
}

void RowWriter::integer(long long value) {
  separate();
  fmt::format_to(std::back_inserter(buf_), "{}", value);
}

void RowWriter::end_row() {
  buf_ += '\n';
  row_started_ = false;
  if (buf_.size() > row_writer_block) flush();
}

void RowWriter::line(std::string_view text) {
  buf_ += text;
  end_row();
}

void RowWriter::comment(std::string_view text) {
  buf_ += "# ";
  line(one_line(text));  // a line break in metadata would end the comment
}

void RowWriter::flush() {
  out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  buf_.clear();
}

}  // namespace plumb::csv
