// apps/plumb/site_flags.hpp - where and when a well was logged: --lat, --lon,
// --height, --date and --allow-outside-model, for `plumb field` and the log
// commands, turned into the library's GeodeticPosition and decimal year and
// the WMM2025 field there (plumb/core/geomagnetic.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include <plumb/core/geomagnetic.hpp>

namespace plumb::cli {

struct SiteFlags {
  std::optional<double> lat_deg, lon_deg;
  double height_m = 0;
  std::string date;
  bool allow_outside_model = false;
  bool given() const { return lat_deg || lon_deg || !date.empty(); }
};

/// Adds the flags to `cmd`; `required`: --lat, --lon and --date must be given
/// (plumb field), else all three or none.
void add_site_flags(CLI::App& cmd, SiteFlags& flags, bool required);

/// The place and the decimal year the flags give, and the model's field
/// there; a query outside the model with --allow-outside-model is one
/// deferred "plumb: warning:" line. UsageError when only some of --lat, --lon
/// and --date are given.
struct SiteField {
  GeodeticPosition where;
  double year = 0;
  MagneticElements field;
};
SiteField site_field(const SiteFlags& flags);

}  // namespace plumb::cli
