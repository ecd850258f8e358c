// src/io/log_pipeline.hpp - the one pipeline of `plumb angles` and `plumb
// correct`: a log (CSV or LAS, a file or standard input) in, its frames
// (averaged or not) through the angle kernel (with a corrector, its
// correction too), QC flags, an optional moving mean, and the log out (CSV or
// LAS) with the columns of plumb/io/log_columns.hpp after the input's; the
// notes in the output's header, the notes and warnings on a message stream
// once the output is in place (docs/logging.md).
//
// One frame per row with CSV in and out goes through the threaded block path
// (src/io/csv_blocks.hpp); every other run frame by frame through the same
// kernel, writing the same bytes for the same rows.
#pragma once

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <plumb/core/base_calibration.hpp>
#include <plumb/core/axes.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/geomagnetic.hpp>
#include <plumb/core/qc.hpp>
#include <plumb/core/toolface_conventions.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/io/well_log.hpp>

#include "io/frame_text.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb {

/// |G| expected of the frames taken from a table's stand (correct
/// --g-total stand): its unit is the stand file's.
struct StandGTotal {
  const CalibrationTable* table = nullptr;
  std::string table_file;  ///< names the table in the note and in an error
};

/// The well's place and date and the geomagnetic field expected there
/// (plumb/core/geomagnetic.hpp).
struct WellSite {
  GeodeticPosition where;
  double year = 0;  ///< decimal year
  MagneticElements field;
};

/// One run: what to read and write, and how.
struct LogJob {
  std::string input = "-";                   ///< a file, or "-": standard input
  FollowOptions follow;                      ///< follow a file still being written (src/io/input_file.hpp)
  std::optional<LogFormat> input_format;     ///< nullopt: by the file's extension, else its content
  std::string output = "-";                  ///< a file, or "-": standard output
  std::optional<LogFormat> output_format;    ///< nullopt: by the output's extension, else the input's
  AxisMap axes;                              ///< the triads' columns or curves (AxisMap::given: named)
  std::string axes_option;                   ///< the option that named the mapping, for messages
  std::string suffix;                        ///< appended to the LAS mnemonic of every column added
  int digits = default_angle_digits;         ///< decimals of the angles written
  unsigned threads = 0;                      ///< block path threads; 0: the machine's
  std::optional<std::size_t> average = 1;    ///< rows per frame; nullopt: AutoAverage
  std::size_t smooth = 1;                    ///< frames of the moving mean of the corrected angles (odd)
  FrameQc qc;                                ///< the expectations given as numbers (validated here)
  std::optional<StandGTotal> g_total_stand;  ///< |G| from a table's stand instead of qc.g_total
  /// The well's site: the QC's expected dip (and |B|, in a LAS log's
  /// magnetometer unit) where qc gives none, and the true azimuths
  /// (azi_true_deg, azi_corr_true_deg); nullopt: none.
  std::optional<WellSite> site;
  const Corrector* corrector = nullptr;  ///< nullptr: the angles only
  /// With a corrector: the readings' noise, for the corrected angles' total
  /// standard uncertainty (inc_corr_sd_deg, ...); empty: none.
  FrameNoise noise;
  /// tf_ref's switch: the magnetic toolface below it, the gravity toolface
  /// at and above it, deg (plumb/core/toolface_conventions.hpp).
  std::optional<BaseCalibration> base;  ///< applied to every frame first (plumb base, docs/base.md)
  double tf_switch_deg = default_tf_switch_deg;
  std::string no_flags_word;  ///< the CSV flags' text for a frame without flags
  /// The command's notes in the output, after the axis mapping's.
  std::vector<std::string> notes;
  /// The command's stderr lines, after those about the input.
  std::vector<std::string> messages;
};

/// Runs `job`: the output held by `outputs` and committed when complete (no
/// partial output on an error: DataError, ParameterError, UsageError), then
/// the notes and warnings written to `messages` ("plumb: note: ...",
/// "plumb: warning: ...", one line each). A live run - an input that is not
/// a regular file, or one followed - writes an output that is not a regular
/// file (standard output, a pipe, a FIFO) as it goes: each output row as
/// soon as it is complete, flushed; the rows before an error are then out.
void run_log(const LogJob& job, OutputScope& outputs, std::ostream& messages);

/// The number of threads `threads` asks for (the machine's for 0), 1 to 64.
unsigned log_threads(unsigned threads);

}  // namespace plumb
