// plumb field --lat DEG --lon DEG [--height M] --date YYYY-MM-DD [--json]
//   [--allow-outside-model]
// The WMM2025 field at a place and date: declination, dip, total,
// horizontal and vertical intensity, and their secular variation
// (plumb/core/geomagnetic.hpp, docs/survey.md).
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "site_flags.hpp"

namespace plumb::cli {

namespace {
struct FieldOptions {
  SiteFlags site;
  bool json = false;
};

void print_field_json(const SiteField& s) {
  const MagneticElements& e = s.field;
  const nlohmann::json j{{"model", magnetic_model_info().name},
                         {"lat_deg", s.where.lat_deg},
                         {"lon_deg", s.where.lon_deg},
                         {"height_m", s.where.height_m},
                         {"decimal_year", s.year},
                         {"declination_deg", e.declination_deg},
                         {"dip_deg", e.dip_deg},
                         {"total_nt", e.total_nt},
                         {"horizontal_nt", e.horizontal_nt},
                         {"vertical_nt", e.down_nt},
                         {"north_nt", e.north_nt},
                         {"east_nt", e.east_nt},
                         {"declination_deg_per_year", e.declination_deg_per_year},
                         {"dip_deg_per_year", e.dip_deg_per_year},
                         {"total_nt_per_year", e.total_nt_per_year},
                         {"horizontal_nt_per_year", e.horizontal_nt_per_year},
                         {"vertical_nt_per_year", e.down_nt_per_year},
                         {"north_nt_per_year", e.north_nt_per_year},
                         {"east_nt_per_year", e.east_nt_per_year}};
  std::cout << j.dump(2) << "\n";
}

void print_field_text(const SiteField& s) {
  const MagneticElements& e = s.field;
  std::cout << fmt::format("{} at lat {} deg, lon {} deg, {} m above the WGS84 ellipsoid, {:.4f}\n",
                           magnetic_model_info().name, s.where.lat_deg, s.where.lon_deg, s.where.height_m, s.year);
  std::cout << fmt::format("{:<12} {:>12} {:>16}\n", "", "value", "change per year");
  std::cout << fmt::format("{:<12} {:>8.2f} deg {:>12.2f} deg\n", "declination", e.declination_deg,
                           e.declination_deg_per_year);
  std::cout << fmt::format("{:<12} {:>8.2f} deg {:>12.2f} deg\n", "dip", e.dip_deg, e.dip_deg_per_year);
  std::cout << fmt::format("{:<12} {:>9.1f} nT {:>13.1f} nT\n", "total", e.total_nt, e.total_nt_per_year);
  std::cout << fmt::format("{:<12} {:>9.1f} nT {:>13.1f} nT\n", "horizontal", e.horizontal_nt,
                           e.horizontal_nt_per_year);
  std::cout << fmt::format("{:<12} {:>9.1f} nT {:>13.1f} nT\n", "vertical", e.down_nt, e.down_nt_per_year);
  std::cout << fmt::format("{:<12} {:>9.1f} nT {:>13.1f} nT\n", "north", e.north_nt, e.north_nt_per_year);
  std::cout << fmt::format("{:<12} {:>9.1f} nT {:>13.1f} nT\n", "east", e.east_nt, e.east_nt_per_year);
  std::cout << "vertical is positive down; declination east of true north positive; dip below the horizontal "
               "positive\n";
}
}  // namespace

void add_field(CLI::App& app, OutputScope& /*outputs*/) {
  auto o = std::make_shared<FieldOptions>();
  auto* cmd = app.add_subcommand("field", "The expected geomagnetic field (WMM2025) at a place and a date");
  add_site_flags(*cmd, o->site, true);
  cmd->add_flag("--json", o->json,
                "print {\"declination_deg\",\"dip_deg\",\"total_nt\",\"horizontal_nt\",\"vertical_nt\",...} as JSON");
  cmd->footer(
      "The World Magnetic Model 2025 (NOAA/BGS), valid 2025.0 to 2030.0 and -1 km to 850 km; outside, an error "
      "unless --allow-outside-model. docs/survey.md.");
  cmd->callback([o] {
    const SiteField s = site_field(o->site);
    if (o->json)
      print_field_json(s);
    else
      print_field_text(s);
  });
}

}  // namespace plumb::cli
