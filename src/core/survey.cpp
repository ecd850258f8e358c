#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>

#include <plumb/core/error.hpp>
#include <plumb/core/survey.hpp>

namespace plumb {

namespace {
constexpr double kRad = std::numbers::pi / 180.0;

using Vec = std::array<double, 3>;  // north, east, down

// The unit tangent of the hole: inclination from the vertical (down), azimuth
// from north towards east. At inclination 0 the azimuth drops out.
Vec tangent(const SurveyStation& s) {
  const double i = s.inc_deg * kRad, a = s.azi_deg.value_or(0.0) * kRad;
  return {std::sin(i) * std::cos(a), std::sin(i) * std::sin(a), std::cos(i)};
}

double norm(const Vec& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
}  // namespace

std::string station_problem(const SurveyStation* previous, const SurveyStation& s) {
  if (!std::isfinite(s.md)) return fmt::format("the measured depth must be finite, got {}", s.md);
  if (previous && std::isfinite(previous->md) && !(s.md > previous->md))
    return s.md == previous->md ? fmt::format("the measured depth {} repeats the previous station's", s.md)
                                : fmt::format(
                                      "the measured depth {} is less than the previous station's {}: stations must be "
                                      "in increasing depth",
                                      s.md, previous->md);
  if (!(s.inc_deg >= 0.0 && s.inc_deg <= 180.0))
    return fmt::format("the inclination must be within [0, 180] deg, got {}", s.inc_deg);
  if (s.azi_deg && !std::isfinite(*s.azi_deg)) return fmt::format("the azimuth must be finite, got {}", *s.azi_deg);
  if (!s.azi_deg && s.inc_deg != 0.0 && s.inc_deg != 180.0)
    return fmt::format(
        "no azimuth at inclination {} deg (only a vertical station, inclination 0 or 180, may have none)", s.inc_deg);
  if (previous && station_problem(nullptr, *previous).empty()) {
    const Vec t1 = tangent(*previous), t2 = tangent(s);
    if (norm({t1[0] + t2[0], t1[1] + t2[1], t1[2] + t2[2]}) < 1e-9)
      return "the hole points opposite to the previous station's direction: no one arc joins them";
  }
  return {};
}

std::vector<StationPosition> minimum_curvature(const std::vector<SurveyStation>& stations, const SurveyOptions& o) {
  if (!std::isfinite(o.start_north) || !std::isfinite(o.start_east) || (o.start_tvd && !std::isfinite(*o.start_tvd)))
    throw ParameterError("start", "the starting point must be finite");
  if (!std::isfinite(o.vs_azimuth_deg))
    throw ParameterError("vs_azimuth_deg",
                         fmt::format("the vertical section's azimuth must be finite, got {}", o.vs_azimuth_deg));
  if (!(o.md_unit_m > 0.0 && std::isfinite(o.md_unit_m)))
    throw ParameterError("md_unit_m", fmt::format("the depth unit must be a positive length, got {} m", o.md_unit_m));
  for (std::size_t k = 0; k < stations.size(); ++k) {
    const std::string problem = station_problem(k ? &stations[k - 1] : nullptr, stations[k]);
    if (!problem.empty()) throw ParameterError("stations", fmt::format("station {}: {}", k + 1, problem));
  }
  std::vector<StationPosition> out;
  out.reserve(stations.size());
  if (stations.empty()) return out;
  Vec p{o.start_north, o.start_east, o.start_tvd.value_or(stations[0].md)};
  const double vs_n = std::cos(o.vs_azimuth_deg * kRad), vs_e = std::sin(o.vs_azimuth_deg * kRad);
  for (std::size_t k = 0; k < stations.size(); ++k) {
    StationPosition s;
    if (k > 0) {
      const Vec t1 = tangent(stations[k - 1]), t2 = tangent(stations[k]);
      const Vec d{t2[0] - t1[0], t2[1] - t1[1], t2[2] - t1[2]}, m{t2[0] + t1[0], t2[1] + t1[1], t2[2] + t1[2]};
      // the angle between the tangents, well conditioned at 0 and at 180 deg
      const double beta = 2.0 * std::atan2(norm(d), norm(m));
      // RF = tan(b/2) / (b/2): its series below 1e-4 rad (error < 1e-17)
      const double rf = beta < 1e-4 ? 1.0 + beta * beta / 12.0 : std::tan(beta / 2.0) / (beta / 2.0);
      const double dmd = stations[k].md - stations[k - 1].md;
      for (std::size_t c = 0; c < 3; ++c) p[c] += dmd / 2.0 * m[c] * rf;
      s.dogleg_deg = beta / kRad;
      const double per_m = s.dogleg_deg / (dmd * o.md_unit_m);
      s.dls_deg_per_30m = per_m * 30.0;
      s.dls_deg_per_100ft = per_m * 30.48;
    }
    s.north = p[0];
    s.east = p[1];
    s.tvd = p[2];
    const double dn = p[0] - o.start_north, de = p[1] - o.start_east;
    s.vs = dn * vs_n + de * vs_e;
    s.closure = std::hypot(dn, de);
    if (s.closure > 0) {
      const double a = std::atan2(de, dn) / kRad;
      s.closure_azi_deg = a < 0 ? a + 360.0 : a;
      if (*s.closure_azi_deg >= 360.0) s.closure_azi_deg = 0.0;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace plumb
