#include "plumb/io/well_log.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>

#include "core/ascii_text.hpp"
#include "core/text_escape.hpp"
#include "io/output_file.hpp"
#include "io/well_log_detail.hpp"

namespace plumb {

namespace {

using ascii::iequal;
using ascii::lower;
constexpr auto trim = ascii::trim_blanks;

}  // namespace

LogFormat parse_log_format(std::string_view text) {
  if (text == "csv") return LogFormat::csv;
  if (text == "las") return LogFormat::las;
  throw ParameterError("format", fmt::format("expected las or csv, got '{}'", text));
}

std::optional<LogFormat> log_format_of_name(std::string_view path) {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos || path.find('/', dot) != std::string_view::npos) return std::nullopt;
  const std::string_view ext = path.substr(dot + 1);
  if (iequal(ext, "las")) return LogFormat::las;
  if (iequal(ext, "csv")) return LogFormat::csv;
  return std::nullopt;
}

LogFormat log_format_of_text(std::string_view head) {
  if (head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
  // UTF-16 with a byte-order mark: only LAS is read in UTF-16.
  if (head.substr(0, 2) == "\xFF\xFE" || head.substr(0, 2) == "\xFE\xFF") return LogFormat::las;
  while (!head.empty()) {
    const auto end = head.find_first_of("\r\n");
    const std::string_view line = trim(head.substr(0, end));
    if (!line.empty() && line.front() != '#') return line.front() == '~' ? LogFormat::las : LogFormat::csv;
    if (end == std::string_view::npos) break;
    head.remove_prefix(end + 1);
  }
  return LogFormat::csv;
}

namespace {

// A unit's spellings (lower case, as parse_triad_unit folds them), its
// canonical name and its factor to SI. Adding a unit is one entry here.
struct UnitEntry {
  const char* spelling;
  const char* name;
  double to_si;
};
constexpr double g0 = 9.80665;  // standard gravity, m/s^2 (CGPM 1901)
constexpr UnitEntry acceleration_units[] = {{"m/s2", "m/s2", 1.0},
                                            {"m/s/s", "m/s2", 1.0},
                                            {"mps2", "m/s2", 1.0},
                                            {"m/sec2", "m/s2", 1.0},
                                            {"ft/s2", "ft/s2", 0.3048},
                                            {"ft/s/s", "ft/s2", 0.3048},
                                            {"fps2", "ft/s2", 0.3048},
                                            {"g", "g", g0},
                                            {"gn", "g", g0},
                                            {"mg", "mg", g0 * 1e-3},
                                            {"mgn", "mg", g0 * 1e-3}};
constexpr UnitEntry field_units[] = {{"nt", "nT", 1e-9}, {"gamma", "nT", 1e-9},  {"ut", "uT", 1e-6},
                                     {"mt", "mT", 1e-3}, {"g", "G", 1e-4},       {"gauss", "G", 1e-4},
                                     {"mg", "mG", 1e-7}, {"mgauss", "mG", 1e-7}, {"t", "T", 1.0}};

std::span<const UnitEntry> triad_units(bool magnetic) {
  if (magnetic) return field_units;
  return acceleration_units;
}

// "m/s2, ft/s2, g, mg": the canonical names, in the table's order.
std::string triad_unit_names(bool magnetic) {
  std::string out;
  std::vector<std::string_view> seen;
  for (const UnitEntry& e : triad_units(magnetic)) {
    if (std::find(seen.begin(), seen.end(), e.name) != seen.end()) continue;
    seen.push_back(e.name);
    out += (out.empty() ? "" : ", ") + std::string(e.name);
  }
  return out;
}

}  // namespace

std::optional<TriadUnit> parse_triad_unit(std::string_view text, bool magnetic) {
  // Lower-case ASCII, micro signs (U+00B5, U+03BC) as 'u', "^" and "**" dropped:
  // "M/S^2", "m/s**2" and "m/s2" are one unit.
  std::string u;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::string_view rest = text.substr(i);
    if (rest.substr(0, 2) == "\xC2\xB5" || rest.substr(0, 2) == "\xCE\xBC") {
      u += 'u';
      ++i;
    } else if (text[i] == '^' || text[i] == '*') {
    } else {
      u += lower(text[i]);
    }
  }
  for (const UnitEntry& e : triad_units(magnetic))
    if (u == e.spelling) return TriadUnit{e.name, e.to_si};
  return std::nullopt;
}

const std::array<std::vector<std::string_view>, 6> default_curve_mnemonics{{
    {"GX", "ACCX", "ACC_X", "ACCELX", "GRAVX"},
    {"GY", "ACCY", "ACC_Y", "ACCELY", "GRAVY"},
    {"GZ", "ACCZ", "ACC_Z", "ACCELZ", "GRAVZ"},
    {"BX", "MAGX", "MAG_X", "MX", "HX"},
    {"BY", "MAGY", "MAG_Y", "MY", "HY"},
    {"BZ", "MAGZ", "MAG_Z", "MZ", "HZ"},
}};

