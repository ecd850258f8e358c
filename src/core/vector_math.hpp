// Internal: branch-free elementary functions for loops that OpenMP SIMD
// vectorizes (compile with -fopenmp-simd -fno-math-errno; src/CMakeLists.txt),
// shared by the Monte Carlo kernel (noise_model.cpp) and the block kernel of
// the angles and the correction (frame_block.cpp). Every function is plain
// arithmetic, sqrt, fabs, min/max and selects, so that the compiler keeps it
// in vector lanes; none reads or sets errno.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

// GCC function multiversioning: the function is compiled for AVX-512, AVX2
// and the x86-64 baseline, and the version the processor supports is picked
// at load time. The version fixes the vector width (and with it the order of
// any vector sum).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define PLUMB_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define PLUMB_SIMD_CLONES
#endif

// The same by hand, for loops that call the always-inline functions below
// (GCC 12 does not vectorize those inside target_clones functions, but does
// inside target functions): a kernel is written three times, with
// PLUMB_TARGET_V4, PLUMB_TARGET_V3 and no attribute, and simd_level() picks
// one at run time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define PLUMB_TARGET_V4 [[gnu::target("arch=x86-64-v4")]]
#define PLUMB_TARGET_V3 [[gnu::target("arch=x86-64-v3")]]
#else
#define PLUMB_TARGET_V4
#define PLUMB_TARGET_V3
#endif

