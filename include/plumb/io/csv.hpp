// plumb/io/csv.hpp - samples CSV reading and writing (docs/formats.md).
//
// Reading: the first non-comment, non-blank line is the header; lines whose
// first non-blank character is '#' are comments; CRLF and LF both end a line;
// fields may be quoted as in RFC 4180 (a quoted field may not span lines).
// Every data row must have as many fields as the header. Numbers are parsed
// exactly with std::from_chars (round-to-nearest of the decimal text); NaN,
// infinities and trailing junk are refused, naming file, line, column, value.
//
// Writing: write_row() writes a row of ready fields; RowWriter assembles rows
// field by field (numbers as format_number() writes them) without a string
// per field, for outputs of millions of rows. Both quote as quote() does.
// (Files are opened by src/io/input_file.hpp and written whole or not at all
// by src/io/output_file.hpp.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/io/row_source.hpp>

namespace plumb::csv {

/// Parses one line into fields (RFC 4180 quoting, surrounding blanks of
/// unquoted fields trimmed). nullopt when a quote is left open.
std::optional<std::vector<std::string>> split_line(std::string_view line);

/// True for a line the reader skips: blank, or a '#' comment.
bool is_comment_or_blank_line(std::string_view line);

/// split_line into `fields`, reusing its strings; false when a quote is left
/// open or text follows a closing quote.
bool split_fields(std::string_view line, std::vector<std::string>& fields);

/// Strict decimal number: optional sign, digits, optional exponent; finite.
/// nullopt for anything else (empty, text, "nan", "inf", trailing junk).
std::optional<double> parse_number(std::string_view text);

/// Streaming reader of a samples CSV. Throws plumb::DataError.
class Reader final : public RowSource {
 public:
  /// `file` names the source in messages ("-" for standard input). Reads up
  /// to and including the header; an empty input is an error.
  Reader(std::istream& in, std::string file);

  const std::string& file() const noexcept override { return file_; }
  const std::vector<std::string>& header() const noexcept override { return header_; }
  /// Comment lines that stood before the header, without their '#'.
  const std::vector<std::string>& leading_comments() const noexcept { return comments_; }
  std::size_t header_line() const noexcept override { return header_line_; }

  /// Index of a column, if present (exact, case-sensitive name).
  std::optional<std::size_t> find(std::string_view name) const override;

  /// Next data row; false at the end of input. A row with a different number
  /// of fields than the header, or an open quote, is a DataError.
  bool next(Row& row) override;
  /// Number of data rows returned so far.
  std::size_t rows_read() const noexcept { return rows_; }

  /// The value in column `col` of `row` as a finite number, or DataError
  /// naming file, line, column and the offending text.
  double number(const Row& row, std::size_t col) const override;
  /// `t` and `md`, when present.
  std::vector<std::size_t> mean_columns() const override;
  /// As number(), for a column that must hold an integer.
  long long integer(const Row& row, std::size_t col) const;
  /// The DataError of a data line whose quotes do not close.
  [[noreturn]] void fail_quotes(std::size_t line) const;
  /// The DataError of a data line with `count` fields (not the header's
  /// number); `extra`: the first field beyond the header's.
  [[noreturn]] void fail_field_count(std::size_t line, std::size_t count, std::string_view extra) const;

 private:
  bool read_line(std::string& line);
  std::istream& in_;
  std::string file_;
  std::vector<std::string> header_;
  std::vector<std::string> comments_;
  std::size_t line_no_ = 0;
  std::size_t header_line_ = 0;
  std::size_t rows_ = 0;
  std::string line_;  ///< next()'s line buffer, reused from row to row
};

/// Quotes a field for output when it contains a comma, quote, or line break,
/// has leading or trailing blanks, or begins with '#' (a row's first field
/// would make it a comment).
std::string quote(std::string_view field);

/// Appends `field` as quote() writes it.
void append_field(std::string& out, std::string_view field);

/// Writes fields joined by commas and ended by '\n'.
void write_row(std::ostream& out, const std::vector<std::string>& fields);

/// Shortest text that reads back as exactly the same double.
std::string format_number(double value);

/// The most decimals append_fixed takes: 1e-12 deg is near a double's own
/// resolution at 360 deg (5.7e-14).
inline constexpr int max_fixed_decimals = 12;

/// The most characters write_fixed writes: a sign, the 309 digits of the
/// largest double, the point and max_fixed_decimals decimals.
inline constexpr std::size_t max_fixed_chars = 1 + 309 + 1 + max_fixed_decimals;
/// The most characters write_significant writes ("-1.2345678901234567e-308").
inline constexpr std::size_t max_significant_chars = 32;

/// Writes `value` in fixed notation with exactly `decimals` digits after
/// the point (0 <= decimals <= max_fixed_decimals; 0: no point) at `p`,
/// which has room for max_fixed_chars; returns the end of the text.
/// Correctly rounded: the text of fmt's "{:.Nf}" (and printf's "%.Nf"; an
/// exact half to even), except that "-0" is never written: a value that
/// rounds to zero is "0.000...". With `wrap` > 0, a value that rounds to
/// `wrap` is written as 0 (an angle in [0, 360) that would read
/// 360.000000). Not finite: nothing is written.
char* write_fixed(char* p, double value, int decimals, double wrap = 0);
/// Appends write_fixed's text.
void append_fixed(std::string& out, double value, int decimals, double wrap = 0);

/// Writes `value` with `digits` significant digits (1..17) at `p`, which has
/// room for max_significant_chars; returns the end of the text: the text of
/// fmt's "{:.Ng}" (printf's "%.Ng": trailing zeros dropped, the exponent form
/// below 1e-4 and from 10^digits). Not finite: nothing is written.
char* write_significant(char* p, double value, int digits);
/// Appends write_significant's text.
void append_significant(std::string& out, double value, int digits);

/// Rows written field by field into a buffer that goes to `out` in blocks of
/// about 1 MiB and at flush(). A field is text (quoted as quote() does), a
/// number (the text of format_number()) or an integer; fields of a row are
/// joined by commas, end_row() ends it with '\n'. The bytes are those of
/// write_row() with the same fields.
class RowWriter {
 public:
  explicit RowWriter(std::ostream& out) : out_(out) {}
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;
  /// Does not flush: call flush() (an I/O error then shows on the stream).
  ~RowWriter() = default;

  void text(std::string_view field);
  void number(double value);
  void integer(long long value);
  /// Ends the row.
  void end_row();
  /// A whole line as given (a header already joined), then '\n'.
  void line(std::string_view text);
  /// A comment line "# text", `text` as one_line() writes it
  /// (src/core/text_escape.hpp).
  void comment(std::string_view text);
  /// Writes the buffer to the stream.
  void flush();

 private:
  void separate();
  std::ostream& out_;
  std::string buf_;
  bool row_started_ = false;
};

}  // namespace plumb::csv