namespace {
// The digits before the decimal point of a plain decimal (no exponent),
// leading zeros dropped, and its sign; nullopt with an exponent.
std::optional<std::pair<std::size_t, bool>> integer_digits(std::string_view t) {
  std::size_t i = 0;
  bool negative = false;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) negative = t[i++] == '-';
  while (i < t.size() && t[i] == '0') ++i;
  const std::size_t first = i;
  while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
  const std::size_t n = i - first;
  for (; i < t.size(); ++i)
    if (t[i] == 'e' || t[i] == 'E') return std::nullopt;
  return std::pair{n, negative};
}
}  // namespace

LasRows::LasRows(LasReader reader) : reader_(std::move(reader)) { init(); }

LasRows::LasRows(std::unique_ptr<std::istream> in, std::string file)
    : owned_(std::move(in)), reader_(*owned_, std::move(file)) {
  init();
}

void LasRows::init() {
  const LasFile& las = this->las();
  factor_.assign(las.curves.size(), 1.0);
  for (const LasCurve& c : las.curves) header_.push_back(c.mnemonic);
  if (const LasSection* c = las.section('C')) header_line_ = c->line;
  null_ = las.null_value;
  // The digit count of NULL's value as a plain decimal (-999.25: 3, negative);
  // from its text when it is one, else none (every value is then parsed).
  if (las.null_value && las.null_text && std::abs(*las.null_value) >= 1.0) {
    const auto d = integer_digits(*las.null_text);
    if (d && parse_las_number(*las.null_text) == las.null_value) null_digits_ = d;
  }
}

std::optional<std::size_t> LasRows::find(std::string_view mnemonic) const { return las().find_curve(mnemonic); }

bool LasRows::next_values(std::vector<std::string_view>& values, std::size_t& line) {
  return reader_.next(values, line);
}

bool LasRows::next(csv::Row& row) {
  if (!next_values(values_, row.line)) return false;
  row.fields.resize(values_.size());
  for (std::size_t k = 0; k < values_.size(); ++k) row.fields[k].assign(values_[k]);
  return true;
}

double LasRows::number(const csv::Row& row, std::size_t col) const {
  const std::string& text = row.fields.at(col);
  if (auto v = parse_las_number(text)) return *v;
  fail(row.line, fmt::format("curve {}: value '{}' is not a number (nor the NULL value)", header_[col], text));
}

bool LasRows::is_null_text(std::string_view text) const {
  if (!las().null_value) return false;
  if (las().null_text && text == *las().null_text) return true;
  // A number can equal NULL only with as many integer digits and the same
  // sign: most values are told apart without parsing them.
  if (null_digits_) {
    const auto d = integer_digits(text);
    if (d && *d != *null_digits_) return false;
  }
  return is_null_number(parse_las_number(text));
}

bool LasRows::is_null(const csv::Row& row, std::size_t col) const { return is_null_text(row.fields[col]); }

double LasRows::unit_factor(std::size_t col) const { return factor_.at(col); }

std::size_t LasRows::curve_line(std::size_t col) const {
  const LasSection* c = las().section('C');
  if (!c) return 0;
  // The items of ~C are the curves, in order.
  return col < c->items.size() ? c->items[col].line : c->line;
}

LasRows::Units LasRows::set_triads(const AxisMap& axes) {
  Units units;
  for (int t = 0; t < 2; ++t) {
    const bool magnetic = t == 1;
    std::array<std::optional<std::size_t>, 3> col;
    for (std::size_t i = 0; i < 3; ++i) col[i] = find(axes.channel[3 * t + i].column);
    if (!col[0] || !col[1] || !col[2]) continue;  // FrameReader says what is missing
    std::array<std::optional<TriadUnit>, 3> unit;
    std::size_t empty = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const LasCurve& c = las().curves[*col[i]];
      if (trim(c.unit).empty()) {
        ++empty;
        continue;
      }
      unit[i] = parse_triad_unit(c.unit, magnetic);
      if (!unit[i])
        fail(curve_line(*col[i]),
             fmt::format("curve {}: unit '{}' is not {} unit ({})", c.mnemonic, c.unit,
                         magnetic ? "a magnetic-field" : "an acceleration", triad_unit_names(magnetic)));
    }
    if (empty != 0 && empty != 3) {
      std::size_t i = 0;
      while (unit[i]) ++i;
      fail(curve_line(*col[i]),
           fmt::format("curve {} has no unit while the other curves of its triad have one: give its unit in ~C",
                       las().curves[*col[i]].mnemonic));
    }
    (magnetic ? units.magnetic_text : units.gravity_text) = las().curves[*col[0]].unit;
    if (empty == 3) continue;
    (magnetic ? units.magnetic : units.gravity) = unit[0];
    for (std::size_t i = 0; i < 3; ++i) {
      factor_[*col[i]] = unit[i]->to_si / unit[0]->to_si;
      if (unit[i]->name != unit[0]->name)
        units.converted.push_back(fmt::format(
            "curve {} is in '{}' ({}) while {} is in '{}' ({}): its values are converted to {} (x {:.6g}); check "
            "the units in ~C if the curves of one sensor should share one",
            las().curves[*col[i]].mnemonic, las().curves[*col[i]].unit, unit[i]->name, las().curves[*col[0]].mnemonic,
            las().curves[*col[0]].unit, unit[0]->name, unit[0]->name, factor_[*col[i]]));
    }
  }
  return units;
}

