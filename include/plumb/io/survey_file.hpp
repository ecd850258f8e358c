// plumb/io/survey_file.hpp - `plumb survey`: the stations of a CSV or LAS log
// (measured depth, inclination, azimuth; the corrected angles of `plumb
// correct` when present) read, the minimum curvature path computed
// (plumb/core/survey.hpp) and the log written back with the path's columns
// appended, as CSV or LAS (docs/survey.md, docs/formats.md).
#pragma once
#include <optional>
#include <string>

#include <plumb/core/survey.hpp>
#include <plumb/io/well_log.hpp>

namespace plumb {

class OutputScope;

/// Which angle columns are the stations': the corrected ones (inc_corr_deg,
/// azi_corr_deg; LAS INC_C, AZI_C), the raw ones (inc_deg, azi_deg; INC,
/// AZI), or the corrected when the log has them (automatic).
enum class SurveyAngles { automatic, corrected, raw };

/// The azimuth the path is computed in: the column as given (magnetic), or
/// referenced to true north (the log's true azimuth column, azi_true_deg /
/// azi_corr_true_deg, LAS AZI_T / AZI_C_T, when it has one; else the chosen
/// column plus `declination_deg`).
enum class SurveyAzimuth { magnetic, true_north };

struct SurveyJob {
  std::string input, output;  ///< "-": standard input / output
  std::optional<LogFormat> input_format, output_format;
  SurveyAngles angles = SurveyAngles::automatic;
  SurveyAzimuth azimuth = SurveyAzimuth::magnetic;
  std::optional<double> declination_deg;  ///< added to a magnetic column for true_north
  /// The depth unit in metres; nullopt: a LAS index's unit (M, F or FT),
  /// else metres.
  std::optional<double> md_unit_m;
  SurveyOptions options;  ///< md_unit_m there is set from the above
};

/// Reads job.input (the format: input_format, else the name's extension, else
/// the content), computes the path and writes job.output whole or not at all
/// (the format: output_format, else the output name's extension, else the
/// input's). The output is the input's columns, then tvd, north, east,
/// dls_deg_30m, dls_deg_100ft, vs, closure, closure_azi_deg (LAS TVD, NORTH,
/// EAST, DLS, DLS_FT, VS, CLOS, CLOS_AZI), one row per input row. DataError
/// at the line of a station that station_problem refuses, of a missing or
/// NULL value, or of a missing column; UsageError when true north is asked
/// of a log with no true azimuth and no declination is given.
void run_survey(const SurveyJob& job, OutputScope& outputs);

}  // namespace plumb
