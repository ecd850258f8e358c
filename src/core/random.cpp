// Counter-based random numbers and Box-Muller normals; see core/random.hpp.
//
// Layout of a stream's normals: block b holds normals 32 b .. 32 b + 31 and
// is made from words 16 b .. 16 b + 15. Word 16 b + l gives the pair
// (r cos a, r sin a) of Box & Muller (1958), r = sqrt(-2 ln u1), a = 2 pi u2,
// with u1 from the word's low 32 bits and u2 from its high 32 bits; the cosine
// goes to normal 32 b + l, the sine to normal 32 b + 16 + l. Every normal is
// computed by the same fixed-size block loop, whatever range a caller asks
// for, so normal(key, c) and fill_normals(...) give the same bits.
//
// Single precision, with polynomials of proven accuracy (Cephes, S. Moshier,
// "Methods and Programs for Mathematical Functions", 1989; the single
// precision library's logf, sinf, cosf):
//   ln(1 + f), f in [sqrt(1/2) - 1, sqrt(2) - 1]: logf's degree-9 polynomial,
//     peak relative error 7.6e-8 (Cephes' figure for IEEE single);
//   sin a, cos a for |a| <= pi/4: sinf/cosf's polynomials, peak error
//     ~1 ulp (5.9e-8 relative). tests/test_monte_carlo_paths.cpp holds the whole
//     transform against std::log/std::sin/std::cos in double to 1e-6 relative
//     (~16 ulp of float).
// The angle is reduced exactly: the top 24 bits of the high half are an
// integer j in [0, 2^24); q = round(j / 2^22) is the quadrant and
// j - q 2^22 in [-2^21, 2^21) the remainder, scaled by 2 pi / 2^24 once.
// u1 = (k + 1/4) 2^-31 with k the low half's top 31 bits, in (0, 1]: the
// deviates reach sqrt(-2 ln 2^-33) = 6.76 (P(|z| > 6.76) = 1.4e-11).
// Why float: the noise is multiplied by sigma ~ 1e-4 of a unit projection,
// so a relative error of 1e-7 in a deviate is 1e-11 in the reading, far below
// anything the model measures; float doubles the vector width.
#include "core/random.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <type_traits>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define PLUMB_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define PLUMB_SIMD_CLONES
#endif