AxisMap resolve_las_curves(const LasRows& rows, const AxisMap& axes) {
  AxisMap out = axes;
  for (std::size_t k = 0; k < 6; ++k) {
    if (axes.given[k]) continue;
    std::optional<std::size_t> found;
    for (std::string_view m : default_curve_mnemonics[k]) {
      const auto c = rows.find(m);
      if (!c) continue;
      if (found)
        rows.fail(rows.curve_line(*c),
                  fmt::format("curves {} and {} could both be {}: name the one to use with --curves {}={}",
                              rows.header()[*found], rows.header()[*c], AxisMap::names[k], AxisMap::names[k],
                              rows.header()[*found]));
      found = c;
    }
    if (found) out.channel[k] = {rows.header()[*found], 1};
  }
  return out;
}

std::optional<std::string> implausible_magnitudes(const LasRows::Units& units, double median_g,
                                                  std::optional<double> median_b) {
  std::string out;
  if (units.gravity) {
    const double g_in_unit = 9.80665 / units.gravity->to_si;
    const double ratio = median_g / g_in_unit;
    if (!(ratio > 0.5 && ratio < 2.0))
      out = fmt::format(
          "the median |G| is {:.6g} {} where about {:.6g} {}{} is expected ({:.3g} times as much): is the "
          "accelerometer's unit right?",
          median_g, units.gravity_text, g_in_unit, units.gravity_text, units.gravity->name == "g" ? "" : " (1 g)",
          ratio);
  }
  if (units.magnetic && median_b) {
    const double ut = *median_b * units.magnetic->to_si * 1e6;
    if (!(ut > 10.0 && ut < 100.0)) {
      if (!out.empty()) out += "; ";
      out += fmt::format(
          "the median |B| is {:.6g} {} = {:.4g} uT, outside the Earth's 10-100 uT: is the magnetometer's unit right?",
          *median_b, units.magnetic_text, ut);
    }
  }
  if (out.empty()) return std::nullopt;
  return out;
}

void LogWriter::note(const std::string& text) {
  if (closed_) throw std::logic_error("LogWriter::note after the header was closed");
  notes_.push_back(text);
}

void LogWriter::row(const std::vector<std::string>& fields, const LogValues& values) {
  if (closed_)
    write_row(fields, values);
  else
    held_.push_back({fields, values});
}

void LogWriter::close_header() {
  if (closed_) return;
  closed_ = true;
  write_header();
  for (const Held& h : held_) write_row(h.fields, h.values);
  held_.clear();
  held_.shrink_to_fit();
}

void LogWriter::finish() {
  close_header();
  write_end();
}

void LogWriter::flush() {
  if (closed_) write_buffered();
}

namespace {

// ---------------------------------------------------------------- CSV output

class CsvLogWriter final : public LogWriter {
 public:
  CsvLogWriter(std::ostream& out, const RowSource& source, std::vector<LogColumn> inserted,
               std::vector<LogColumn> computed)
      : w_(out), source_(source), las_(dynamic_cast<const LasRows*>(&source)), computed_(std::move(computed)) {
    header_ = source.header();
    for (const LogColumn& c : inserted) header_.push_back(c.csv_name);
    for (const LogColumn& c : computed_) header_.push_back(c.csv_name);
  }

 private:
  void write_header() override {
    if (const auto* csv = dynamic_cast<const csv::Reader*>(&source_))
      for (const auto& c : csv->leading_comments()) w_.line(c.empty() ? "#" : "# " + c);
    if (las_) {
      const LasFile& las = las_->las();
      w_.comment(fmt::format("LAS file {} (VERS {}), its header as read:", las.file, las.version));
      for (const LasSection& s : las.sections) {
        w_.comment(s.title);
        for (const std::string& line : s.lines) w_.comment(line);
      }
      if (las.null_text)
        w_.comment(fmt::format("the LAS NULL value {} is written here as an empty field", *las.null_text));
    }
    for (const std::string& n : notes_) w_.comment(n);
    for (const std::string& h : header_) w_.text(h);
    w_.end_row();
  }
  void write_row(const std::vector<std::string>& fields, const LogValues& values) override {
    const std::size_t input_columns = las_ ? las_->header().size() : 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i < input_columns && las_->is_null_text(fields[i]))
        w_.text("");
      else
        w_.text(fields[i]);
    }
    for (std::size_t i = 0; i < computed_.size(); ++i)
      w_.text(computed_[i].flag_words ? computed_[i].flag_words(values.flags) : values.text[i]);
    w_.end_row();
  }
  void write_end() override { w_.flush(); }
  void write_buffered() override { w_.flush(); }

  csv::RowWriter w_;
  const RowSource& source_;
  const LasRows* las_;
  std::vector<LogColumn> computed_;
  std::vector<std::string> header_;
};

// ---------------------------------------------------------------- LAS output

