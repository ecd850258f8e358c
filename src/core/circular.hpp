// src/core/circular.hpp - statistics of angles (averages of angles are circular
// means, docs/conventions.md). Header-only, allocation-free.
//
// For angles a_k: C = mean cos a_k, S = mean sin a_k, mean resultant length
// R = hypot(C, S) in [0, 1], circular mean atan2(S, C), circular standard
// deviation sqrt(-2 ln R) (Mardia & Jupp 2000, eq. 2.3.11).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>

#include <plumb/core/angles.hpp>

namespace plumb {

/// Running sums for a circular mean; add() angles in radians.
template <std::floating_point T>
struct CircularAccumulator {
  T sum_cos{}, sum_sin{};
  std::size_t n = 0;

  void add(T a_rad) {
    sum_cos += std::cos(a_rad);
    sum_sin += std::sin(a_rad);
    ++n;
  }
  /// Mean resultant length R in [0, 1]; 0 when empty.
  T resultant() const { return n ? std::hypot(sum_cos, sum_sin) / T(n) : T(0); }
  /// Circular mean in [0, 2 pi) rad; nullopt when empty or when the mean
  /// resultant length is at rounding level (R <= 8 eps, e.g. two opposite
  /// angles, whose cosines cancel only to rounding): no mean direction.
  std::optional<T> mean() const {
    if (n == 0 || !(resultant() > T(8) * std::numeric_limits<T>::epsilon())) return std::nullopt;
    return wrap_2pi(std::atan2(sum_sin, sum_cos));
  }
  /// Circular standard deviation sqrt(-2 ln R), rad; nullopt when R = 0.
  std::optional<T> circular_sd() const {
    const T r = resultant();
    if (!(r > T(0))) return std::nullopt;
    return std::sqrt(T(-2) * std::log(r < T(1) ? r : T(1)));
  }
};

/// Circular mean of angles in radians, in [0, 2 pi); see CircularAccumulator.
template <std::floating_point T>
std::optional<T> circular_mean_rad(std::span<const T> a_rad) {
  CircularAccumulator<T> acc;
  for (T a : a_rad) acc.add(a);
  return acc.mean();
}

/// Circular mean of angles in degrees, in [0, 360).
template <std::floating_point T>
std::optional<T> circular_mean_deg(std::span<const T> a_deg) {
  CircularAccumulator<T> acc;
  for (T a : a_deg) acc.add(deg_to_rad(a));
  const auto m = acc.mean();
  if (!m) return std::nullopt;
  return wrap_360(rad_to_deg(*m));
}

/// Root-mean-square of the wrapped deviations of a_rad from `centre_rad`
/// (the paper's СКО of toolface, sec. "Results"), rad. nullopt when empty.
template <std::floating_point T>
std::optional<T> rms_deviation_rad(std::span<const T> a_rad, T centre_rad) {
  if (a_rad.empty()) return std::nullopt;
  T s{};
  for (T a : a_rad) {
    const T d = wrap_pi(a - centre_rad);
    s += d * d;
  }
  return std::sqrt(s / T(a_rad.size()));
}

}  // namespace plumb
