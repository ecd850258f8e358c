// plumb/io/well_log.hpp - a log (a samples CSV or a LAS well log) read as rows
// under named columns and written back, with computed columns appended, as
// CSV or LAS. `plumb angles` and `plumb correct` read and write through it;
// the workflow: docs/logging.md, the LAS format as plumb reads it: docs/las.md.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/axes.hpp>
#include <plumb/io/las.hpp>
#include <plumb/io/row_source.hpp>

namespace plumb {

enum class LogFormat { csv, las };

/// "csv" or "las" (ParameterError "format" otherwise).
LogFormat parse_log_format(std::string_view text);
/// The format a file name says (".las" / ".csv", any case), if it says one.
std::optional<LogFormat> log_format_of_name(std::string_view path);
/// The format of a text by its content: LAS when its first line that is not
/// blank and not a '#' comment starts with '~' (after a byte-order mark).
LogFormat log_format_of_text(std::string_view head);

/// What a triad curve's unit means: its kind's unit that it is written in,
/// and the factor to SI (m/s^2 or T).
struct TriadUnit {
  std::string name;    ///< canonical spelling: "m/s2", "ft/s2", "g", "mg", "nT", "uT", "mT", "G", "mG"
  double to_si = 1.0;  ///< value * to_si is in m/s^2 (accelerometer) or T (magnetometer)
};

/// The unit a LAS curve's unit text means for an accelerometer
/// (`magnetic` false) or a magnetometer (true), ASCII case-insensitive
/// ("M/S2", "m/s^2", "G" = standard gravity for an accelerometer, gauss for a
/// magnetometer, "gamma" = nT, "µT" = uT). nullopt when it is neither.
std::optional<TriadUnit> parse_triad_unit(std::string_view text, bool magnetic);

/// The LAS mnemonics plumb looks for, channel by channel (gx..bz), when no
/// mapping names the channel: the first is the channel's own name.
extern const std::array<std::vector<std::string_view>, 6> default_curve_mnemonics;

/// The rows of a LAS file as a RowSource: columns are the curves
/// (mnemonics, case-insensitive), a row is one depth step with its values as
/// written, its line the step's first line in the file; a value equal to the
/// file's NULL is_null(). unit_factor() brings the curves of a triad into its
/// first channel's unit once set_triads() has checked their units. The rows
/// come from a whole LasFile (read_las) or, one depth step at a time, from a
/// LasReader (the memory then does not grow with the file's length).
class LasRows final : public RowSource {
 public:
  /// Reads the depth steps from `reader` (whose stream must outlive this).
  explicit LasRows(LasReader reader);
  /// Reads the depth steps from `in`, which it keeps (an in-memory log).
  LasRows(std::unique_ptr<std::istream> in, std::string file);

  /// The file's header (the curves without texts: the rows are streamed).
  const LasFile& las() const noexcept { return reader_.header(); }
  const std::string& file() const noexcept override { return las().file; }
  const std::vector<std::string>& header() const noexcept override { return header_; }
  /// The ~C section's line.
  std::size_t header_line() const noexcept override { return header_line_; }
  std::optional<std::size_t> find(std::string_view mnemonic) const override;
  bool next(csv::Row& row) override;
  /// The next depth step as the reader gives it (LasReader::next): its
  /// value texts, valid until the next call, and its line; false at the
  /// end. next() is this with the texts copied into the row.
  bool next_values(std::vector<std::string_view>& values, std::size_t& line);
  double number(const csv::Row& row, std::size_t col) const override;
  bool is_null(const csv::Row& row, std::size_t col) const override;
  /// True when `text` is the file's NULL value (as a number: -999.250 is -999.25).
  bool is_null_text(std::string_view text) const;
  /// is_null_text of a text whose number the caller has read
  /// (parse_las_number of it: `number`).
  bool is_null_number(std::optional<double> number) const { return number && null_ && *number == *null_; }
  double unit_factor(std::size_t col) const override;
  /// The index curve.
  std::vector<std::size_t> mean_columns() const override { return {0}; }

  /// The ~C line of curve `col`.
  std::size_t curve_line(std::size_t col) const;
  /// Resolves the units of the triad curves that `axes` names
  /// (parse_triad_unit; the magnetometer's when all three of its curves are
  /// present): every unit must be one of its kind, or all three of a triad
  /// empty; curves of a triad in different units are converted to its first
  /// channel's unit (unit_factor). DataError at the curve's ~C line otherwise.
  struct Units {
    std::string gravity_text, magnetic_text;     ///< the first channel's unit as written
    std::optional<TriadUnit> gravity, magnetic;  ///< nullopt: not given (or no magnetometer)
    /// One line per curve in another unit than its triad's first curve, which
    /// is converted to that unit ("curve ACCX is in g, converted to m/s2 ..."):
    /// a unit that may be a mistake, for a warning.
    std::vector<std::string> converted;
  };
  Units set_triads(const AxisMap& axes);

