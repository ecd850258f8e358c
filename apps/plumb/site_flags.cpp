#include "site_flags.hpp"

#include <plumb/core/error.hpp>

#include "cli_options.hpp"

namespace plumb::cli {

void add_site_flags(CLI::App& cmd, SiteFlags& flags, bool required) {
  auto* lat = cmd.add_option("--lat", flags.lat_deg, "geodetic latitude of the well, deg, north positive, [-90, 90]");
  auto* lon = cmd.add_option("--lon", flags.lon_deg, "longitude of the well, deg, east positive");
  cmd.add_option("--height", flags.height_m, "height above the WGS84 ellipsoid, m")->capture_default_str();
  auto* date =
      cmd.add_option("--date", flags.date, "date of the survey, YYYY-MM-DD (WMM2025: 2025-01-01 to 2030-01-01)");
  cmd.add_flag("--allow-outside-model", flags.allow_outside_model,
               "a date or height outside the model's validity is a warning, not an error (the model "
               "extrapolated)");
  if (required) {
    lat->required();
    lon->required();
    date->required();
  }
}

SiteField site_field(const SiteFlags& flags) {
  if (!flags.lat_deg || !flags.lon_deg || flags.date.empty())
    throw UsageError("--lat, --lon and --date go together: give all three");
  SiteField s;
  s.where = {*flags.lat_deg, *flags.lon_deg, flags.height_m};
  s.year = decimal_year(parse_calendar_date(flags.date));
  s.field = magnetic_field(s.where, s.year, flags.allow_outside_model);
  const std::string outside = outside_magnetic_model(s.where, s.year);
  if (!outside.empty()) defer_message("plumb: warning: " + outside + " (--allow-outside-model: extrapolated)");
  return s;
}

}  // namespace plumb::cli
