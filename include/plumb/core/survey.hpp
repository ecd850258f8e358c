// plumb/core/survey.hpp - a well's path from its survey stations (measured
// depth, inclination, azimuth) by the minimum curvature method: true
// vertical depth, north, east, dogleg severity, vertical section and closure
// at every station (docs/survey.md).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace plumb {

/// One survey station: measured depth along the hole (any unit of length),
/// inclination from vertical in [0, 180] deg, azimuth clockwise from the
/// reference north (any finite value; it is taken modulo 360). With
/// inclination 0 (or 180) the azimuth does not matter and may be absent
/// (nullopt).
struct SurveyStation {
  double md = 0;
  double inc_deg = 0;
  std::optional<double> azi_deg;
};

/// Why `station` cannot follow `previous` (nullptr for the first station):
/// a non-finite depth, a depth not greater than the previous one (out of
/// order, or repeated), an inclination outside [0, 180] deg or not finite,
/// an azimuth not finite, or none where the inclination is not 0 or 180, or a
/// direction opposite to the previous one (no one arc joins them). Empty
/// when it can.
std::string station_problem(const SurveyStation* previous, const SurveyStation& station);

/// Where the path starts (the position of the first station) and the
/// direction of the vertical section. Lengths are in the stations' depth
/// unit; `md_unit_m` is that unit in metres (1 for metres, 0.3048 for feet),
/// for the dogleg severities per 30 m and per 100 ft.
struct SurveyOptions {
  double start_north = 0, start_east = 0;
  std::optional<double> start_tvd;  ///< nullopt: the first station's md
  double vs_azimuth_deg = 0;
  double md_unit_m = 1.0;
};

/// The path at one station. dogleg and the severities are those of the
/// interval from the previous station (0 at the first); vs is the
/// horizontal displacement from the start projected on vs_azimuth_deg;
/// closure the horizontal distance from the start, closure_azi_deg its
/// direction in [0, 360) (nullopt where closure is 0).
struct StationPosition {
  double tvd = 0, north = 0, east = 0;
  double dogleg_deg = 0, dls_deg_per_30m = 0, dls_deg_per_100ft = 0;
  double vs = 0, closure = 0;
  std::optional<double> closure_azi_deg;
};

/// The minimum curvature path through `stations`, one position per station.
/// Between two stations the hole is the circular arc tangent to both
/// directions: with the dogleg beta between the unit tangents t1 and t2 and
/// the ratio factor RF = (2 / beta) tan(beta / 2) (1 for a straight
/// interval), the step is (md2 - md1) / 2 (t1 + t2) RF. ParameterError
/// ("stations", "station N: ...") for a station that station_problem refuses,
/// or for options that are not finite or md_unit_m <= 0.
std::vector<StationPosition> minimum_curvature(const std::vector<SurveyStation>& stations,
                                               const SurveyOptions& options);

}  // namespace plumb
