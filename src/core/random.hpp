// src/core/random.hpp - reproducible random numbers for the noise model and the
// tests: a counter-based generator and exact normal deviates.
//
// Counter-based: the k-th word of a stream is a pure function of (key, k),
// word(key, k) = mix64(key + (k + 1) * 0x9E3779B97F4A7C15), where mix64 is the
// SplitMix64 output function (Steele, Lea & Flood 2014, "Fast splittable
// pseudorandom number generators", OOPSLA; constants of Vigna's splitmix64.c).
// SplitMix64 passes BigCrush; being a function of the counter, any draw can be
// recomputed in any order, on any thread, which is what makes the Monte Carlo
// identical whatever the thread count. Streams are told apart by keys made
// with stream_key(); two streams overlap only if their keys differ by a
// multiple of the gamma within the stream length (probability ~ n / 2^64).
//
// Normal deviates: Box & Muller (1958, Ann. Math. Stat. 29:610), the
// generator the paper names (its ref. [3]): one word gives two uniforms
// (u1, u2) from its 32-bit halves and the pair sqrt(-2 ln u1) (cos, sin)
// (2 pi u2). Exact in real arithmetic; computed in single precision with
// polynomials of proven accuracy (peak relative error of a deviate ~1e-7,
// tested to 1e-6), branch-free, so the fill vectorizes (16 lanes with
// AVX-512). Deviates reach +-6.76. Layout and accuracy: src/core/random.cpp. Why
// not std::normal_distribution: its algorithm is implementation-defined, so
// the same seed gives different numbers with different standard libraries.
// The last bits of a deviate may differ between builds for different ISA
// levels (fused multiply-add or not), never between calls on one machine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace plumb::random {

/// SplitMix64 output function (a bijection of 64-bit words).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

constexpr std::uint64_t golden_gamma = 0x9E3779B97F4A7C15ull;

/// Word `counter` of the stream `key`.
constexpr std::uint64_t counter_word(std::uint64_t key, std::uint64_t counter) {
  return mix64(key + (counter + 1) * golden_gamma);
}

/// Key of stream `stream` of item `item` under `seed` (e.g. item = Monte
/// Carlo point, stream = axis). Distinct arguments give unrelated keys.
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t item, std::uint64_t stream) {
  const std::uint64_t k1 = mix64(seed + golden_gamma);
  const std::uint64_t k2 = mix64(k1 ^ (item * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
  return mix64(k2 + (stream + 1) * 0xDB4F0B9175AE2165ull);
}

/// Uniform deviate in (0, 1) from one word (53 bits, never 0 or 1).
constexpr double uniform_open(std::uint64_t w) { return (double(w >> 11) + 0.5) * 0x1.0p-53; }

/// Standard normal deviate number `counter` of stream `key`. Fixed by
/// (key, counter) alone (a float value, returned as double).
double normal(std::uint64_t key, std::uint64_t counter);

/// out[j] = normal(key, first + j) for every j (vectorized).
void fill_normals(std::uint64_t key, std::uint64_t first, std::span<double> out);

/// The same deviates in single precision (exactly the values normal() returns).
void fill_normals(std::uint64_t key, std::uint64_t first, std::span<float> out);

}  // namespace plumb::random
