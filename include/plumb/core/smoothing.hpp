// plumb/core/smoothing.hpp - moving circular mean of angle curves over frames.
//
// The paper ("Problem statement") advises "filtering the corrected curves phi
// and alpha over a sufficiently large number of points" while logging. This is
// that filter: a centred window of M frames (M odd, M/2 on each side), the
// circular mean atan2(mean sin, mean cos) of the values in it (circular.hpp),
// so that 359 and 1 deg average to 0. The window never crosses a segment
// boundary: a change of station, an absent value (the row itself stays
// absent) or the end of the input. Near a boundary the window is truncated to
// the frames of the segment that lie within M/2 of the centre, so a step at a
// station change stays a step.
//
// Streaming with bounded memory: frames are pushed in order and their
// smoothed values come out in the same order, M/2 frames later (at most M
// frames are held).
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <span>
#include <vector>

namespace plumb {

class MovingCircularMean {
 public:
  /// `window` M: odd, >= 1 (ParameterError "smooth" otherwise); `channels`:
  /// the number of angle curves smoothed side by side (>= 1), each with its
  /// own absent values.
  MovingCircularMean(std::size_t window, std::size_t channels);

  std::size_t window() const noexcept { return window_; }
  std::size_t channels() const noexcept { return channels_; }

  /// Adds the next frame: one angle per channel, rad (nullopt: absent);
  /// `new_segment` true when this frame begins a new segment (a change of
  /// station) - the first frame always does.
  void push(std::span<const std::optional<double>> angles_rad, bool new_segment);
  /// End of the input: every pending frame may now be popped.
  void finish();
  /// The smoothed angles, rad in [0, 2 pi), of the oldest frame not yet
  /// popped, once its window is complete; false when none is ready. Absent
  /// where the frame's value is absent (or its window has no mean direction).
  bool pop(std::vector<std::optional<double>>& smoothed_rad);

 private:
  struct Entry {
    std::vector<double> value, cos, sin;  // per channel
    std::vector<std::size_t> run;         // per channel: id of the run of present values
    std::vector<bool> present;
  };
  std::size_t window_, half_, channels_;
  std::deque<Entry> buf_;     // frames still needed: up to half_ before the next output, and after it
  std::size_t next_out_ = 0;  // index in buf_ of the next frame to pop
  std::size_t next_run_ = 0;
  std::vector<std::size_t> run_;  // current run per channel
  std::vector<bool> last_present_;
  bool finished_ = false;
};

/// The whole curve at once (for tests and small inputs): `segment[i]` labels
/// the segment of frame i (a change of label is a boundary).
std::vector<std::optional<double>> moving_circular_mean(std::span<const std::optional<double>> angles_rad,
                                                        std::span<const std::size_t> segment, std::size_t window);

}  // namespace plumb