namespace plumb::random {

namespace {

constexpr std::size_t block_words = 16;
constexpr std::size_t block_normals = 2 * block_words;

/// ln(u) for u in (0, 1], single precision (Cephes logf): u = 2^e m with m in
/// [sqrt(1/2), sqrt(2)), ln u = e ln 2 + ln(1 + f), f = m - 1.
[[gnu::always_inline]] inline float log_unit(float u) {
  const std::int32_t bits = std::bit_cast<std::int32_t>(u);
  // exponent relative to sqrt(1/2) (0x3f3504f3): m lands in [sqrt(1/2), sqrt(2))
  const std::int32_t e = (bits - 0x3f3504f3) >> 23;
  const float m = std::bit_cast<float>(bits - (e << 23));
  const float fe = float(e);
  const float f = m - 1.0f;
  const float z = f * f;
  float p = 7.0376836292e-2f;
  p = p * f - 1.1514610310e-1f;
  p = p * f + 1.1676998740e-1f;
  p = p * f - 1.2420140846e-1f;
  p = p * f + 1.4249322787e-1f;
  p = p * f - 1.6668057665e-1f;
  p = p * f + 2.0000714765e-1f;
  p = p * f - 2.4999993993e-1f;
  p = p * f + 3.3333331174e-1f;
  float y = p * f * z;
  y += -2.12194440e-4f * fe;  // ln 2 = 0.693359375 - 2.12194440e-4, split for exactness
  y += -0.5f * z;
  return f + y + 0.693359375f * fe;
}

/// The pair of normals of one word (see the file comment).
[[gnu::always_inline]] inline void box_muller(std::uint64_t w, float& c_out, float& s_out) {
  const std::uint32_t lo = std::uint32_t(w), hi = std::uint32_t(w >> 32);
  const float u1 = (float(std::int32_t(lo >> 1)) + 0.25f) * 0x1.0p-31f;  // (0, 1]
  const float r = std::sqrt(-2.0f * log_unit(u1));
  const std::int32_t j = std::int32_t(hi >> 8);                                     // [0, 2^24)
  const std::int32_t q = (j + (1 << 21)) >> 22;                                     // quadrant, 0..4
  const float a = float(j - (q << 22)) * float(2 * std::numbers::pi / 16777216.0);  // [-pi/4, pi/4)
  const float z = a * a;
  const float sa = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * a + a;
  const float ca =
      ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z - 0.5f * z + 1.0f;
  // angle = q pi/2 + a: q odd swaps sin and cos; cos < 0 for q = 1, 2; sin < 0 for q = 2, 3.
  const bool swap = (q & 1) != 0;
  const float c = swap ? sa : ca, s = swap ? ca : sa;
  const std::uint32_t c_sign = std::uint32_t((q + 1) & 2) << 30, s_sign = std::uint32_t(q & 2) << 30;
  c_out = r * std::bit_cast<float>(std::bit_cast<std::uint32_t>(c) ^ c_sign);
  s_out = r * std::bit_cast<float>(std::bit_cast<std::uint32_t>(s) ^ s_sign);
}

/// Normals of blocks first_block .. first_block + n_blocks - 1 into out
/// (32 per block).
PLUMB_SIMD_CLONES
void fill_blocks(std::uint64_t key, std::uint64_t first_block, std::size_t n_blocks, float* out) {
  // counter_word(key, k) = mix64(key + (k + 1) gamma), the argument kept as a
  // running sum (the same integers mod 2^64, one multiply fewer per word).
  std::uint64_t base = key + (first_block * block_words + 1) * golden_gamma;
  for (std::size_t b = 0; b < n_blocks; ++b, base += block_words * golden_gamma) {
    float* o = out + b * block_normals;
#pragma omp simd
    for (std::size_t l = 0; l < block_words; ++l) {
      float c, s;
      box_muller(mix64(base + l * golden_gamma), c, s);
      o[l] = c;
      o[block_words + l] = s;
    }
  }
}

/// out[j] = normal `first + j`, converted to T, via whole blocks.
template <class T>
void fill_range(std::uint64_t key, std::uint64_t first, std::span<T> out) {
  constexpr std::size_t chunk_blocks = 64;
  alignas(64) float buf[chunk_blocks * block_normals];
  std::size_t done = 0;
  const std::size_t n = out.size();
  while (done < n) {
    const std::uint64_t c = first + done;
    const std::uint64_t b0 = c / block_normals;
    const std::size_t skip = std::size_t(c % block_normals);
    const std::size_t want = n - done;
    const std::size_t blocks = std::min(chunk_blocks, (skip + want + block_normals - 1) / block_normals);
    if constexpr (std::is_same_v<T, float>) {
      if (skip == 0 && want >= blocks * block_normals) {  // whole blocks straight into out
        fill_blocks(key, b0, blocks, out.data() + done);
        done += blocks * block_normals;
        continue;
      }
    }
    fill_blocks(key, b0, blocks, buf);
    const std::size_t take = std::min(want, blocks * block_normals - skip);
    for (std::size_t k = 0; k < take; ++k) out[done + k] = T(buf[skip + k]);
    done += take;
  }
}

}  // namespace

double normal(std::uint64_t key, std::uint64_t counter) {
  float v = 0;
  fill_range(key, counter, std::span<float>(&v, 1));
  return double(v);
}

void fill_normals(std::uint64_t key, std::uint64_t first, std::span<double> out) { fill_range(key, first, out); }

void fill_normals(std::uint64_t key, std::uint64_t first, std::span<float> out) { fill_range(key, first, out); }

}  // namespace plumb::random