  /// The depth steps read so far (all of them once next() has returned false).
  std::size_t input_rows() const noexcept { return reader_.rows(); }
  /// The reader's warnings (STRT/STOP/STEP against the index), complete once
  /// next() has returned false.
  const std::vector<std::string>& warnings() const noexcept { return reader_.warnings(); }

 private:
  void init();
  std::unique_ptr<std::istream> owned_;  ///< the stream of the second constructor
  LasReader reader_;
  std::vector<std::string_view> values_;  ///< the reader's current depth step
  std::vector<std::string> header_;
  std::size_t header_line_ = 0;
  std::vector<double> factor_;
  std::optional<std::pair<std::size_t, bool>> null_digits_;  ///< NULL's integer digits and sign
  std::optional<double> null_;                               ///< the file's NULL value
};

/// Completes `axes` for a LAS file: each channel that the mapping did not
/// name (AxisMap::given) takes the one curve of default_curve_mnemonics[k]
/// (its own name first) that the file holds (DataError at the ~C line naming
/// both when it holds two: GX and ACCX are ambiguous). Channels it finds no curve for keep
/// their name (FrameReader then says what is missing).
AxisMap resolve_las_curves(const LasRows& rows, const AxisMap& axes);

/// A warning when a log's median |G| is not within a factor 2 of 1 g, or its
/// median |B| not between 10 and 100 uT, in the units the file gives (no
/// check for a unit not given); nullopt when both are plausible.
std::optional<std::string> implausible_magnitudes(const LasRows::Units& units, double median_g,
                                                  std::optional<double> median_b);

/// A computed column: its CSV name, and its LAS mnemonic, unit and
/// description. A flags column (`flag_words` set) holds a bit set: CSV
/// writes its words, LAS the number.
struct LogColumn {
  std::string csv_name;
  std::string mnemonic;
  std::string unit;
  std::string description;
  std::function<std::string(unsigned)> flag_words = {};
  std::vector<std::string> legend = {};  ///< lines that say what the values mean (LAS: in ~O)
};

/// The values of one output row's computed columns: texts (empty = no
/// value), and the bits of the flags column if there is one.
struct LogValues {
  std::vector<std::string> text;  ///< one per LogColumn; the flags column's is ignored
  unsigned flags = 0;
  std::size_t line = 0;  ///< the input line of the row (for errors)
};

/// Writes an output log: the input's columns (their texts as the frame
/// holds them) and the computed columns. Rows are held until the header is
/// closed (close_header(), or finish()), so that notes about the first rows
/// still reach the header; then CSV streams row by row, and so does LAS when
/// every input row is an output row unchanged (`same_rows`): otherwise a LAS
/// output is held whole and written at finish(), its STRT/STOP/STEP set
/// from the rows written.
class LogWriter {
 public:
  virtual ~LogWriter() = default;
  /// A note about the run: a '#' line in CSV, a ~O line in LAS. Only before
  /// the header is closed (std::logic_error after).
  void note(const std::string& text);
  /// One output row: the input fields (`inserted` columns after them, e.g.
  /// the row count of an averaged frame) and the computed values.
  void row(const std::vector<std::string>& fields, const LogValues& values);
  /// Writes the header and the rows held so far.
  void close_header();
  bool header_closed() const noexcept { return closed_; }
  /// Closes the header, writes what is held and flushes. ParameterError /
  /// DataError on failure.
  void finish();
  /// Once the header is closed: the rows written so far passed on to the
  /// stream (a live run's each row, as soon as it is complete), except those
  /// of a LAS output held whole (its ~W needs the last row). Nothing before.
  void flush();

 protected:
  std::vector<std::string> notes_;

 private:
  virtual void write_header() = 0;
  virtual void write_row(const std::vector<std::string>& fields, const LogValues& values) = 0;
  virtual void write_end() = 0;
  virtual void write_buffered() = 0;
  struct Held {
    std::vector<std::string> fields;
    LogValues values;
  };
  std::vector<Held> held_;
  bool closed_ = false;
};

/// A writer for `format` on `out`, for rows read from `source` (a
/// csv::Reader or LasRows), with `inserted` columns after the input's (CSV
/// names / LAS mnemonics of LogColumn, no flags) and `computed` after those;
/// `same_rows`: each output row is an input row with its text unchanged.
/// A LAS output from a CSV names its index DEPT (from `md`), TIME (from `t`)
/// or INDEX (1, 2, ...), and writes a non-numeric column as codes with their
/// table in ~O. A computed mnemonic that the input already holds is a
/// DataError at its ~C line. The output's NULL is the input's when it lies
/// below every value plumb computes (< -90); otherwise (no NULL, NULL 0, ...)
/// it is -999.25, the input's NULL values are written as -999.25, a ~O line
/// says so, and an input value equal to -999.25 is a DataError at its line
/// (it would read back as NULL).
std::unique_ptr<LogWriter> make_log_writer(LogFormat format, std::ostream& out, const RowSource& source,
                                           std::vector<LogColumn> inserted, std::vector<LogColumn> computed,
                                           bool same_rows);

}  // namespace plumb
