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

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstring>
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
  /// The most characters of a flags value (an unsigned number).
  static constexpr std::size_t flags_chars = 10;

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
  /// Writes a blank and computed column k at p: the flags column's `flags`
  /// as a number; another column's text, written by put_text(p), which
  /// returns its end, or the NULL where it writes nothing (an undefined
  /// value). Returns the end. p has room for computed_room(n), n the most
  /// put_text writes.
  template <class PutText>
  char* put_computed(char* p, std::size_t k, unsigned flags, PutText&& put_text) const {
    *p++ = ' ';
    if (k == flags_column_) return std::to_chars(p, p + flags_chars, flags).ptr;
    char* end = put_text(p);
    if (end != p) return end;
    std::memcpy(p, null_text_.data(), null_text_.size());
    return p + null_text_.size();
  }
  /// The most characters put_computed writes for one column (its blank
  /// included) when put_text writes at most `text_chars`.
  std::size_t computed_room(std::size_t text_chars) const noexcept {
    return 1 + std::max({text_chars, null_text_.size(), flags_chars});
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
  /// put_computed's put_text for a text already made.
  static auto copy_of(std::string_view text) {
    return [text](char* p) {
      std::memcpy(p, text.data(), text.size());
      return p + text.size();
    };
  }
  /// Appends each computed column (put_computed) of a row whose computed
  /// texts are `texts` (texts[k] converts to std::string_view), then the
  /// row's end.
  template <class Texts>
  void append_computed(std::string& out, const Texts& texts, unsigned flags) const {
    std::size_t most = 0;
    for (std::size_t k = 0; k < n_computed_; ++k) most = std::max(most, std::string_view(texts[k]).size());
    const std::size_t old = out.size();
    out.resize(old + n_computed_ * computed_room(most) + 1);
    char* p = out.data() + old;
    for (std::size_t k = 0; k < n_computed_; ++k) p = put_computed(p, k, flags, copy_of(texts[k]));
    *p++ = '\n';
    out.resize(static_cast<std::size_t>(p - out.data()));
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
