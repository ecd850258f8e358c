#include "plumb/core/smoothing.hpp"

#include <cmath>

#include <plumb/core/angles.hpp>
#include <plumb/core/error.hpp>

#include "core/circular.hpp"

namespace plumb {

MovingCircularMean::MovingCircularMean(std::size_t window, std::size_t channels)
    : window_(window), half_(window / 2), channels_(channels), run_(channels, 0), last_present_(channels, false) {
  if (window_ < 1 || window_ % 2 == 0)
    throw ParameterError("smooth", "the window must be an odd number of frames, at least 1 (a centred window)");
  if (channels_ < 1) throw ParameterError("channels", "at least one curve to smooth");
}

void MovingCircularMean::push(std::span<const std::optional<double>> angles_rad, bool new_segment) {
  if (angles_rad.size() != channels_) throw ParameterError("channels", "one angle per channel");
  if (finished_) throw ParameterError("smooth", "push after finish");
  Entry e;
  e.value.resize(channels_);
  e.cos.resize(channels_);
  e.sin.resize(channels_);
  e.run.resize(channels_);
  e.present.resize(channels_);
  for (std::size_t c = 0; c < channels_; ++c) {
    const auto& a = angles_rad[c];
    const bool present = a.has_value() && std::isfinite(*a);
    // A new run starts at a station change and after an absent value.
    if (present && (new_segment || !last_present_[c])) run_[c] = next_run_++;
    e.present[c] = present;
    e.run[c] = run_[c];
    if (present) {
      e.value[c] = *a;
      e.cos[c] = std::cos(*a);
      e.sin[c] = std::sin(*a);
    }
    last_present_[c] = present;
  }
  buf_.push_back(std::move(e));
}

void MovingCircularMean::finish() { finished_ = true; }

bool MovingCircularMean::pop(std::vector<std::optional<double>>& smoothed_rad) {
  if (next_out_ >= buf_.size()) return false;
  // The window reaches half_ frames ahead: wait for them unless at the end.
  if (!finished_ && buf_.size() - next_out_ <= half_) return false;
  const std::size_t i = next_out_;
  const Entry& centre = buf_[i];
  smoothed_rad.assign(channels_, std::nullopt);
  const std::size_t lo = i >= half_ ? i - half_ : 0;
  const std::size_t hi = std::min(buf_.size() - 1, i + half_);
  for (std::size_t c = 0; c < channels_; ++c) {
    if (!centre.present[c]) continue;
    double s = 0, k = 0;
    std::size_t n = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      const Entry& e = buf_[j];
      if (!e.present[c] || e.run[c] != centre.run[c]) continue;
      k += e.cos[c];
      s += e.sin[c];
      ++n;
    }
    // One value: itself, unchanged (atan2(sin a, cos a) may differ from a in
    // the last bit), so that M = 1 is the identity.
    if (n == 1) {
      smoothed_rad[c] = wrap_2pi(centre.value[c]);
      continue;
    }
    CircularAccumulator<double> acc;
    acc.sum_cos = k;
    acc.sum_sin = s;
    acc.n = n;
    smoothed_rad[c] = acc.mean();
  }
  ++next_out_;
  // Keep half_ frames behind the next output, drop the older ones.
  while (next_out_ > half_) {
    buf_.pop_front();
    --next_out_;
  }
  return true;
}

std::vector<std::optional<double>> moving_circular_mean(std::span<const std::optional<double>> angles_rad,
                                                        std::span<const std::size_t> segment, std::size_t window) {
  if (segment.size() != angles_rad.size()) throw ParameterError("segment", "one segment label per frame");
  MovingCircularMean m(window, 1);
  std::vector<std::optional<double>> out, one;
  out.reserve(angles_rad.size());
  for (std::size_t i = 0; i < angles_rad.size(); ++i) {
    m.push(angles_rad.subspan(i, 1), i == 0 || segment[i] != segment[i - 1]);
    while (m.pop(one)) out.push_back(one[0]);
  }
  m.finish();
  while (m.pop(one)) out.push_back(one[0]);
  return out;
}

}  // namespace plumb
