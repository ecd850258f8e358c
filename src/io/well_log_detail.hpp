// src/io/well_log_detail.hpp - the private part of the log writers
// (plumb/io/well_log.hpp): the text of a LAS output row, one place for the
// LAS writer (LasLogWriter) and for the LAS block path (src/io/las_blocks.hpp),
// which writes the rows of a streaming LAS writer past it.
//
// A LAS output row is its input values (the input's NULL values written as
// the output's NULL where it changed, and a value that would read back as the
// new NULL refused), then its computed values (an undefined one as the NULL,
// the flags column as its number), separated by single blanks.
#pragma once

#include <array>
#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include <plumb/io/well_log.hpp>

namespace plumb {

/// plumb's own NULL, where the input's cannot serve (it lies at -90 or
/// above, where the values plumb computes lie, or the input has none).
inline constexpr std::string_view own_null_text = "-999.25";
inline constexpr double own_null_value = -999.25;

/// The values of a LAS output row as text.
class LasRowText {
 public:
  /// Room for the text of a flags value (an unsigned number).
  using FlagsText = std::array<char, 16>;

  LasRowText() = default;
  /// `in`: the LAS input (nullptr for a CSV input), whose curves are the
  /// first `n_input` fields of a row; `null_text`: the output's NULL;
  /// `remap_null`: the output's NULL is not the input's (then an input NULL
  /// is written as `null_text`, and an input value equal to own_null_value is
  /// refused); `flags_column`: the computed column that holds the flags
  /// (n_computed or more: none).
  LasRowText(const LasRows* in, std::size_t n_input, std::string null_text, bool remap_null, std::size_t n_computed,
             std::size_t flags_column)
      : in_(in),
        n_input_(n_input),
        null_text_(std::move(null_text)),
        remap_null_(remap_null),
        n_computed_(n_computed),
        flags_column_(flags_column) {}

  const std::string& null_text() const noexcept { return null_text_; }
  /// The computed columns of a row.
  std::size_t columns() const noexcept { return n_computed_; }

  /// Field i of a row as written: the NULL for an empty field; with
  /// remap_null an input curve's NULL value as the output's NULL, and a
  /// DataError at `line` for an input value that would read back as it.
  std::string_view input(std::size_t i, std::string_view field, std::size_t line) const;
  /// Computed column k as written: the flags column's `flags` as a number
  /// (its text in `room`), another column's `text`, or the NULL when empty.
  std::string_view computed(std::size_t k, std::string_view text, unsigned flags, FlagsText& room) const {
    if (k == flags_column_) {
      const auto end = std::to_chars(room.data(), room.data() + room.size(), flags).ptr;
      return {room.data(), static_cast<std::size_t>(end - room.data())};
    }
    return text.empty() ? std::string_view(null_text_) : text;
  }

  /// Appends the fields of a row, each as input() writes it, separated by
  /// single blanks. `Out` has append(std::string_view).
  template <class Out, class Fields>
  void append_inputs(Out& out, const Fields& fields, std::size_t line) const {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) out.append(" ");
      out.append(input(i, fields[i], line));
    }
  }
  /// The same for the values of a LAS depth step (none empty) that stand in
  /// `joined` separated by single blanks: copied at once when the output
  /// rewrites no input value.
  template <class Out>
  void append_step(Out& out, std::string_view joined, std::size_t line) const {
    if (!remap_null_) {
      out.append(joined);
      return;
    }
    for (std::size_t i = 0, start = 0;; ++i) {
      const std::size_t blank = joined.find(' ', start);
      if (i) out.append(" ");
      out.append(input(i, joined.substr(start, blank - start), line));
      if (blank == std::string_view::npos) return;
      start = blank + 1;
    }
  }
  /// Appends a blank and computed column k's text (computed()) for each of
  /// the row's computed columns, `texts[k]` their texts, then the row's end.
  template <class Out, class Texts>
  void append_computed(Out& out, const Texts& texts, unsigned flags) const {
    FlagsText room;
    for (std::size_t k = 0; k < n_computed_; ++k) {
      out.append(" ");
      out.append(computed(k, texts[k], flags, room));
    }
    out.append("\n");
  }

 private:
  const LasRows* in_ = nullptr;
  std::size_t n_input_ = 0;
  std::string null_text_;
  bool remap_null_ = false;
  std::size_t n_computed_ = 0;
  std::size_t flags_column_ = 0;
};

/// The row text of `writer`, a LAS writer that streams its rows (a LAS
/// output of make_log_writer for a LasRows, with same_rows);
/// std::logic_error for any other writer.
const LasRowText& streamed_las_row_text(const LogWriter& writer);
/// Counts `rows` rows that were written to the output past `writer` (a
/// streaming LAS writer, as above), after its header: its finish() then
/// holds them, with the rows it wrote itself, to the input's depth steps.
void count_streamed_las_rows(LogWriter& writer, std::size_t rows);

}  // namespace plumb
