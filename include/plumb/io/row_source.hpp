// plumb/io/row_source.hpp - the rows of a log as text fields under named
// columns, whatever file they come from: a samples CSV (csv::Reader) or a
// LAS well log (LasRows, plumb/io/well_log.hpp). FrameReader reads frames from
// either through this interface.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plumb {

namespace csv {
/// One data row: its fields (unquoted) and its 1-based line number.
struct Row {
  std::vector<std::string> fields;
  std::size_t line = 0;
};
}  // namespace csv

class RowSource {
 public:
  virtual ~RowSource() = default;

  /// The name errors give ("-" for standard input).
  virtual const std::string& file() const noexcept = 0;
  /// Column names, in field order.
  virtual const std::vector<std::string>& header() const noexcept = 0;
  /// The line that names the columns (a CSV's header, a LAS file's ~C).
  virtual std::size_t header_line() const noexcept = 0;
  /// Index of a column, if present (CSV: exact name; LAS: mnemonic, ASCII
  /// case-insensitive).
  virtual std::optional<std::size_t> find(std::string_view name) const = 0;
  /// Index of a column that must be present; DataError at the header line.
  std::size_t require(std::string_view name) const;

  /// Next data row; false at the end of input. DataError on a bad row.
  virtual bool next(csv::Row& row) = 0;
  /// The value in column `col` of `row` as a finite number, or DataError
  /// naming file, line, column and the offending text.
  virtual double number(const csv::Row& row, std::size_t col) const = 0;
  /// True when the value is the file's "no value" mark (a LAS file's NULL);
  /// a CSV has none: an empty triad value there is an error.
  virtual bool is_null(const csv::Row& row, std::size_t col) const;
  /// The factor that brings column `col` into the unit of its triad's first
  /// channel (LAS curves of one triad in different units); 1 by default.
  virtual double unit_factor(std::size_t col) const;
  /// Columns averaged arithmetically within a frame besides the triads (a
  /// CSV's `t` and `md`; a LAS file's index curve).
  virtual std::vector<std::size_t> mean_columns() const = 0;

  /// A DataError located at `line` of this file.
  [[noreturn]] void fail(std::size_t line, const std::string& message) const;
};

}  // namespace plumb
