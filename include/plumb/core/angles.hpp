// plumb/core/angles.hpp - the angle kernel: toolface, inclination and azimuth from
// one accelerometer and one magnetometer reading (paper eq. 1-3).
//
// Conventions (binding; docs/conventions.md explains them for a user):
//  * tool frame right-handed, z along the tool axis pointing down-hole;
//  * accelerometer readings are positive along gravity: a vertical tool reads
//    (0, 0, +1) after normalisation;
//  * toolface phi = atan2(x, y), eq. (1), in [0, 2 pi) rad;
//  * inclination theta = atan2(hypot(x, y), z), eq. (2), in [0, pi] rad;
//  * azimuth in the consistent form (the paper's eq. (3) is misprinted: as
//    printed it needs phi' = phi - 90 deg and returns 180 deg - alpha):
//      a = fx cos(phi) - fy sin(phi)
//      b = (fx sin(phi) + fy cos(phi)) cos(theta) - fz sin(theta)
//      alpha = atan2(-a, -b), in [0, 2 pi) rad.
//    It equals the vector form atan2(x fy - y fx, fz (x^2+y^2) - z (x fx + y fy))
//    for every orientation (tests/test_angles.cpp proves both against a
//    rotation-matrix forward model).
//
// Radians inside, degrees in files and on the command line. Everything here is
// header-only, allocation-free and exception-free, for double and float, so the
// firmware corrector can share it.
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>
#include <optional>

