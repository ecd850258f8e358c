#include <fmt/format.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/SphericalHarmonic.hpp>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/geomagnetic.hpp>

namespace plumb {

namespace {
#include "wmm2025_coefficients.inc"

constexpr double kRadiusM = 6371200.0;  // the model's reference radius (WMM2025 report)
constexpr double kValidYears = 5.0;     // a WMM is valid for five years from its epoch
// The height range the WMM2025 report states the model for: -1 km to 850 km
// above the WGS84 ellipsoid.
constexpr double kMinHeightM = -1000.0, kMaxHeightM = 850000.0;
constexpr double kDeg = 180.0 / std::numbers::pi;

// One set of coefficients (main field or secular variation) in GeographicLib's
// layout: C and S by order m, then degree n >= m (SphericalEngine::coeff's
// index m N - m (m - 1) / 2 + n), S without its m = 0 column; the JSON holds
// them by degree, then order (n (n + 1) / 2 + m).
struct HarmonicSet {
  std::vector<double> c, s;
  GeographicLib::SphericalHarmonic harmonic;
  HarmonicSet(const double* g, const double* h, int degree)
      : c(order_major(g, degree, true)),
        s(order_major(h, degree, false)),
        harmonic(c, s, degree, kRadiusM, GeographicLib::SphericalHarmonic::SCHMIDT) {}
  static std::vector<double> order_major(const double* by_degree, int n_max, bool with_order_zero) {
    std::vector<double> out;
    for (int m = with_order_zero ? 0 : 1; m <= n_max; ++m)
      for (int n = m; n <= n_max; ++n) out.push_back(by_degree[n * (n + 1) / 2 + m]);
    return out;
  }
  HarmonicSet(const HarmonicSet&) = delete;  // harmonic refers to c and s
  HarmonicSet& operator=(const HarmonicSet&) = delete;
};

const HarmonicSet& main_field() {
  static const HarmonicSet set(kWmm_main_field_coeff_g, kWmm_main_field_coeff_h, kWmmDegree);
  return set;
}
const HarmonicSet& secular_variation() {
  static const HarmonicSet set(kWmm_secular_var_coeff_g, kWmm_secular_var_coeff_h, kWmmDegreeSecular);
  return set;
}

bool leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }
int days_in_month(int y, int m) {
  static constexpr std::array<int, 12> days{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap(y) ? 29 : days[static_cast<std::size_t>(m - 1)];
}
bool exists(const CalendarDate& d) {
  return d.year >= 1 && d.year <= 9999 && d.month >= 1 && d.month <= 12 && d.day >= 1 &&
         d.day <= days_in_month(d.year, d.month);
}
}  // namespace

CalendarDate parse_calendar_date(std::string_view text) {
  auto digits = [&](std::size_t from, std::size_t count) {
    int v = 0;
    for (std::size_t i = from; i < from + count; ++i) v = v * 10 + (text[i] - '0');
    return v;
  };
  bool shape = text.size() == 10 && text[4] == '-' && text[7] == '-';
  for (std::size_t i = 0; shape && i < text.size(); ++i)
    if (i != 4 && i != 7 && (text[i] < '0' || text[i] > '9')) shape = false;
  if (!shape) throw ParameterError("date", fmt::format("the date must be YYYY-MM-DD, got '{}'", text.substr(0, 40)));
  const CalendarDate d{digits(0, 4), digits(5, 2), digits(8, 2)};
  if (!exists(d)) throw ParameterError("date", fmt::format("{} is not a date of the calendar", text));
  return d;
}

double decimal_year(const CalendarDate& d) {
  if (!exists(d))
    throw ParameterError("date",
                         fmt::format("{:04}-{:02}-{:02} is not a date of the calendar", d.year, d.month, d.day));
  int day_of_year = d.day;
  for (int m = 1; m < d.month; ++m) day_of_year += days_in_month(d.year, m);
  return d.year + (day_of_year - 1) / (leap(d.year) ? 366.0 : 365.0);
}

MagneticModelInfo magnetic_model_info() {
  return {kWmmName, kWmmEpoch, kWmmEpoch + kValidYears, kMinHeightM, kMaxHeightM};
}

std::string outside_magnetic_model(const GeodeticPosition& where, double year) {
  const MagneticModelInfo info = magnetic_model_info();
  if (!(year >= info.first_year && year <= info.last_year))
    return fmt::format("the date {:.3f} is outside {}, valid {:.1f} to {:.1f}", year, info.name, info.first_year,
                       info.last_year);
  if (!(where.height_m >= info.min_height_m && where.height_m <= info.max_height_m))
    return fmt::format("the height {} m is outside {}'s range, {} m to {} m above the ellipsoid", where.height_m,
                       info.name, info.min_height_m, info.max_height_m);
  return {};
}

MagneticElements magnetic_field(const GeodeticPosition& where, double year, bool allow_outside_model) {
  if (!(std::abs(where.lat_deg) <= 90.0))
    throw ParameterError("lat_deg", fmt::format("the latitude must be within [-90, 90] deg, got {}", where.lat_deg));
  if (!std::isfinite(where.lon_deg))
    throw ParameterError("lon_deg", fmt::format("the longitude must be finite, got {}", where.lon_deg));
  if (!std::isfinite(where.height_m))
    throw ParameterError("height_m", fmt::format("the height must be finite, got {}", where.height_m));
  if (!std::isfinite(year)) throw ParameterError("date", fmt::format("the date must be finite, got {}", year));
  if (!allow_outside_model) {
    const std::string outside = outside_magnetic_model(where, year);
    if (!outside.empty())
      throw ParameterError(year >= kWmmEpoch && year <= kWmmEpoch + kValidYears ? "height_m" : "date", outside);
  }
  // GeographicLib's MagneticModel::Field, from the compiled-in coefficients:
  // the potential's gradient in the geocentric frame at the point, times -a,
  // rotated into the local east, north, up frame.
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  double x = 0, y = 0, z = 0;
  std::vector<double> rot(9);
  earth.Forward(where.lat_deg, where.lon_deg, where.height_m, x, y, z, rot);
  double mx = 0, my = 0, mz = 0, sx = 0, sy = 0, sz = 0;
  main_field().harmonic(x, y, z, mx, my, mz);
  secular_variation().harmonic(x, y, z, sx, sy, sz);
  const double t = year - kWmmEpoch;
  const std::array<double, 3> b{-kRadiusM * (mx + t * sx), -kRadiusM * (my + t * sy), -kRadiusM * (mz + t * sz)};
  const std::array<double, 3> bt{-kRadiusM * sx, -kRadiusM * sy, -kRadiusM * sz};
  // Local components: the transpose of the east, north, up -> geocentric rotation.
  auto local = [&](const std::array<double, 3>& v, int row) {
    return rot[static_cast<std::size_t>(row)] * v[0] + rot[static_cast<std::size_t>(row + 3)] * v[1] +
           rot[static_cast<std::size_t>(row + 6)] * v[2];
  };
  MagneticElements e;
  e.east_nt = local(b, 0);
  e.north_nt = local(b, 1);
  e.down_nt = -local(b, 2);
  e.east_nt_per_year = local(bt, 0);
  e.north_nt_per_year = local(bt, 1);
  e.down_nt_per_year = -local(bt, 2);
  e.horizontal_nt = std::hypot(e.north_nt, e.east_nt);
  e.total_nt = std::hypot(e.horizontal_nt, e.down_nt);
  e.declination_deg = std::atan2(e.east_nt, e.north_nt) * kDeg;
  e.dip_deg = std::atan2(e.down_nt, e.horizontal_nt) * kDeg;
  const double h = e.horizontal_nt, f = e.total_nt;
  if (h > 0) {
    e.horizontal_nt_per_year = (e.north_nt * e.north_nt_per_year + e.east_nt * e.east_nt_per_year) / h;
    e.declination_deg_per_year = (e.north_nt * e.east_nt_per_year - e.east_nt * e.north_nt_per_year) / (h * h) * kDeg;
  }
  if (f > 0) {
    e.total_nt_per_year =
        (e.north_nt * e.north_nt_per_year + e.east_nt * e.east_nt_per_year + e.down_nt * e.down_nt_per_year) / f;
    e.dip_deg_per_year = (h * e.down_nt_per_year - e.down_nt * e.horizontal_nt_per_year) / (f * f) * kDeg;
  }
  return e;
}

}  // namespace plumb
