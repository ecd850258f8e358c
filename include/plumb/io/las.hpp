// plumb/io/las.hpp - well logs in CWLS LAS 1.2 / 2.0: a reader that keeps the
// original text of every header line and every data value, and a writer that
// writes the input back (LAS 2.0, one line per depth step) with computed
// curves appended. The format as plumb reads and writes it: docs/las.md.
#pragma once

#include <cstddef>
#include <cstring>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace plumb {

/// One "MNEM.UNIT VALUE : DESCRIPTION" line of a header section. The fields
/// are trimmed; in a LAS 1.2 ~W section (other than STRT, STOP, STEP, NULL)
/// the file holds the description before the colon and the value after it:
/// value and description are given here in their meaning, not their place.
struct LasHeaderItem {
  std::string mnemonic;
  std::string unit;
  std::string value;  ///< in ~C: the API code
  std::string description;
  std::size_t line = 0;        ///< 1-based line in the file
  std::size_t line_index = 0;  ///< index into LasSection::lines
};

/// A header section as it stands in the file: its '~' line, every following
/// line (comments and blank lines included) as text, and the parsed items.
/// ~O holds free text: no items.
struct LasSection {
  char kind = 0;                   ///< 'V', 'W', 'C', 'P' or 'O'
  std::string title;               ///< the '~' line as written
  std::size_t line = 0;            ///< its 1-based line
  std::vector<std::string> lines;  ///< the lines after it, as written
  std::vector<LasHeaderItem> items;
};

namespace detail {
/// An allocator whose resize() leaves new chars uninitialized (LasText writes
/// them right after), so a buffer of tens of megabytes is not zeroed first.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
}  // namespace detail

/// A curve's values as written in ~A, one per depth step: value i is
/// operator[](i). (The texts are held end to end in one buffer: a curve of a
/// million values is a few allocations, not a million.)
class LasText {
 public:
  LasText() = default;
  LasText(const LasText& other)
      : chars_(other.chars_.begin(), other.chars_.begin() + other.used()), ends_(other.ends_) {}
  LasText(LasText&&) noexcept = default;
  LasText& operator=(const LasText& other) {
    if (this != &other) {
      chars_.assign(other.chars_.begin(), other.chars_.begin() + other.used());
      ends_ = other.ends_;
    }
    return *this;
  }
  LasText& operator=(LasText&&) noexcept = default;
  ~LasText() = default;

  std::size_t size() const noexcept { return ends_.size(); }
  bool empty() const noexcept { return ends_.empty(); }
  std::string_view operator[](std::size_t i) const noexcept {
    const std::size_t begin = i == 0 ? 0 : ends_[i - 1];
    return std::string_view(chars_.data() + begin, ends_[i] - begin);
  }
  std::string_view front() const noexcept { return (*this)[0]; }
  std::string_view back() const noexcept { return (*this)[size() - 1]; }
  void push_back(std::string_view value) {
    const std::size_t begin = used();
    if (chars_.size() - begin < value.size()) grow(value.size());
    copy_chars(chars_.data() + begin, value.data(), value.size());
    ends_.push_back(begin + value.size());
  }
  /// Room for `values` values of `chars` characters in all (large buffers
  /// are advised to the system for huge pages, where it has them).
  void reserve(std::size_t values, std::size_t chars);
  std::vector<std::string> strings() const;  ///< a copy, value by value
  friend bool operator==(const LasText& a, const LasText& b) noexcept {
    return a.ends_ == b.ends_ &&
           std::string_view(a.chars_.data(), a.used()) == std::string_view(b.chars_.data(), b.used());
  }

 private:
  std::size_t used() const noexcept { return ends_.empty() ? 0 : ends_.back(); }
  void grow(std::size_t more);
  // A value of a log is a few characters: two overlapping fixed-size copies
  // in place of a call to memcpy.
  static void copy_chars(char* to, const char* from, std::size_t n) noexcept {
    if (n >= 8 && n <= 16) {
      std::memcpy(to, from, 8);
      std::memcpy(to + n - 8, from + n - 8, 8);
    } else if (n >= 4 && n < 8) {
      std::memcpy(to, from, 4);
      std::memcpy(to + n - 4, from + n - 4, 4);
    } else if (n < 4) {
      for (std::size_t k = 0; k < n; ++k) to[k] = from[k];
    } else {
      std::memcpy(to, from, n);
    }
  }
  std::vector<char, detail::UninitializedAllocator<char>> chars_;  ///< the values end to end to used(), then room
  std::vector<std::size_t> ends_;
};

/// A curve of the file: its ~C entry and one text value per depth step, as
/// written in ~A (NULL values included, as written).
struct LasCurve {
  std::string mnemonic;
  std::string unit;
  std::string api_code;
  std::string description;
  LasText text;
};