namespace plumb {

template <std::floating_point T>
struct Vec3 {
  T x{}, y{}, z{};
};

template <std::floating_point T>
constexpr T pi_v = std::numbers::pi_v<T>;

template <std::floating_point T>
constexpr T deg_to_rad(T deg) {
  return deg * (pi_v<T> / T(180));
}
template <std::floating_point T>
constexpr T rad_to_deg(T rad) {
  return rad * (T(180) / pi_v<T>);
}

template <std::floating_point T>
T norm(const Vec3<T>& v) {
  return std::hypot(v.x, v.y, v.z);
}

/// Unit vector along v; nullopt when v has zero length or is not finite
/// (a reading that cannot be normalised carries no direction).
template <std::floating_point T>
std::optional<Vec3<T>> normalized(const Vec3<T>& v) {
  const T n = norm(v);
  if (!(std::isfinite(n) && n > T(0))) return std::nullopt;
  return Vec3<T>{v.x / n, v.y / n, v.z / n};
}

/// Angle reduced to [0, 2 pi) rad. Exact for inputs already in range.
template <std::floating_point T>
T wrap_2pi(T a_rad) {
  const T two_pi = T(2) * pi_v<T>;
  T r = std::fmod(a_rad, two_pi);
  if (r < T(0)) r += two_pi;
  if (r >= two_pi) r = T(0);  // -tiny + 2 pi rounds to 2 pi
  return r;
}

/// Angle reduced to [0, 360) deg.
template <std::floating_point T>
T wrap_360(T a_deg) {
  T r = std::fmod(a_deg, T(360));
  if (r < T(0)) r += T(360);
  if (r >= T(360)) r = T(0);
  return r;
}

/// Angle difference reduced to (-180, 180] deg (docs/conventions.md). fmod is exact,
/// so a difference of two angles in [0, 360) is reduced without rounding.
template <std::floating_point T>
T wrap_180(T a_deg) {
  T r = std::fmod(a_deg, T(360));  // (-360, 360), exact
  if (r > T(180))
    r -= T(360);
  else if (r <= T(-180))
    r += T(360);
  return r;
}

/// Angle difference reduced to (-pi, pi] rad.
template <std::floating_point T>
T wrap_pi(T a_rad) {
  const T two_pi = T(2) * pi_v<T>;
  T r = std::fmod(a_rad, two_pi);
  if (r > pi_v<T>)
    r -= two_pi;
  else if (r <= -pi_v<T>)
    r += two_pi;
  return r;
}

/// Toolface, eq. (1): phi = atan2(x, y) in [0, 2 pi) rad. Works on raw or
/// normalised readings (the ratio is scale-free). nullopt for a vertical
/// reading (x = y = 0), which has no toolface.
template <std::floating_point T>
std::optional<T> toolface_rad(const Vec3<T>& g) {
  if (g.x == T(0) && g.y == T(0)) return std::nullopt;
  return wrap_2pi(std::atan2(g.x, g.y));
}

/// Inclination, eq. (2): theta = atan2(hypot(x, y), z) in [0, pi] rad.
template <std::floating_point T>
T inclination_rad(const Vec3<T>& g) {
  return std::atan2(std::hypot(g.x, g.y), g.z);
}

/// Magnetic azimuth in the consistent form of eq. (3) (see the file comment)
/// from the magnetometer reading f (any scale), a toolface phi_rad (computed
/// by eq. (1) or corrected) and the inclination theta_rad. In [0, 2 pi) rad.
/// nullopt when the horizontal component of f vanishes (a = b = 0).
template <std::floating_point T>
std::optional<T> azimuth_rad(const Vec3<T>& f, T phi_rad, T theta_rad) {
  const T cp = std::cos(phi_rad), sp = std::sin(phi_rad);
  const T a = f.x * cp - f.y * sp;
  const T b = (f.x * sp + f.y * cp) * std::cos(theta_rad) - f.z * std::sin(theta_rad);
  if (a == T(0) && b == T(0)) return std::nullopt;
  return wrap_2pi(std::atan2(-a, -b));
}

/// Magnetic azimuth in vector form, from the gravity and magnetic readings
/// directly (docs/conventions.md): atan2(x fy - y fx, fz (x^2 + y^2) - z (x fx + y fy))
/// for a unit g. The numerator is multiplied by |g| here, so that g and f may
/// both be raw readings (the denominator scales as |g|^2, the numerator as |g|).
/// nullopt for a vertical tool or a field along the tool's horizontal plane.
template <std::floating_point T>
std::optional<T> azimuth_vector_rad(const Vec3<T>& g, const Vec3<T>& f) {
  const T num = (g.x * f.y - g.y * f.x) * norm(g);
  const T den = f.z * (g.x * g.x + g.y * g.y) - g.z * (g.x * f.x + g.y * f.y);
  if (num == T(0) && den == T(0)) return std::nullopt;
  return wrap_2pi(std::atan2(num, den));
}

/// Magnetic dip asin(g . f) of unit readings, positive down, in [-pi/2, pi/2].
template <std::floating_point T>
T dip_rad(const Vec3<T>& g_unit, const Vec3<T>& f_unit) {
  T s = g_unit.x * f_unit.x + g_unit.y * f_unit.y + g_unit.z * f_unit.z;
  if (s > T(1)) s = T(1);
  if (s < T(-1)) s = T(-1);
  return std::asin(s);
}

/// Why a station lacks a value. A bit set; zero means everything is present.
enum class StationFlag : unsigned {
  none = 0,
  vertical = 1u << 0,     ///< x = y = 0: no toolface, no azimuth
  no_magnetic = 1u << 1,  ///< magnetometer not given or zero: no azimuth, |B|, dip
};

/// Everything computed for one station (one averaged frame).
template <std::floating_point T>
struct StationAngles {
  T inc_rad{};               ///< eq. (2), [0, pi]
  std::optional<T> tf_rad;   ///< eq. (1), [0, 2 pi); empty when vertical
  std::optional<T> azi_rad;  ///< consistent eq. (3), [0, 2 pi)
  T g_total{};               ///< |G| before normalisation, input units
  std::optional<T> b_total;  ///< |B| before normalisation, input units
  std::optional<T> dip_rad;  ///< asin(g . f), [-pi/2, pi/2]
  unsigned flags = 0;        ///< StationFlag bits
};

/// Angles and quality figures of one station. nullopt when G has zero length
/// or is not finite (the caller reports it; the kernel never throws). A
/// magnetometer reading of zero length is reported through no_magnetic.
template <std::floating_point T>
std::optional<StationAngles<T>> station_angles(const Vec3<T>& G, const std::optional<Vec3<T>>& B) {
  const auto g = normalized(G);
  if (!g) return std::nullopt;
  StationAngles<T> s;
  s.g_total = norm(G);
  s.inc_rad = inclination_rad(*g);
  s.tf_rad = toolface_rad(*g);
  if (!s.tf_rad) s.flags |= unsigned(StationFlag::vertical);
  const auto f = B ? normalized(*B) : std::nullopt;
  if (!f) {
    s.flags |= unsigned(StationFlag::no_magnetic);
    return s;
  }
  s.b_total = norm(*B);
  s.dip_rad = dip_rad(*g, *f);
  if (s.tf_rad) s.azi_rad = azimuth_rad(*f, *s.tf_rad, s.inc_rad);
  return s;
}

}  // namespace plumb