// A mnemonic LAS can hold: no blank, '.', ':' (others replaced by '_').
std::string las_mnemonic(std::string_view name) {
  std::string out(name);
  for (char& c : out)
    if (c == ' ' || c == '\t' || c == '.' || c == ':' || static_cast<unsigned char>(c) < 0x20) c = '_';
  // A line starting with '~' starts a section, one starting with '#' is a comment.
  if (!out.empty() && (out.front() == '~' || out.front() == '#')) out.front() = '_';
  return out;
}

// A line of free text for ~O: one line (one_line(): a line break in a
// file name or a sensor id written as "\n"), and never read as a section ('~').
std::string other_line(std::string_view text) {
  std::string out = one_line(text);
  const auto first = out.find_first_not_of(" \t");
  if (first != std::string::npos && out[first] == '~') out.insert(first, "# ");
  return out;
}

std::string curve_line_text(std::string_view mnemonic, std::string_view unit, std::string_view description) {
  return fmt::format("{:<8}.{:<8} : {}", mnemonic, unit, description);
}

// The directory of the spools (TMPDIR, else /tmp), which names them in a message.
std::string spool_directory() {
  const char* env = std::getenv("TMPDIR");
  return env && *env ? env : "/tmp";
}

// The rows of a LAS output that cannot go out before its last row has come
// (its ~W STRT/STOP/STEP, a CSV column's kind and its codes depend on every
// row): each row's field texts in a spool on disk (make_spool: a temporary
// file without a name), read back once the header is written, so that the
// memory does not grow with the log's length. A field is its length (4
// bytes) and its bytes.
class RowSpool {
 public:
  explicit RowSpool(std::string for_path) : name_(std::move(for_path)) {}
  RowSpool(const RowSpool&) = delete;
  RowSpool& operator=(const RowSpool&) = delete;
  ~RowSpool() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// One field of the row being written.
  void add(std::string_view text) {
    const auto n = static_cast<std::uint32_t>(text.size());  // a field is within a line: at most 64 MiB
    char length[sizeof n];
    std::memcpy(length, &n, sizeof n);
    out_.append(length, sizeof n);
    out_.append(text);
    if (out_.size() >= block) write_out();
  }
  /// From the first row again (what is written so far, all of it).
  void rewind() {
    write_out();
    if (fd_ >= 0 && ::lseek(fd_, 0, SEEK_SET) < 0) fail(errno);
    in_.clear();
    pos_ = 0;
    at_end_ = fd_ < 0;
  }
  /// The next row's `n` fields into `fields` (their storage reused); false
  /// at the end.
  bool row(std::vector<std::string>& fields, std::size_t n) {
    fields.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t length = 0;
      if (!have(sizeof length)) {
        if (k == 0) return false;
        throw std::logic_error("RowSpool: a row cut short");
      }
      std::memcpy(&length, in_.data() + pos_, sizeof length);
      pos_ += sizeof length;
      if (!have(length)) throw std::logic_error("RowSpool: a field cut short");
      fields[k].assign(in_.data() + pos_, length);
      pos_ += length;
    }
    return true;
  }

 private:
  static constexpr std::size_t block = std::size_t{1} << 20;
  [[noreturn]] void fail(int error_number) const {
    throw DataError(name_, 0, fmt::format("cannot write the temporary file: {}", std::strerror(error_number)));
  }
  void write_out() {
    if (out_.empty()) return;
    if (fd_ < 0) fd_ = make_spool(name_);
    std::size_t done = 0;
    while (done < out_.size()) {
      const ssize_t k = ::write(fd_, out_.data() + done, out_.size() - done);
      if (k < 0 && errno == EINTR) continue;
      if (k < 0) fail(errno);
      done += static_cast<std::size_t>(k);
    }
    out_.clear();
  }
  // At least `n` bytes from pos_ in in_ (reading more); false at the end.
  bool have(std::size_t n) {
    if (in_.size() - pos_ >= n) return true;
    in_.erase(0, pos_);
    pos_ = 0;
    while (!at_end_ && in_.size() < n) {
      const std::size_t old = in_.size();
      in_.resize(old + std::max(block, n - old));
      const ssize_t k = ::read(fd_, in_.data() + old, in_.size() - old);
      if (k < 0 && errno == EINTR) {
        in_.resize(old);
        continue;
      }
      if (k < 0) {
        const int e = errno;
        throw DataError(name_, 0, fmt::format("cannot read the temporary file back: {}", std::strerror(e)));
      }
      in_.resize(old + static_cast<std::size_t>(k));
      if (k == 0) at_end_ = true;
    }
    return in_.size() - pos_ >= n;
  }
  std::string name_;
  int fd_ = -1;  ///< made at the first block written out
  std::string out_, in_;
  std::size_t pos_ = 0;
  bool at_end_ = true;
};

