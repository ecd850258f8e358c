// apps/plumb/log_io.hpp - the options of `angles` and `correct`, the two
// commands that run the log pipeline (src/io/log_pipeline.hpp), and their
// translation from flags into its LogJob; the columns' help from the column
// table (plumb/io/log_columns.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/qc.hpp>
#include <plumb/core/toolface_conventions.hpp>

#include "io/frame_text.hpp"
#include "io/log_pipeline.hpp"
#include "site_flags.hpp"

namespace plumb::cli {

/// The options every log command shares.
struct LogOptions {
  std::string input, output = "-", input_format, format, axes, curves;
  std::string suffix;                            ///< appended to every LAS mnemonic plumb writes
  int digits = default_angle_digits;             ///< --digits: decimals of the angles written
  unsigned threads = 0;                          ///< --threads; 0: the machine's hardware threads
  FrameQc qc;                                    ///< --b-total, --dip and the tolerances (plumb/core/qc.hpp)
  std::string g_total;                           ///< --g-total: a number, or "stand" (correct: the table's stand |G|)
  std::string average = "1";                     ///< --average: a whole number, or "auto" (AutoAverage)
  double tf_switch_deg = default_tf_switch_deg;  ///< --tf-switch: tf_ref's MTF / GTF switch, deg
  std::string base;                              ///< --base BASE.json
  SiteFlags site;                                ///< --lat, --lon, --height, --date: the field at the well
  bool follow = false;                           ///< --follow: the input is a file still being written
  std::optional<double> until_idle_s;            ///< --until-idle: seconds without new bytes that end it
};

/// Adds input, -o, --input-format, --format, --axes, --curves, --suffix,
/// --digits, --threads, --average, --follow, --until-idle, the QC options
/// --g-total, --b-total, --dip, --g-tol, --b-tol, --dip-tol, --base and the
/// site's --lat, --lon, --height, --date, --allow-outside-model.
void add_log_options(CLI::App& cmd, LogOptions& o);

/// The job the options ask for (UsageError for a bad combination or text);
/// `table` is correct's, for --g-total stand (nullptr: angles).
LogJob log_job(const LogOptions& o, const CalibrationTable* table, const std::string& table_file);

/// The output columns of a command (`corrected`: correct's), for its help:
/// one line each, CSV name, LAS mnemonic, unit, when it is written.
std::string column_help(bool corrected);

}  // namespace plumb::cli
