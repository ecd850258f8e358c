// plumb/core/geomagnetic.hpp - the expected geomagnetic field at a place and a
// date: the World Magnetic Model 2025 (WMM2025, valid 2025.0-2030.0), its main
// field and its secular variation, synthesized by GeographicLib from the
// model's coefficients, which are compiled into the library (docs/survey.md).
#pragma once
#include <string>
#include <string_view>

namespace plumb {

/// A place on the WGS84 ellipsoid: geodetic latitude in [-90, 90] and
/// longitude (east positive, any finite value) in degrees, height above the
/// ellipsoid in metres.
struct GeodeticPosition {
  double lat_deg = 0;
  double lon_deg = 0;
  double height_m = 0;
};

/// A calendar date of the Gregorian calendar.
struct CalendarDate {
  int year = 0;
  int month = 0;  ///< 1..12
  int day = 0;    ///< 1..days of the month
};

/// The date "YYYY-MM-DD" (four-digit year, two-digit month and day; the day
/// must exist). Throws ParameterError("date", ...) otherwise.
CalendarDate parse_calendar_date(std::string_view text);

/// The model's decimal year of a date: year + (day of the year - 1) / (days
/// in the year), the WMM software's convention (2025-01-01 is 2025.0).
/// Throws ParameterError("date", ...) when the date does not exist.
double decimal_year(const CalendarDate& date);

/// The field's elements at a place and time, and their secular variation
/// (their rate of change per year). North, east and down are the components
/// in the local geodetic frame; declination is the angle from true north to
/// the horizontal field, east positive, in (-180, 180]; dip (inclination) is
/// positive downwards, in [-90, 90].
struct MagneticElements {
  double north_nt = 0, east_nt = 0, down_nt = 0;
  double horizontal_nt = 0, total_nt = 0;
  double declination_deg = 0, dip_deg = 0;
  double north_nt_per_year = 0, east_nt_per_year = 0, down_nt_per_year = 0;
  double horizontal_nt_per_year = 0, total_nt_per_year = 0;
  double declination_deg_per_year = 0, dip_deg_per_year = 0;
};

/// The model's name ("WMM-2025") and the decimal years it is valid for,
/// [first_year, last_year].
struct MagneticModelInfo {
  std::string name;
  double first_year = 0, last_year = 0;
  double min_height_m = 0, max_height_m = 0;  ///< the height range the model states
};
MagneticModelInfo magnetic_model_info();

/// Whether a query lies outside what the model states it is valid for (a
/// date outside [first_year, last_year], a height outside its range): a
/// sentence saying which, empty when inside.
std::string outside_magnetic_model(const GeodeticPosition& where, double year);

/// The WMM2025 field at `where` at the decimal year `year`. Throws
/// ParameterError with parameter "lat_deg" (latitude outside [-90, 90] or not
/// finite), "lon_deg" or "height_m" (not finite), "date" (not finite, or
/// outside the model when allow_outside_model is false: the sentence of
/// outside_magnetic_model). With allow_outside_model the secular variation
/// is extrapolated linearly, as the model defines it, with no bound.
MagneticElements magnetic_field(const GeodeticPosition& where, double year, bool allow_outside_model = false);

}  // namespace plumb