// STRT, STOP and STEP of an index, from its texts one row at a time: the
// first and last texts, and the step when every step is the first one
// (within 1e-9 of it, relative; 0 otherwise or with fewer than 2 rows).
class IndexRange {
 public:
  void add(std::string_view text) {
    const std::optional<double> q = parse_las_number(text);
    if (rows_ == 0) {
      first_ = text;
      a_ = q;
    } else {
      if (rows_ == 1) {
        d_ = a_ && q ? *q - *a_ : 0.0;
        regular_ = a_ && q && d_ != 0.0;
      }
      regular_ = regular_ && prev_ && q && std::abs((*q - *prev_) - d_) <= 1e-9 * std::max(std::abs(d_), 1.0);
    }
    last_ = text;
    prev_ = q;
    ++rows_;
  }
  const std::string& first() const noexcept { return first_; }
  const std::string& last() const noexcept { return last_; }
  std::string step() const { return rows_ >= 2 && regular_ ? csv::format_number(d_) : std::string("0"); }

 private:
  std::size_t rows_ = 0;
  std::string first_, last_;
  std::optional<double> a_, prev_;
  double d_ = 0.0;
  bool regular_ = false;
};

class LasLogWriter final : public LogWriter {
 public:
  LasLogWriter(std::ostream& out, const RowSource& source, std::vector<LogColumn> inserted,
               std::vector<LogColumn> computed, bool same_rows)
      : out_(out),
        las_in_(dynamic_cast<const LasRows*>(&source)),
        n_input_(source.header().size()),
        streaming_(las_in_ && same_rows),
        spool_(spool_directory()) {
    if (las_in_) {
      const LasFile& in = las_in_->las();
      las_.file = in.file;
      las_.version = in.version;
      las_.las12 = in.las12;
      las_.wrapped = in.wrapped;
      las_.null_text = in.null_text;
      las_.null_value = in.null_value;
      las_.sections = in.sections;
      for (const LasCurve& c : in.curves) las_.curves.push_back({c.mnemonic, c.unit, c.api_code, c.description, {}});
    } else {
      from_csv(source);
    }
    choose_null();
    LasSection* c_section = nullptr;
    for (LasSection& s : las_.sections)
      if (s.kind == 'C') c_section = &s;
    const auto add = [&](const LogColumn& c) {
      if (const auto existing = las_.find_curve(c.mnemonic)) {
        if (las_in_)
          throw DataError(las_.file, las_in_->curve_line(*existing),
                          fmt::format("the input already has a curve {}, the name of a curve plumb writes: rename "
                                      "it in ~C",
                                      las_.curves[*existing].mnemonic));
        throw DataError(source.file(), source.header_line(),
                        fmt::format("column '{}' has the LAS name {} of a curve plumb writes: rename the column",
                                    source.header()[*existing], c.mnemonic));
      }
      las_.curves.push_back({c.mnemonic, c.unit, "", c.description, {}});
      c_section->lines.push_back(curve_line_text(c.mnemonic, c.unit, c.description));
      legend_.insert(legend_.end(), c.legend.begin(), c.legend.end());
    };
    for (const LogColumn& c : inserted) add(c);
    for (const LogColumn& c : computed) add(c);
    computed_ = std::move(computed);
    std::size_t flags_column = computed_.size();
    for (std::size_t k = 0; k < computed_.size(); ++k)
      if (computed_[k].flag_words) flags_column = k;
    row_text_ = LasRowText(las_in_, n_input_, null_text_, remap_null_, computed_.size(), flags_column);
  }

  ~LasLogWriter() override = default;

  /// The rows' text, for rows written past the writer (streaming only).
  const LasRowText& streamed_row_text() const {
    if (!streaming_) throw std::logic_error("LasLogWriter: rows written past it need a streaming writer");
    return row_text_;
  }
  void count_rows_written_past(std::size_t rows) {
    if (!streaming_ || !header_closed())
      throw std::logic_error("LasLogWriter: rows written past it go after the header of a streaming writer");
    rows_ += rows;
  }

 private:
  void add_other_lines() {
    LasSection* o = nullptr;
    for (LasSection& s : las_.sections)
      if (s.kind == 'O') o = &s;
    if (!o) {
      las_.sections.push_back({'O', "~Other information", 0, {}, {}});
      o = &las_.sections.back();
    }
    for (const std::string& n : legend_) o->lines.push_back(other_line(n));
    for (const std::string& n : notes_) o->lines.push_back(other_line(n));
  }

  void write_header() override {
    if (!streaming_) return;  // written whole at the end
    add_other_lines();
    write_las(out_, las_, {});  // no rows yet: the header and "~A"
  }