namespace plumb::vmath {

/// 4 on a processor with x86-64-v4 (AVX-512), 3 with x86-64-v3 (AVX2, FMA),
/// 1 otherwise (and on other architectures).
inline int simd_level() noexcept {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  static const int level = __builtin_cpu_supports("x86-64-v4") ? 4 : __builtin_cpu_supports("x86-64-v3") ? 3 : 1;
  return level;
#else
  return 1;
#endif
}

/// atan2(s, c) in (-pi, pi], branch-free: Cephes atan (Moshier 1989, atan.c:
/// x + x^3 P(x^2)/Q(x^2), P of degree 4, Q of degree 5, relative error 1e-16
/// on |x| <= 0.66) after reducing min(|s|,|c|) / max(|s|,|c|) to
/// |x| <= tan(pi/8) with atan a = pi/4 + atan((a-1)/(a+1)). atan2(0, 0) = 0,
/// atan2(0, c < 0) = pi; the sign of a zero s is not kept (atan2(-0, 1) = +0).
/// Agrees with std::atan2 to a few ulp (tests/test_monte_carlo_paths.cpp,
/// tests/test_frame_block.cpp).
[[gnu::always_inline]] inline double atan2_full(double s, double c) {
  constexpr double pi = std::numbers::pi;
  const double ac = std::fabs(c), as = std::fabs(s);
  const double hi = std::max(ac, as), lo = std::min(ac, as);
  const bool reduce = lo > 0.41421356237309503 * hi;
  const double num = reduce ? lo - hi : lo;
  const double den0 = reduce ? lo + hi : hi;
  const double x = num / (den0 > 0 ? den0 : 1.0);
  const double z = x * x;
  double p = -8.750608600031904122785e-1;
  p = p * z - 1.615753718733365076637e1;
  p = p * z - 7.500855792314704667340e1;
  p = p * z - 1.228866684490136173410e2;
  p = p * z - 6.485021904942025371773e1;
  double q = z + 2.485846490142306297962e1;
  q = q * z + 1.650270098316988542046e2;
  q = q * z + 4.328810604912902668951e2;
  q = q * z + 4.853903996359136964868e2;
  q = q * z + 1.945506571482613964425e2;
  const double t = x + x * z * p / q;
  // pi/4 and pi/2 as a head and a tail (Cephes' MOREBITS) for a full-precision sum.
  constexpr double pio4_hi = 0.78539816339744830962, pio4_lo = 3.061616997868382943065e-17;
  double a = reduce ? pio4_hi + (t + pio4_lo) : t;               // atan(lo/hi), [0, pi/4]
  a = as > ac ? (pi / 2 - a) + 6.123233995736765886130e-17 : a;  // atan(|s|/|c|), [0, pi/2]
  a = c < 0 ? (pi - a) + 1.2246467991473531772e-16 : a;          // [0, pi]
  return s < 0 ? -a : a;
}

/// sin x and cos x for x in [0, 2 pi] (any |x| < 1e6 keeps ~1e-16 absolute
/// accuracy), branch-free: Cephes sin.c/cos.c (Moshier 1989): x reduced by
/// octant j of pi/4 with pi/4 split in three parts (Cody-Waite), then
/// z + z^3 S(z^2) or 1 - z^2/2 + z^4 C(z^2) on |z| <= pi/4 (relative error
/// ~1e-16), the two swapped and negated by the octant.
[[gnu::always_inline]] inline void sincos_reduced(double x, double& sin_x, double& cos_x) {
  constexpr double four_over_pi = 1.27323954473516268615;
  constexpr double dp1 = 7.85398125648498535156e-1, dp2 = 3.77489470793079817668e-8, dp3 = 2.69515142907905952645e-15;
  const double ax = std::fabs(x);
  // the octant in doubles (no integer lanes): y even, j = y mod 8 in {0, 2, 4, 6}
  double y = std::floor(ax * four_over_pi);
  y = y - 2.0 * std::floor(0.5 * y) != 0.0 ? y + 1.0 : y;  // map zeros to origin: octants 2k-1, 2k -> 2k
  const double j = y - 8.0 * std::floor(0.125 * y);
  const double z = ((ax - y * dp1) - y * dp2) - y * dp3;
  const double zz = z * z;
  double ps = 1.58962301576546568060e-10;
  ps = ps * zz - 2.50507477628578072866e-8;
  ps = ps * zz + 2.75573136213857245213e-6;
  ps = ps * zz - 1.98412698295895385996e-4;
  ps = ps * zz + 8.33333333332211858878e-3;
  ps = ps * zz - 1.66666666666666307295e-1;
  double pc = -1.13585365213876817300e-11;
  pc = pc * zz + 2.08757008419747316778e-9;
  pc = pc * zz - 2.75573141792967388112e-7;
  pc = pc * zz + 2.48015872888517045348e-5;
  pc = pc * zz - 1.38888888888730564116e-3;
  pc = pc * zz + 4.16666666666665929218e-2;
  const double s_poly = z + z * zz * ps;                    // sin z
  const double c_poly = 1.0 - 0.5 * zz + zz * zz * pc;      // cos z
  const bool swap = j - 4.0 * std::floor(0.25 * j) == 2.0;  // j = 2, 6: sin <-> cos
  const double s = swap ? c_poly : s_poly;
  const double c = swap ? s_poly : c_poly;
  // sin: negative for j = 4, 6; cos: negative for j = 2, 4 (j in {0, 2, 4, 6})
  const double s_signed = j >= 4.0 ? -s : s;
  const double c_signed = std::fabs(j - 3.0) == 1.0 ? -c : c;  // j = 2, 4
  sin_x = x < 0 ? -s_signed : s_signed;
  cos_x = c_signed;
}

/// asin s for s in [-1, 1] as atan2(s, sqrt((1 - s)(1 + s))): 1 - s and
/// 1 + s are exact for |s| >= 1/2, so the result keeps std::asin's accuracy
/// up to |s| = 1.
[[gnu::always_inline]] inline double asin_clamped(double s) {
  const double c = std::sqrt((1.0 - s) * (1.0 + s));
  return atan2_full(s, c);
}

/// std::hypot(x, y, z) exactly as libstdc++ computes it (<cmath>,
/// __hypot3: the largest magnitude a, then a sqrt((x/a)^2 + (y/a)^2 +
/// (z/a)^2), 0 when a = 0), so that a vector loop normalizes a triad to the
/// same bits as plumb::normalized (plumb/core/angles.hpp). Needs
/// -ffp-contract=off (no fused multiply-add) to give those bits.
[[gnu::always_inline]] inline double hypot3(double x, double y, double z) {
  x = std::fabs(x);
  y = std::fabs(y);
  z = std::fabs(z);
  const double a = x < y ? (y < z ? z : y) : (x < z ? z : x);
  const double d = a != 0 ? a : 1.0;
  const double xa = x / d, ya = y / d, za = z / d;
  return a * std::sqrt(xa * xa + ya * ya + za * za);  // a = 0: every component 0, 0 * sqrt(0) = 0
}

/// v finite and > 0, in one comparison: 1 / v is +0 for +inf, +-inf for
/// +-0, negative for a negative v and NaN for NaN, so that the minimum is > 0
/// only for a finite positive v (a subnormal passes: 1 / v may be infinite,
/// the minimum is v). The same as std::isfinite(v) && v > 0 for every double
/// (tests/test_frame_block.cpp); the vector loops need the one comparison:
/// GCC 12 does not vectorize selects on combined masks.
[[gnu::always_inline]] inline bool positive_finite(double v) { return std::min(v, 1.0 / v) > 0; }

}  // namespace plumb::vmath
