#include <fmt/format.h>

#include <memory>
#include <sstream>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/survey_file.hpp>

#include "core/ascii_text.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb {

namespace {

// The columns the path adds, in order (docs/formats.md). `length`: the
// unit is the depth's.
struct SurveyColumn {
  const char* csv_name;
  const char* mnemonic;
  const char* unit;  // "" : the depth's unit
  const char* description;
};
constexpr SurveyColumn kSurveyColumns[] = {
    {"tvd", "TVD", "", "true vertical depth (minimum curvature)"},
    {"north", "NORTH", "", "north displacement"},
    {"east", "EAST", "", "east displacement"},
    {"dls_deg_30m", "DLS", "deg/30m", "dogleg severity over the interval above"},
    {"dls_deg_100ft", "DLS_FT", "deg/100ft", "dogleg severity over the interval above"},
    {"vs", "VS", "", "vertical section"},
    {"closure", "CLOS", "", "closure distance from the start"},
    {"closure_azi_deg", "CLOS_AZI", "deg", "closure direction"},
};

// The stations' columns by the log's kind: CSV names, LAS mnemonics.
struct AngleNames {
  const char *inc, *azi, *azi_true;
};
constexpr AngleNames kCsvRaw{"inc_deg", "azi_deg", "azi_true_deg"};
constexpr AngleNames kCsvCorrected{"inc_corr_deg", "azi_corr_deg", "azi_corr_true_deg"};
constexpr AngleNames kLasRaw{"INC", "AZI", "AZI_T"};
constexpr AngleNames kLasCorrected{"INC_C", "AZI_C", "AZI_C_T"};

// The depth unit of a LAS index curve, in metres (nullopt: not a length
// plumb knows).
std::optional<double> las_depth_unit(std::string_view unit) {
  unit = ascii::trim_blanks(unit);
  if (ascii::iequal(unit, "M") || ascii::iequal(unit, "METER") || ascii::iequal(unit, "METERS") ||
      ascii::iequal(unit, "METRES"))
    return 1.0;
  if (ascii::iequal(unit, "F") || ascii::iequal(unit, "FT") || ascii::iequal(unit, "FEET")) return 0.3048;
  return std::nullopt;
}

// Four decimals, and no "-0.0000" for a value that rounds to 0.
std::string format_length(double v) { return fmt::format("{:.4f}", std::abs(v) < 5e-5 ? 0.0 : v); }

// What the run used: the columns read, the depth unit.
struct SurveyRunInfo {
  std::string inc_column, azi_column, md_column;
  double md_unit_m = 1;
};

struct OpenedLog {
  std::unique_ptr<std::istringstream> stream;
  std::unique_ptr<RowSource> rows;
  LogFormat format = LogFormat::csv;
};

OpenedLog open_survey_log(const SurveyJob& job) {
  Input in(job.input);
  OpenedLog log;
  std::string text = read_whole(in.stream(), in.name());
  log.format = job.input_format                                    ? *job.input_format
               : job.input != "-" && log_format_of_name(job.input) ? *log_format_of_name(job.input)
                                                                   : log_format_of_text(text);
  log.stream = std::make_unique<std::istringstream>(std::move(text));
  if (log.format == LogFormat::csv)
    log.rows = std::make_unique<csv::Reader>(*log.stream, in.name());
  else
    log.rows = std::make_unique<LasRows>(LasReader(*log.stream, in.name()));
  return log;
}

}  // namespace