  void write_row(const std::vector<std::string>& fields, const LogValues& values) override {
    ++rows_;
    if (streaming_) {
      row_text_.append_inputs(buf_, fields, values.line);
      row_text_.append_computed(buf_, values.text, values.flags);
      if (buf_.size() >= (1u << 20)) flush_buffer();
      return;
    }
    // Held in the spool until the last row: the field texts as written (a
    // CSV column's as read: its kind is known at the end), then the computed.
    n_fields_ = fields.size();
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (!las_in_ && i < n_input_) {
        csv_value(i, fields[i], values.line);
        spool_.add(fields[i]);
      } else {
        const std::string_view text = row_text_.input(i, fields[i], values.line);
        if (las_in_ && i == 0) range_.add(text);
        spool_.add(text);
      }
    }
    for (std::size_t i = 0; i < computed_.size(); ++i) {
      const std::string& text = values.text[i];
      held_text_.resize(row_text_.computed_room(text.size()));
      const char* end = row_text_.put_computed(held_text_.data(), i, values.flags, LasRowText::copy_of(text));
      spool_.add(std::string_view(held_text_.data() + 1, end));  // after its blank
    }
    if (!las_in_ && index_kind_ == Index::generated) range_.add(std::to_string(rows_));
  }

  // The output's NULL: the input's when no value plumb computes can equal it
  // (it lies below -90: angles, magnitudes, FLAG, NAVG are >= 0, DIP >= -90),
  // else plumb's own, -999.25, with the input's NULL values rewritten to it.
  void choose_null() {
    if (las_.null_value && *las_.null_value < -90.0) {
      null_text_ = *las_.null_text;
      return;
    }
    remap_null_ = true;
    const bool had_null = las_.null_value.has_value();
    const std::string old_text = las_.null_text.value_or("");
    las_.null_text = std::string(own_null_text);
    las_.null_value = own_null_value;
    null_text_ = own_null_text;
    if (!las_in_) return;  // a CSV has no NULL: plumb's is its own from the start
    LasSection* w = nullptr;
    for (LasSection& sec : las_.sections)
      if (sec.kind == 'W') w = &sec;
    if (!w) return;
    bool replaced = false;
    for (LasHeaderItem& item : w->items) {
      if (!iequal(item.mnemonic, "NULL")) continue;
      item.value = std::string(own_null_text);
      w->lines[item.line_index] = fmt::format("NULL.     {} : {}", own_null_text, item.description);
      replaced = true;
    }
    if (!replaced) w->lines.push_back(fmt::format("NULL.     {} : NULL VALUE", own_null_text));
    notes_.push_back(
        had_null ? fmt::format("NULL changed from {} to {}: {} is a value the curves plumb writes can take "
                               "(an angle, a magnitude, FLAG 0); the input's NULL values are written as {}",
                               old_text, own_null_text, old_text, own_null_text)
                 : fmt::format("NULL {} added: the input declares no NULL, and the curves plumb writes need one "
                               "where a value cannot be computed",
                               own_null_text));
  }

  void flush_buffer() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }
  void write_buffered() override {
    if (streaming_) flush_buffer();
  }

  void write_end() override {
    if (streaming_) {
      if (rows_ != las_in_->input_rows())
        throw std::logic_error("LasLogWriter: a streamed output must have the input's rows");
      flush_buffer();
      out_.flush();
      return;
    }
    if (!las_in_) finish_csv_columns();
    if (!las_in_ || rows_ != las_in_->input_rows()) set_range();
    add_other_lines();
    write_las(out_, las_, {});  // the header and "~A"; the rows from the spool
    write_spooled_rows();
    out_.flush();
  }

  // The rows held in the spool, each field as its curve takes it, in curve order.
  void write_spooled_rows() {
    spool_.rewind();
    const std::size_t first_computed = las_.curves.size() - computed_.size();
    std::vector<std::string_view> by_curve(las_.curves.size());
    std::vector<std::string> row;
    std::string number, block;
    for (std::size_t r = 1; spool_.row(row, n_fields_ + computed_.size()); ++r) {
      for (std::size_t i = 0; i < n_fields_; ++i) {
        if (las_in_) {
          by_curve[i] = row[i];
        } else if (i < n_input_) {
          by_curve[csv_curve_[i]] = csv_text(i, row[i]);
        } else {
          by_curve[curve_of_field(i)] = row[i];
        }
      }
      for (std::size_t k = 0; k < computed_.size(); ++k) by_curve[first_computed + k] = row[n_fields_ + k];
      if (!las_in_ && index_kind_ == Index::generated) {
        number = std::to_string(r);
        by_curve[0] = number;
      }
      for (std::size_t c = 0; c < by_curve.size(); ++c) {
        if (c) block += ' ';
        block += by_curve[c];
      }
      block += '\n';
      if (block.size() >= (std::size_t{1} << 20)) {
        out_.write(block.data(), static_cast<std::streamsize>(block.size()));
        block.clear();
      }
    }
    out_.write(block.data(), static_cast<std::streamsize>(block.size()));
  }

  // CSV column i's value as the LAS output writes it: NULL when empty, a
  // number as read, a text column's code.
  std::string_view csv_text(std::size_t i, const std::string& text) {
    if (text.empty()) return null_text_;
    if (csv_numeric_[i]) return text;
    code_text_[i] = std::to_string(codes_[i].find(text)->second);
    return code_text_[i];
  }

  enum class Index { from_column, generated };

  // The curve that field i (of the input's, then the inserted ones) goes to.
  std::size_t curve_of_field(std::size_t i) const {
    if (las_in_) return i;
    return n_input_curves_ + (i - n_input_);  // inserted columns follow the CSV's curves
  }

  void from_csv(const RowSource& source) {
    las_.file = source.file();
    las_.version = "2.0";
    las_.null_text = "-999.25";
    las_.null_value = -999.25;
    LasSection v{'V', "~Version information", 0, {}, {}};
    v.lines = {"VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0", "WRAP.   NO  : ONE LINE PER DEPTH STEP"};
    las_.sections.push_back(v);
    const auto& header = source.header();
    csv_names_ = header;
    const auto md = std::find(header.begin(), header.end(), "md");
    const auto t = std::find(header.begin(), header.end(), "t");
    LasSection c{'C', "~Curve information", 0, {}, {}};
    csv_curve_.assign(header.size(), 0);
    std::string index_unit;
    if (md != header.end() || t != header.end()) {
      index_kind_ = Index::from_column;
      const bool depth = md != header.end();
      index_column_ = static_cast<std::size_t>((depth ? md : t) - header.begin());
      index_unit = depth ? "m" : "s";
      las_.curves.push_back({depth ? "DEPT" : "TIME", index_unit, "", "", {}});
      c.lines.push_back(curve_line_text(
          las_.curves[0].mnemonic, index_unit,
          fmt::format("{} (CSV column '{}')", depth ? "measured depth" : "time", header[index_column_])));
    } else {
      index_kind_ = Index::generated;
      las_.curves.push_back({"INDEX", "", "", "", {}});
      c.lines.push_back(curve_line_text("INDEX", "", "row number of the CSV (1, 2, ...)"));
    }
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (index_kind_ == Index::from_column && i == index_column_) {
        csv_curve_[i] = 0;
        continue;
      }
      csv_curve_[i] = las_.curves.size();
      const std::string m = las_mnemonic(header[i]);
      if (las_.find_curve(m))
        throw DataError(source.file(), source.header_line(),
                        fmt::format("column '{}' gives the LAS curve {} twice: rename one of them", header[i], m));
      las_.curves.push_back({m, "", "", "CSV column '" + header[i] + "'", {}});
      c.lines.push_back(curve_line_text(m, "", las_.curves.back().description));
    }
    n_input_curves_ = las_.curves.size();
    csv_numeric_.assign(header.size(), true);
    null_clash_.resize(header.size());
    codes_.resize(header.size());
    code_text_.resize(header.size());
    LasSection w{'W', "~Well information", 0, {}, {}};
    // STRT/STOP/STEP are set at the end (set_range); the other items of the
    // 2.0 standard's ~W stay empty: a CSV does not say them.
    for (const char* item : {"STRT", "STOP", "STEP"}) {
      w.items.push_back({item, index_unit, "", "", 0, w.lines.size()});
      w.lines.push_back("");
    }
    w.lines.push_back("NULL.        -999.25 : NULL VALUE");
    for (const char* item : {"COMP", "WELL", "FLD", "LOC", "PROV", "SRVC", "DATE", "UWI"})
      w.lines.push_back(fmt::format("{:<5}.  : ", item));
    las_.sections.push_back(w);
    las_.sections.push_back(c);
    if (const auto* csv = dynamic_cast<const csv::Reader*>(&source)) {
      LasSection o{'O', "~Other information", 0, {}, {}};
      o.lines.push_back(other_line(fmt::format("Written by plumb from the CSV file {}.", source.file())));
      for (const auto& comment : csv->leading_comments()) o.lines.push_back(other_line(comment));
      las_.sections.push_back(o);
    }
  }

  // A CSV value (spooled as read): whether its column is all numbers, the
  // first row whose value is the output's NULL, the index's range.
  void csv_value(std::size_t i, const std::string& text, std::size_t line) {
    if (!text.empty() && csv_numeric_[i] && !parse_las_number(text)) csv_numeric_[i] = false;
    if (!text.empty() && !null_clash_[i] && parse_las_number(text) == own_null_value)
      null_clash_[i] = std::pair<std::size_t, std::string>{line, text};
    if (index_kind_ == Index::from_column && i == index_column_)
      range_.add(text.empty() ? std::string_view(null_text_) : std::string_view(text));
  }

  void finish_csv_columns() {
    for (std::size_t i = 0; i < csv_numeric_.size(); ++i)
      if (csv_numeric_[i] && null_clash_[i])
        throw DataError(las_.file, null_clash_[i]->first,
                        fmt::format("column '{}': the value {} is the NULL value of the LAS output and would read "
                                    "back as no value",
                                    csv_header_name(i), null_clash_[i]->second));
    if (std::all_of(csv_numeric_.begin(), csv_numeric_.end(), [](bool numeric) { return numeric; })) return;
    // A text column (a station label): codes 1, 2, ... in order of first
    // appearance, the table in ~O (LAS 2.0 data are numbers); the spool read
    // once for them. (The index, `md` or `t`, is a number in every row: the
    // frames average it.)
    std::vector<std::vector<std::string>> order(csv_numeric_.size());
    std::vector<std::string> row;
    spool_.rewind();
    while (spool_.row(row, n_fields_ + computed_.size())) {
      for (std::size_t i = 0; i < n_input_; ++i) {
        if (csv_numeric_[i] || row[i].empty()) continue;
        if (codes_[i].try_emplace(row[i], codes_[i].size() + 1).second) order[i].push_back(row[i]);
      }
    }
    for (std::size_t i = 0; i < csv_numeric_.size(); ++i) {
      if (csv_numeric_[i]) continue;
      const std::string& mnemonic = las_.curves[csv_curve_[i]].mnemonic;
      notes_.push_back(fmt::format("{}: the text values of CSV column '{}' as codes (LAS 2.0 holds numbers):", mnemonic,
                                   csv_header_name(i)));
      for (std::size_t k = 0; k < order[i].size(); ++k)
        notes_.push_back(fmt::format("  {} {} = {}", mnemonic, k + 1, order[i][k]));
    }
  }

  const std::string& csv_header_name(std::size_t i) const { return csv_names_[i]; }

  // STRT, STOP and STEP of the output's index (STEP 0 when the steps differ).
  void set_range() {
    LasSection* w = nullptr;
    for (LasSection& s : las_.sections)
      if (s.kind == 'W') w = &s;
    if (!w || rows_ == 0) return;
    const std::pair<const char*, std::string> values[] = {
        {"STRT", range_.first()}, {"STOP", range_.last()}, {"STEP", range_.step()}};
    const char* descriptions[] = {"START INDEX", "STOP INDEX", "STEP"};
    for (std::size_t v = 0; v < 3; ++v) {
      bool found = false;
      for (LasHeaderItem& item : w->items) {
        if (!iequal(item.mnemonic, values[v].first)) continue;
        item.value = values[v].second;
        if (!las_.las12)  // LAS 1.2 items are rewritten by write_las from the item
          w->lines[item.line_index] = fmt::format("{:<5}.{} {} : {}", item.mnemonic, item.unit, item.value,
                                                  item.description.empty() ? descriptions[v] : item.description);
        found = true;
      }
      if (!found)
        w->lines.insert(w->lines.begin(), fmt::format("{:<5}.{} {} : {}", values[v].first, las_.curves[0].unit,
                                                      values[v].second, descriptions[v]));
    }
  }

  std::ostream& out_;
  const LasRows* las_in_;
  std::size_t n_input_;             ///< the input's columns
  bool streaming_;                  ///< LAS input, every row kept: the header first, then row by row
  std::string buf_;                 ///< streamed rows, written in blocks of about 1 MiB
  std::size_t n_input_curves_ = 0;  ///< CSV input: curves made from its columns (index included)
  std::size_t rows_ = 0;
  LasFile las_;
  std::string null_text_;
  bool remap_null_ = false;  ///< the input's NULL cannot serve: plumb's own (choose_null)
  LasRowText row_text_;
  std::string held_text_;  ///< a computed value's text, for a row held whole
  std::vector<LogColumn> computed_;
  std::vector<std::string> legend_;
  // CSV input
  Index index_kind_ = Index::generated;
  std::size_t index_column_ = 0;
  std::vector<std::string> csv_names_;
  std::vector<std::size_t> csv_curve_;  ///< column -> curve
  std::vector<bool> csv_numeric_;
  std::vector<std::optional<std::pair<std::size_t, std::string>>> null_clash_;  ///< first line, text equal to NULL
  std::vector<std::map<std::string, std::size_t, std::less<>>> codes_;          ///< a text column's codes
  std::vector<std::string> code_text_;                                          ///< a code's text, per column
  // rows not streamed
  RowSpool spool_;
  std::size_t n_fields_ = 0;  ///< fields of a row (the input's and the inserted ones)
  IndexRange range_;
};

