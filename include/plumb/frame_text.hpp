// plumb/frame_text.hpp - the text of a frame's computed values, as `plumb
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

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <tuple>

#include "plumb/correction.hpp"
#include "plumb/csv.hpp"
#include "plumb/frame_block.hpp"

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

 private:
  std::array<std::string, (1u << std::tuple_size_v<decltype(correction_flags)>)> words_;
};

/// What a frame's computed columns are.
struct FrameTextFormat {
  int digits = default_angle_digits;  ///< decimals of the angles, 0 .. csv::max_fixed_decimals
  bool corrected = false;             ///< tf_corr_deg, azi_corr_deg after the station columns
  bool with_sd = false;               ///< tf_corr_sd_deg after the flags (method model)
};

/// An angle (deg, NaN: undefined) as frame_text writes it; `wrap` 360 for
/// angles in [0, 360), else 0.
inline void append_angle(std::string& out, double deg, int digits, double wrap) {
  if (!std::isnan(deg)) csv::append_fixed(out, deg, digits, wrap);
}

/// Writes the computed columns of frame i of `b` through `sink`, in the
/// columns' order: inc_deg, tf_deg, azi_deg, gtotal, btotal, dip_deg, then
/// (corrected) tf_corr_deg, azi_corr_deg, then the flags' words, then
/// (with_sd) tf_corr_sd_deg. sink.field() returns the string each column's
/// text is appended to (a CSV row after its comma, or a new string of its
/// own).
template <class Sink>
void write_frame_text(const AnglesBlock& b, std::size_t i, const FrameTextFormat& f, const FlagWords& words,
                      Sink& sink) {
  const auto angle = [&](const std::vector<double>& v, double wrap) {
    append_angle(sink.field(), v[i], f.digits, wrap);
  };
  const auto magnitude = [&](const std::vector<double>& v) {
    std::string& out = sink.field();
    if (!std::isnan(v[i])) csv::append_significant(out, v[i], magnitude_digits);
  };
  angle(b.inc_deg, 0);
  angle(b.tf_deg, 360);
  angle(b.azi_deg, 360);
  magnitude(b.g_total);
  magnitude(b.b_total);
  angle(b.dip_deg, 0);
  if (f.corrected) {
    angle(b.tf_corr_deg, 360);
    angle(b.azi_corr_deg, 360);
  }
  sink.field() += words(b.flags[i]);
  if (f.with_sd) angle(b.tf_corr_sd_deg, 0);
}

}  // namespace plumb