void run_survey(const SurveyJob& job, OutputScope& outputs) {
  OpenedLog log = open_survey_log(job);
  RowSource& rows = *log.rows;
  const auto* las = dynamic_cast<const LasRows*>(log.rows.get());
  SurveyRunInfo info;

  // The depth: CSV md, the LAS index curve.
  std::size_t md_col = 0;
  if (las) {
    info.md_column = rows.header().at(0);
    const std::string& unit = las->las().curves.at(0).unit;
    const auto known = las_depth_unit(unit);
    if (!job.md_unit_m && !known)
      rows.fail(las->curve_line(0), fmt::format("the index curve {} is in '{}', not a length plumb knows (M, F, FT): "
                                                "give --md-unit",
                                                info.md_column, unit));
    info.md_unit_m = job.md_unit_m.value_or(known.value_or(1.0));
  } else {
    md_col = rows.require("md");
    info.md_column = "md";
    info.md_unit_m = job.md_unit_m.value_or(1.0);
  }

  // The angles' columns.
  const AngleNames& raw = las ? kLasRaw : kCsvRaw;
  const AngleNames& corrected = las ? kLasCorrected : kCsvCorrected;
  const bool has_corrected = rows.find(corrected.inc) && rows.find(corrected.azi);
  const bool use_corrected =
      job.angles == SurveyAngles::corrected || (job.angles == SurveyAngles::automatic && has_corrected);
  const AngleNames& names = use_corrected ? corrected : raw;
  const std::size_t inc_col = rows.require(names.inc);
  std::size_t azi_col = 0;
  bool add_declination = false;
  if (job.azimuth == SurveyAzimuth::true_north && rows.find(names.azi_true)) {
    azi_col = *rows.find(names.azi_true);
  } else {
    azi_col = rows.require(names.azi);
    if (job.azimuth == SurveyAzimuth::true_north) {
      if (!job.declination_deg)
        throw UsageError(
            fmt::format("--azimuth true: {} has no column {}: give the declination (--declination, or "
                        "--lat, --lon and --date for the WMM2025 field)",
                        rows.file(), names.azi_true));
      add_declination = true;
    }
  }
  info.inc_column = rows.header()[inc_col];
  info.azi_column = rows.header()[azi_col];

  // Every station, checked at its line.
  std::vector<SurveyStation> stations;
  std::vector<csv::Row> kept;
  csv::Row row;
  auto value = [&](std::size_t col) -> std::optional<double> {
    if (ascii::trim_blanks(row.fields[col]).empty() || rows.is_null(row, col)) return std::nullopt;
    return rows.number(row, col);
  };
  while (rows.next(row)) {
    SurveyStation s;
    const auto md = value(md_col);
    const auto inc = value(inc_col);
    if (!md) rows.fail(row.line, fmt::format("no measured depth ({} is empty)", info.md_column));
    if (!inc) rows.fail(row.line, fmt::format("no inclination ({} is empty)", info.inc_column));
    s.md = *md;
    s.inc_deg = *inc;
    s.azi_deg = value(azi_col);
    if (s.azi_deg && add_declination) *s.azi_deg += *job.declination_deg;
    const std::string problem = station_problem(stations.empty() ? nullptr : &stations.back(), s);
    if (!problem.empty()) rows.fail(row.line, problem);
    stations.push_back(s);
    kept.push_back(row);
  }
  if (stations.empty()) rows.fail(rows.header_line(), "no stations: the log has no data rows");

  SurveyOptions options = job.options;
  options.md_unit_m = info.md_unit_m;
  const std::vector<StationPosition> path = minimum_curvature(stations, options);

  // The output: the input's rows, the path's columns after them.
  const std::string length_unit = las ? las->las().curves.at(0).unit : std::string(info.md_unit_m == 1.0 ? "m" : "ft");
  std::vector<LogColumn> columns;
  for (const SurveyColumn& c : kSurveyColumns)
    columns.push_back({c.csv_name, c.mnemonic, *c.unit ? std::string(c.unit) : length_unit, c.description});
  const LogFormat out_format = job.output_format                                     ? *job.output_format
                               : job.output != "-" && log_format_of_name(job.output) ? *log_format_of_name(job.output)
                                                                                     : log.format;
  AtomicOutput out(job.output, outputs);
  auto writer = make_log_writer(out_format, out.stream(), rows, {}, std::move(columns), true);
  writer->note(fmt::format(
      "survey: minimum curvature from {}, {}, {}{}; depth unit {} m; start N {} E {} TVD {}; "
      "vertical section azimuth {} deg",
      info.md_column, info.inc_column, info.azi_column,
      add_declination ? fmt::format(" + declination {:.2f} deg", *job.declination_deg) : "", info.md_unit_m,
      options.start_north, options.start_east, options.start_tvd.value_or(stations[0].md), options.vs_azimuth_deg));
  for (std::size_t k = 0; k < path.size(); ++k) {
    const StationPosition& p = path[k];
    LogValues v;
    v.line = kept[k].line;
    v.text = {format_length(p.tvd),
              format_length(p.north),
              format_length(p.east),
              fmt::format("{:.4f}", p.dls_deg_per_30m),
              fmt::format("{:.4f}", p.dls_deg_per_100ft),
              format_length(p.vs),
              format_length(p.closure),
              p.closure_azi_deg ? fmt::format("{:.4f}", *p.closure_azi_deg) : std::string()};
    writer->row(kept[k].fields, v);
  }
  writer->finish();
  out.commit();
}

}  // namespace plumb