// The LAS writer that `writer` is (Writer: LogWriter or const LogWriter).
template <class Writer>
auto& las_writer(Writer& writer) {
  auto* las = dynamic_cast<std::conditional_t<std::is_const_v<Writer>, const LasLogWriter, LasLogWriter>*>(&writer);
  if (!las) throw std::logic_error("rows written past a log writer need a LAS writer");
  return *las;
}

}  // namespace

std::string_view LasRowText::input(std::size_t i, std::string_view field, std::size_t line) const {
  if (field.empty()) return null_text_;
  if (!remap_null_ || !in_ || i >= n_input_) return field;
  if (in_->is_null_text(field)) return null_text_;
  if (parse_las_number(field) == own_null_value)
    throw DataError(in_->file(), line,
                    fmt::format("curve {}: the value {} would read back as the NULL value {} that the output must "
                                "declare ({}): give the file a NULL below -90 (e.g. NULL. -9999)",
                                in_->header()[i], field, own_null_text,
                                in_->las().null_text ? "the input's NULL " + *in_->las().null_text +
                                                           " is a value plumb's curves can take"
                                                     : std::string("the input declares none")));
  return field;
}

const LasRowText& streamed_las_row_text(const LogWriter& writer) { return las_writer(writer).streamed_row_text(); }

void count_streamed_las_rows(LogWriter& writer, std::size_t rows) { las_writer(writer).count_rows_written_past(rows); }

std::unique_ptr<LogWriter> make_log_writer(LogFormat format, std::ostream& out, const RowSource& source,
                                           std::vector<LogColumn> inserted, std::vector<LogColumn> computed,
                                           bool same_rows) {
  if (format == LogFormat::csv)
    return std::make_unique<CsvLogWriter>(out, source, std::move(inserted), std::move(computed));
  return std::make_unique<LasLogWriter>(out, source, std::move(inserted), std::move(computed), same_rows);
}

}  // namespace plumb
