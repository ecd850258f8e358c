// plumb survey STATIONS.csv|.las [-o SURVEY.csv|.las] [--use corrected|raw]
//   [--azimuth magnetic|true] [--declination DEG | --lat --lon --date]
//   [--vs-azimuth DEG] [--start N,E,TVD] [--md-unit m|ft]
// The well's path from its stations by minimum curvature
// (plumb/io/survey_file.hpp, docs/survey.md).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include <plumb/core/error.hpp>
#include <plumb/io/survey_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "io/input_file.hpp"
#include "site_flags.hpp"

namespace plumb::cli {

namespace {
struct SurveyFlags {
  std::string input, output = "-", input_format, format, use, azimuth = "magnetic", start, md_unit;
  std::optional<double> declination_deg;
  double vs_azimuth_deg = 0;
  SiteFlags site;
};

std::optional<LogFormat> survey_format(const std::string& text) {
  return text.empty() ? std::nullopt : std::optional<LogFormat>(parse_log_format(text));
}

SurveyJob survey_job(const SurveyFlags& f) {
  SurveyJob job;
  job.input = f.input;
  job.output = f.output;
  job.input_format = survey_format(f.input_format);
  job.output_format = survey_format(f.format);
  job.angles = f.use == "corrected" ? SurveyAngles::corrected
               : f.use == "raw"     ? SurveyAngles::raw
                                    : SurveyAngles::automatic;
  job.azimuth = f.azimuth == "true" ? SurveyAzimuth::true_north : SurveyAzimuth::magnetic;
  if (f.declination_deg && f.site.given()) throw UsageError("give --declination or --lat/--lon/--date, not both");
  if (f.declination_deg) job.declination_deg = *f.declination_deg;
  if (f.site.given()) job.declination_deg = site_field(f.site).field.declination_deg;
  if (job.declination_deg && job.azimuth != SurveyAzimuth::true_north)
    throw UsageError("a declination (--declination, --lat/--lon/--date) is for --azimuth true");
  if (!f.md_unit.empty()) job.md_unit_m = f.md_unit == "ft" ? 0.3048 : 1.0;
  if (!f.start.empty()) {
    const Vec3<double> s = parse_triple("--start", f.start);
    job.options.start_north = s.x;
    job.options.start_east = s.y;
    job.options.start_tvd = s.z;
  }
  job.options.vs_azimuth_deg = f.vs_azimuth_deg;
  return job;
}
}  // namespace

void add_survey(CLI::App& app, OutputScope& outputs) {
  auto f = std::make_shared<SurveyFlags>();
  auto* cmd = app.add_subcommand("survey",
                                 "The well's path (TVD, north, east, dogleg) from its stations by minimum "
                                 "curvature");
  input_file(cmd->add_option("input", f->input,
                             "stations: CSV (md,inc_deg,azi_deg, or correct's output) or LAS (the index, INC, AZI or "
                             "INC_C, AZI_C); - for stdin"))
      ->required();
  output_file(cmd->add_option("-o,--output", f->output, "output CSV or LAS; - for stdout"))->capture_default_str();
  cmd->add_option("--input-format", f->input_format,
                  "las or csv (default: by the input's extension, .las or .csv; else by its content)")
      ->check(CLI::IsMember({"las", "csv"}));
  cmd->add_option("--format", f->format,
                  "output format, las or csv (default: by the output's extension, else the input's)")
      ->check(CLI::IsMember({"las", "csv"}));
  cmd->add_option("--use", f->use,
                  "the stations' angles: corrected (inc_corr_deg, azi_corr_deg; LAS INC_C, AZI_C) or raw (inc_deg, "
                  "azi_deg; INC, AZI); default: corrected when the log has them")
      ->check(CLI::IsMember({"corrected", "raw"}));
  cmd->add_option("--azimuth", f->azimuth,
                  "the path's north: magnetic (the azimuth column as given) or true (the log's true azimuth column, "
                  "azi_true_deg / AZI_T, else the azimuth plus the declination)")
      ->check(CLI::IsMember({"magnetic", "true"}))
      ->capture_default_str();
  cmd->add_option("--declination", f->declination_deg,
                  "magnetic declination, deg, east positive, added to the azimuth for --azimuth true");
  add_site_flags(*cmd, f->site, false);
  cmd->add_option("--vs-azimuth", f->vs_azimuth_deg, "direction of the vertical section, deg")->capture_default_str();
  cmd->add_option("--start", f->start,
                  "position of the first station N,E,TVD in the depth's unit (default 0,0 and its measured depth)");
  cmd->add_option("--md-unit", f->md_unit,
                  "the depth's unit, m or ft, for the dogleg severities (default: a LAS index's unit, else m)")
      ->check(CLI::IsMember({"m", "ft"}));
  cmd->footer(
      "Output: the input's columns, then tvd,north,east (the depth's unit),dls_deg_30m,dls_deg_100ft,vs,closure,"
      "closure_azi_deg (LAS TVD, NORTH, EAST, DLS, DLS_FT, VS, CLOS, CLOS_AZI); one row per station. Stations in "
      "increasing depth, inclination in [0, 180]; a vertical station (inclination 0) may have no azimuth. "
      "docs/survey.md.");
  cmd->callback([f, &outputs] { naming_input_on_bad_alloc(f->input, [&] { run_survey(survey_job(*f), outputs); }); });
}

}  // namespace plumb::cli
