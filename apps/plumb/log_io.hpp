// apps/plumb/log_io.hpp - the input and output logs of `angles` and
// `correct`: CSV or LAS by --input-format / --format, the file's extension or
// its content; the triad curves by --curves / --axes or the default
// mnemonics; the notes and warnings printed on stderr (docs/logging.md).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/qc.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/well_log.hpp>

#include "io/frame_text.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

/// The options every log command shares.
struct LogOptions {
  std::string input, output = "-", input_format, format, axes, curves;
  std::string suffix;                 ///< appended to every LAS mnemonic plumb writes
  int digits = default_angle_digits;  ///< --digits: decimals of the angles written
  unsigned threads = 0;               ///< --threads; 0: the machine's hardware threads
  FrameQc qc;                         ///< --b-total, --dip and the tolerances (plumb/core/qc.hpp)
  std::string g_total;                ///< --g-total: a number, or "stand" (correct: the table's stand |G|)
};

/// Adds input, -o, --input-format, --format, --axes, --curves, --suffix,
/// --digits, --threads and the QC options --g-total, --b-total, --dip,
/// --g-tol, --b-tol, --dip-tol.
void add_log_options(CLI::App& cmd, LogOptions& o);

/// An opened input log: its rows (a csv::Reader or a LasRows), the triads'
/// columns and their units.
struct LogInput {
  std::unique_ptr<Input> csv_file;  ///< the file the reader reads (CSV or LAS)
  std::unique_ptr<RowSource> rows;
  LogFormat format = LogFormat::csv;
  AxisMap axes;
  LasRows::Units units;  ///< LAS: the triads' units; CSV: none given
  /// stderr lines ("plumb: note: ...", "plumb: warning: ...") printed by
  /// print_messages() once the output is written: an error stays one line.
  std::vector<std::string> messages;
  std::unique_ptr<std::streambuf> sniffed_buf;  ///< standard input looked into (open_log)
  std::unique_ptr<std::istream> sniffed;
  std::istream* stream = nullptr;  ///< what the rows are read from
};

/// Prints a LAS input's warnings (known once its rows are read), then
/// in.messages, on stderr.
void print_messages(const LogInput& in);

/// Opens o.input; keeps, for LAS, the curves used in `messages`. Standard
/// input is LAS when its first line that is not blank or a comment starts
/// with '~' (the lines read to see it are read again by the CSV reader).
LogInput open_log(const LogOptions& o);

/// Adds --average N|auto.
void add_average_option(CLI::App& cmd, std::string& average);
/// --average: "auto" (nullopt: AutoAverage) or a whole number.
std::optional<std::size_t> parse_average(const std::string& text);
/// Frames of `average` rows, or by AutoAverage when nullopt.
FrameReader open_frames(RowSource& rows, const AxisMap& axes, std::optional<std::size_t> average);
/// Notes the --average auto rule in the output and on stderr.
void note_auto_average(LogInput& in, LogWriter& out);

/// The output's format: --format, else the output's extension, else the input's.
LogFormat output_format(const LogOptions& o, LogFormat input);

/// The writer of the output (make_log_writer), with --suffix applied to the
/// mnemonics of `inserted` and `computed`; a clash with an input curve says
/// to use --suffix.
std::unique_ptr<LogWriter> open_log_writer(const LogOptions& o, const LogInput& in, std::ostream& out,
                                           std::vector<LogColumn> inserted, std::vector<LogColumn> computed,
                                           bool same_rows);

/// inc_deg/INC .. dip_deg/DIP, with GTOT and BTOT in the triads' units.
std::vector<LogColumn> station_columns(const LasRows::Units& units);
/// A flags column: words in CSV (`none` when no bit is set), the number in LAS.
LogColumn flags_column(const std::string& none);

/// The computed columns' texts of frame i of `b` (write_frame_text)
/// appended to `text`, one per column (the flags' place holds their words).
void append_frame_text(std::vector<std::string>& text, const AnglesBlock& b, std::size_t i,
                       const FrameTextFormat& format, const FlagWords& words);
/// The angles of `frame` (with a corrector, its correction too) and its QC
/// flags in results[0]: the block kernel on a block of one, as the block
/// path computes it. A G or B whose magnitude overflows is a DataError at the
/// frame's line (FrameReader::check_magnitudes).
void compute_frame(const Frame& frame, const Corrector* corrector, const FrameQc& qc, const FrameReader& frames,
                   TriadBlock& block, AnglesBlock& results);

/// The QC expectations of a run (plumb/core/qc.hpp): o.qc with |G| from
/// --g-total, a number or `stand`: the table's stand |G| (`table`, for
/// correct; a UsageError without one, a DataError naming the table when it
/// records none or the input when a LAS log's gravity unit makes it
/// implausible); validated (ParameterError, named by its flag). Notes the
/// expectations in the output when there are any.
FrameQc resolve_qc(const LogOptions& o, const CalibrationTable* table, const std::string& table_file, LogInput& in,
                   LogWriter& out);
/// Text of an optional angle in radians, in [0, 360) deg (empty when absent).
std::string angle_field(const std::optional<double>& rad, int digits);

/// The number of threads --threads asks for (the machine's when not given).
unsigned thread_count(const LogOptions& o);
/// True when the rows go through correct_csv_blocks: a CSV in and out, one
/// row per frame, nothing smoothed.
bool block_path(const LogOptions& o, const LogInput& in, std::optional<std::size_t> average, std::size_t smooth);
/// The rows of a CSV input through correct_csv_blocks after the writer's
/// header (closed and written here) into `out`, each block's write checked
/// (AtomicOutput::check_writes: a full disk stops the run with the system's
/// reason); a file without data rows is a DataError at its header line.
void write_csv_blocks(const LogOptions& o, LogInput& in, LogWriter& writer, AtomicOutput& out,
                      const FrameReader& frames, const Corrector* corrector, const FrameQc& qc,
                      const FrameTextFormat& format, const FlagWords& words);

/// Checks the magnitudes against the units (LAS only; implausible_magnitudes)
/// on the first `rows` frames (or all, when fewer), warns on stderr and in an
/// output note, then closes the output's header (at once for a CSV input).
class MagnitudeCheck {
 public:
  static constexpr std::size_t rows = 1000;
  /// |G| and |B| of a frame (|B| NaN when it has none).
  void add(double g_total, double b_total, LogInput& in, LogWriter& out);
  void finish(LogInput& in, LogWriter& out);

 private:
  std::vector<double> g_, b_;
  bool done_ = false;
};

/// The notes a run writes: the axis mapping (when not the identity).
void note_axes(const LogInput& in, LogWriter& out);

}  // namespace plumb::cli
