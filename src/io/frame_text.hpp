// src/io/frame_text.hpp - the text of a frame's computed values, as `plumb
// angles` and `plumb correct` write them (CSV and LAS alike; docs/formats.md,
// "Output precision"):
//  * angles in degrees, fixed, with `digits` decimals (10^-digits deg; 6 by
//    default): csv::append_fixed; toolface and azimuth in [0, 360), a value
//    that would round to 360 is written 0;
//  * |G| and |B| with 9 significant digits (far below any sensor's
//    resolution; their units are the triads');
//  * an undefined value (NaN in an AnglesBlock) as an empty field;
//  * the flags as words joined by '|' (FlagWords).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <plumb/core/correction.hpp>
#include <plumb/core/frame_block.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/log_columns.hpp>

namespace plumb {

/// The default resolution of the angles written: 1e-6 deg.
inline constexpr int default_angle_digits = 6;
/// Significant digits of |G| and |B|.
inline constexpr int magnitude_digits = 9;

/// The words of every flag set (correction_flag_words), made once; `none`
/// for a set without bits ("ok" for angles, "none" for correct).
class FlagWords {
 public:
  explicit FlagWords(std::string none) {
    for (unsigned f = 0; f < words_.size(); ++f) words_[f] = f ? correction_flag_words(f) : none;
  }
  std::string_view operator()(unsigned flags) const {
    return flags < words_.size() ? std::string_view(words_[flags]) : std::string_view();
  }
  /// The longest text operator() returns.
  std::size_t max_length() const noexcept {
    std::size_t n = 0;
    for (const auto& w : words_) n = std::max(n, w.size());
    return n;
  }

 private:
  // 2048 strings (64 KiB) on the heap: a FlagWords is a local of the
  // commands, and plumb runs in a 100 KiB stack (docs/cli.md).
  std::vector<std::string> words_ =
      std::vector<std::string>(std::size_t{1} << std::tuple_size_v<decltype(correction_flags)>);
};

/// What a frame's computed columns are.
struct FrameTextFormat {
  int digits = default_angle_digits;  ///< decimals of the angles, 0 .. csv::max_fixed_decimals
  ColumnSelection columns;            ///< the run's columns (plumb/io/log_columns.hpp)

  /// Whether the kernel's text holds output_columns[k]: a column of the
  /// selection whose value the kernel computes (not the averaged frame's
  /// count, which follows the input's columns, nor a smoothed column, whose
  /// value the moving mean gives later).
  constexpr bool holds(const OutputColumn& c) const noexcept {
    if (c.kind == ColumnKind::count || c.smooths) return false;
    return columns.has(c.when);
  }
};

/// An angle (deg, NaN: undefined) as frame_text writes it; `wrap` 360 for
/// angles in [0, 360), else 0.
inline void append_angle(std::string& out, double deg, int digits, double wrap) {
  if (!std::isnan(deg)) csv::append_fixed(out, deg, digits, wrap);
}

namespace detail {
template <std::size_t K, class Angle, class Magnitude, class Word>
void frame_column(const AnglesBlock& b, std::size_t i, const FrameTextFormat& f, const FlagWords& words, Angle& angle,
                  Magnitude& magnitude, Word& word) {
  constexpr const OutputColumn& c = output_columns[K];
  if constexpr (c.kind == ColumnKind::count || c.smooths != nullptr) {
    return;  // not the kernel's (FrameTextFormat::holds)
  } else {
    if (!f.holds(c)) return;
    if constexpr (c.kind == ColumnKind::flags)
      word(words(b.flags[i]));
    else if constexpr (c.kind == ColumnKind::magnitude)
      magnitude((b.*c.value)[i]);
    else
      angle((b.*c.value)[i], c.kind == ColumnKind::circular_angle ? 360.0 : 0.0);
  }
}
}  // namespace detail

/// Calls angle(deg, wrap), magnitude(value) and word(text) for the
/// computed columns of frame i of `b` that `f` holds, in output_columns'
/// order (plumb/io/log_columns.hpp). A value is NaN when undefined; `wrap` is
/// 360 for angles in [0, 360), else 0. The table is walked at compile time:
/// no loop, no branch on a column's kind per frame.
template <class Angle, class Magnitude, class Word>
void for_each_frame_column(const AnglesBlock& b, std::size_t i, const FrameTextFormat& f, const FlagWords& words,
                           Angle&& angle, Magnitude&& magnitude, Word&& word) {
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    (detail::frame_column<K>(b, i, f, words, angle, magnitude, word), ...);
  }
  (std::make_index_sequence<output_columns.size()>{});
}

/// The number of computed columns the kernel's text of a frame holds.
constexpr std::size_t frame_column_count(const FrameTextFormat& f) noexcept {
  std::size_t n = 0;
  for (const OutputColumn& c : output_columns) n += f.holds(c) ? 1 : 0;
  return n;
}

/// Writes the computed columns of frame i of `b` through `sink`, in the
/// columns' order (for_each_frame_column). sink.field() returns the string
/// each column's text is appended to (a CSV row after its comma, or a new
/// string of its own).
template <class Sink>
void write_frame_text(const AnglesBlock& b, std::size_t i, const FrameTextFormat& f, const FlagWords& words,
                      Sink& sink) {
  for_each_frame_column(
      b, i, f, words, [&](double deg, double wrap) { append_angle(sink.field(), deg, f.digits, wrap); },
      [&](double v) {
        std::string& out = sink.field();
        if (!std::isnan(v)) csv::append_significant(out, v, magnitude_digits);
      },
      [&](std::string_view w) { sink.field() += w; });
}

/// The most characters a column's text takes (write_frame_text's), the
/// flags' words aside.
inline constexpr std::size_t frame_value_room = std::max(csv::max_fixed_chars, csv::max_significant_chars);

/// Calls column(put) for the computed columns of frame i of `b`, in the
/// columns' order (for_each_frame_column), where put(p) writes the column's
/// text as write_frame_text writes it at p (which has room for
/// frame_value_room, or the flags' words) and returns its end (p itself
/// for an undefined value). The block paths' form: no string per field.
template <class Column>
void for_each_frame_text(const AnglesBlock& b, std::size_t i, const FrameTextFormat& f, const FlagWords& words,
                         Column&& column) {
  for_each_frame_column(
      b, i, f, words,
      [&](double deg, double wrap) {
        column([&](char* p) { return std::isnan(deg) ? p : csv::write_fixed(p, deg, f.digits, wrap); });
      },
      [&](double v) {
        column([&](char* p) { return std::isnan(v) ? p : csv::write_significant(p, v, magnitude_digits); });
      },
      [&](std::string_view w) {
        column([&](char* p) {
          std::memcpy(p, w.data(), w.size());
          return p + w.size();
        });
      });
}

/// The most characters write_frame_csv writes for a frame.
inline std::size_t frame_csv_room(const FlagWords& words) {
  return output_columns.size() * (1 + csv::max_fixed_chars) + 1 + words.max_length();
}

/// The computed columns of frame i of `b` as write_frame_text writes them,
/// each after a comma, at `p`, which has room for frame_csv_room(words);
/// returns the end of the text. The CSV block path's form.
inline char* write_frame_csv(char* p, const AnglesBlock& b, std::size_t i, const FrameTextFormat& f,
                             const FlagWords& words) {
  for_each_frame_text(b, i, f, words, [&](auto&& put) {
    *p++ = ',';
    p = put(p);
  });
  return p;
}

}  // namespace plumb