/// A curve to append: absent values (std::nullopt) are written as the file's
/// NULL value.
struct LasAppendedCurve {
  std::string mnemonic;
  std::string unit;
  std::string description;
  std::vector<std::optional<double>> values;
};

struct LasFile {
  std::string file;                      ///< the name errors name
  std::string version;                   ///< VERS as written ("1.2", "2.0", ...)
  bool las12 = false;                    ///< VERS 1.x: ~W value/description swapped
  bool wrapped = false;                  ///< WRAP YES
  std::optional<std::string> null_text;  ///< NULL of ~W as written
  std::optional<double> null_value;      ///< its number
  std::vector<LasSection> sections;      ///< ~V ~W ~C ~P ~O in file order
  std::vector<LasCurve> curves;          ///< curves[0] is the index (depth or time)
  std::vector<std::size_t> row_lines;    ///< 1-based line where each depth step starts
  std::string data_title;                ///< the ~A line as written
  /// Disagreements that do not stop the reading (STRT/STOP/STEP against the
  /// index values), each "FILE:LINE: message", for the caller to print.
  std::vector<std::string> warnings;

  std::size_t rows() const noexcept { return row_lines.size(); }
  /// The curve whose mnemonic is `mnemonic` (ASCII case-insensitive).
  std::optional<std::size_t> find_curve(std::string_view mnemonic) const;
  /// The section of that kind, or nullptr.
  const LasSection* section(char kind) const;
  /// The ~W item of that mnemonic (case-insensitive), or nullptr.
  const LasHeaderItem* well_item(std::string_view mnemonic) const;
  /// Curve `index`'s values as numbers: std::nullopt where the value is the
  /// NULL value. A value that is not a number throws DataError naming its
  /// line and curve.
  std::vector<std::optional<double>> numbers(std::size_t index) const;
};

/// A LAS value as a number, as the reader reads every value: a decimal with
/// an optional sign ('+' too) and exponent, finite; nullopt for anything else.
std::optional<double> parse_las_number(std::string_view text);

/// Reads a LAS 1.2 or 2.0 file depth step by depth step, holding only the
/// header, a block of the input (about 1 MiB) and the current depth step:
/// its memory does not grow with the file's length. The constructor reads
/// and checks everything before the ~A data; next() then gives the depth
/// steps in order. The input: UTF-8 with or without BOM, bytes invalid in
/// UTF-8 taken as CP1252 (decoded block by block), UTF-16 with BOM (decoded
/// whole at construction); CR, LF or CRLF line ends. Bad data throws
/// DataError(file, line, ...) where it is met; LAS 3.0 is refused.
class LasReader {
 public:
  /// Reads the header from the current position of `in` (which must outlive
  /// the reader); `file` is the name errors give.
  LasReader(std::istream& in, std::string file);
  LasReader(LasReader&&) noexcept;
  LasReader& operator=(LasReader&&) noexcept;
  ~LasReader();

  /// Sections, version, NULL, WRAP, the curves (their texts empty),
  /// data_title; no rows (row_lines empty) and no warnings (warnings()).
  const LasFile& header() const noexcept;
  /// The next depth step: `values` its value texts, curve by curve, as
  /// written (valid until the next call), `line` the 1-based line where it
  /// starts. False at the end of the data. DataError on a bad depth step (a
  /// wrong value count, a wrapped step that does not add up or is cut off, an
  /// index value that is not a number or is NULL, a section after ~A).
  bool next(std::vector<std::string_view>& values, std::size_t& line);
  /// The depth steps read so far (all of them once next() returned false).
  std::size_t rows() const noexcept;
  /// STRT/STOP/STEP against the index values, each "FILE:LINE: message":
  /// complete once next() has returned false.
  const std::vector<std::string>& warnings() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads a whole LAS 1.2 or 2.0 file: a LasReader's header and every depth
/// step it gives, the values kept as text (LasCurve::text), the warnings at
/// the end.
LasFile read_las(std::istream& in, const std::string& file);

/// Writes `las` as LAS 2.0, WRAP NO, in UTF-8: its ~V ~W ~C ~P ~O lines as
/// read (VERS and WRAP lines rewritten to 2.0 / NO, a LAS 1.2 ~W rewritten in
/// the 2.0 order, a NULL item added when the input has none), then every
/// input curve's values as read and the appended curves' values. Throws
/// ParameterError("appended", ...) when an appended curve has the wrong
/// number of values or a mnemonic or unit LAS cannot hold. A failed write is
/// left in `out`'s state for the caller, who knows the output's name (`las`
/// names the file read; plumb's outputs report a failure with the output's
/// name and the system's reason, src/io/output_file.hpp).
void write_las(std::ostream& out, const LasFile& las, const std::vector<LasAppendedCurve>& appended);

}  // namespace plumb
