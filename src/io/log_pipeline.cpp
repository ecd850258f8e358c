#include "io/log_pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <memory>
#include <thread>
#include <utility>

#include <plumb/core/correction_flags.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/smoothing.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/log_columns.hpp>

#include "core/median.hpp"
#include "core/text_escape.hpp"
#include "io/csv_blocks.hpp"
#include "io/frame_compute.hpp"
#include "io/input_file.hpp"
#include "io/las_blocks.hpp"

namespace plumb {

unsigned log_threads(unsigned threads) {
  if (threads > 0) return std::min(threads, 64u);
  return std::clamp(std::thread::hardware_concurrency(), 1u, 64u);
}

namespace {

// ------------------------------------------------------------------ the input

// A stream of `prefix` then what `rest` holds: the input after the lines
// read from it to tell its format (the input is read once: a pipe cannot be
// read again).
class PrefixedBuffer final : public std::streambuf {
 public:
  PrefixedBuffer(std::string prefix, std::streambuf& rest) : prefix_(std::move(prefix)), rest_(rest) {
    setg(prefix_.data(), prefix_.data(), prefix_.data() + prefix_.size());
  }

 private:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    // What the input holds now, at least one byte (a live feed's line is
    // passed on as it comes); the end of the input when there is none.
    if (traits_type::eq_int_type(rest_.sgetc(), traits_type::eof())) return traits_type::eof();
    const std::streamsize held = std::max<std::streamsize>(rest_.in_avail(), 1);
    const std::streamsize n = rest_.sgetn(block_.data(), std::min(held, static_cast<std::streamsize>(block_.size())));
    // (block_ is on the heap: a PrefixedBuffer is a local of the commands,
    // and plumb runs in a 100 KiB stack, docs/cli.md.)
    if (n <= 0) return traits_type::eof();
    setg(block_.data(), block_.data(), block_.data() + n);
    return traits_type::to_int_type(block_[0]);
  }
  std::streamsize showmanyc() override { return rest_.in_avail(); }
  std::streamsize xsgetn(char* s, std::streamsize n) override {
    // The prefix, then the rest straight from the input (the blocks of the
    // threaded path are not copied twice).
    std::streamsize done = std::min<std::streamsize>(n, egptr() - gptr());
    std::memcpy(s, gptr(), static_cast<std::size_t>(std::max<std::streamsize>(done, 0)));
    gbump(static_cast<int>(done));
    if (done < n) done += rest_.sgetn(s + done, n - done);
    return done;
  }
  std::string prefix_;
  std::streambuf& rest_;
  std::vector<char> block_ = std::vector<char>(std::size_t{1} << 16);
};

// An opened input log: its rows (a csv::Reader or a LasRows), the triads'
// columns and their units.
struct LogInput {
  std::unique_ptr<Input> file;  // the file the reader reads (CSV or LAS), opened once
  std::unique_ptr<RowSource> rows;
  LogFormat format = LogFormat::csv;
  AxisMap axes;
  LasRows::Units units;  // LAS: the triads' units; CSV: none given
  // stderr lines written once the output is in place: an error stays one line.
  std::vector<std::string> messages;
  std::unique_ptr<std::streambuf> sniffed_buf;  // the input looked into
  std::unique_ptr<std::istream> sniffed;
  std::istream* stream = nullptr;  // what the rows are read from

  const LasRows* las() const noexcept { return dynamic_cast<const LasRows*>(rows.get()); }
};

// The input up to its first line that is not blank or a comment, into
// in.sniffed (whichever reader reads it then reads those lines again); the
// format those lines tell. Each line is looked at as soon as it has come:
// a live feed's format is known from its header line, without waiting for
// more.
LogFormat sniff_input(LogInput& in) {
  std::istream& from = in.file->stream();
  const std::string& name = in.file->name();
  std::string head, line;
  std::size_t line_no = 0;
  while (read_line_bounded(from, line)) {
    if (++line_no, line.size() > max_line_bytes) throw DataError(name, line_no, line_too_long());
    head += line;
    if (!from.eof()) head += '\n';  // the line end that was read (none after the input's last line)
    // a byte-order mark before the first line's text is not text (log_format_of_text skips it too)
    const std::size_t bom = line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
    // UTF-16 (a LAS file): its first bytes tell it, the rest is LAS's reader's
    if (line_no == 1 && (line.rfind("\xFF\xFE", 0) == 0 || line.rfind("\xFE\xFF", 0) == 0)) break;
    const auto first = line.find_first_not_of(" \t\r", bom);
    if (first != std::string::npos && line[first] != '#') break;
  }
  if (from.bad()) throw DataError(name, line_no, "read error");
  from.clear(from.rdstate() & ~(std::ios::eofbit | std::ios::failbit));
  const LogFormat format = log_format_of_text(head);
  in.sniffed_buf = std::make_unique<PrefixedBuffer>(std::move(head), *from.rdbuf());
  in.sniffed = std::make_unique<std::istream>(in.sniffed_buf.get());
  return format;
}

// The stream the reader reads: the input as sniffed, else the file.
std::istream& input_stream(LogInput& in) {
  in.stream = in.sniffed ? in.sniffed.get() : &in.file->stream();
  return *in.stream;
}

std::string input_name(const LogInput& in) { return in.file->name(); }

void open_csv(const LogJob& job, LogInput& in) {
  std::istream& stream = input_stream(in);
  auto reader = std::make_unique<csv::Reader>(stream, input_name(in));
  if (reader->header().size() == 1 && !reader->header()[0].empty() && reader->header()[0][0] == '~')
    reader->fail(reader->header_line(), "this is a LAS file, not a CSV: give --input-format las");
  for (std::size_t k = 0; k < 6; ++k)
    if (in.axes.given[k] && !reader->find(in.axes.channel[k].column))
      reader->fail(reader->header_line(), fmt::format("no column '{}' for {} (named by {})", in.axes.channel[k].column,
                                                      AxisMap::names[k], job.axes_option));
  in.rows = std::move(reader);
}

// "gx=GX [m/s2], ...": the curves the triads are read from.
std::string channel_note(const LogInput& in) {
  const auto& header = in.rows->header();
  std::string out;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto col = in.rows->find(in.axes.channel[k].column);
    if (!col) continue;
    const std::string& unit = in.las()->las().curves[*col].unit;
    if (!out.empty()) out += ", ";
    out += fmt::format("{}={}{} [{}]", AxisMap::names[k], in.axes.channel[k].sign < 0 ? "-" : "", header[*col],
                       unit.empty() ? "no unit" : unit);
  }
  return out;
}

// Every gravity channel must have its curve, and a magnetometer channel named
// by the mapping too (a misspelt name must not drop the azimuth).
void require_las_curves(const LogJob& job, const LasRows& rows, const AxisMap& axes) {
  for (std::size_t k = 0; k < 6; ++k) {
    if (rows.find(axes.channel[k].column) || (k >= 3 && !axes.given[k])) continue;
    std::string candidates, curves;
    for (std::string_view m : default_curve_mnemonics[k])
      candidates += (candidates.empty() ? "" : ", ") + std::string(m);
    for (const std::string& c : rows.header()) curves += (curves.empty() ? "" : " ") + c;
    rows.fail(rows.header_line(),
              axes.given[k]
                  ? fmt::format("no curve {} for {} in ~C (named by {}; its curves: {})", axes.channel[k].column,
                                AxisMap::names[k], job.axes_option, curves)
                  : fmt::format("no curve for {} (none of {}): name it with --curves {}=MNEMONIC (the curves: {})",
                                AxisMap::names[k], candidates, AxisMap::names[k], curves));
  }
}

// The depth steps are read as the frames need them: the reader's warnings
// are known at the end (write_messages).
void open_las(const LogJob& job, LogInput& in) {
  std::istream& stream = input_stream(in);
  auto rows = std::make_unique<LasRows>(LasReader(stream, input_name(in)));
  in.axes = resolve_las_curves(*rows, in.axes);
  require_las_curves(job, *rows, in.axes);
  in.units = rows->set_triads(in.axes);
  in.rows = std::move(rows);
  const std::string& file = in.rows->file();
  in.messages.push_back("plumb: note: " + file + ": " + channel_note(in));
  for (const std::string& c : in.units.converted) in.messages.push_back("plumb: warning: " + file + ": " + c);
  if (!in.units.gravity)
    in.messages.push_back("plumb: note: " + file +
                          ": the accelerometer curves have no unit: GTOT is written in their unknown unit, unchecked");
  const bool magnetic = in.rows->find(in.axes.channel[3].column) && in.rows->find(in.axes.channel[4].column) &&
                        in.rows->find(in.axes.channel[5].column);
  if (magnetic && !in.units.magnetic)
    in.messages.push_back("plumb: note: " + file +
                          ": the magnetometer curves have no unit: BTOT is written in their unknown unit, unchecked");
}

// Opens job.input, once. Its format: --input-format, else its name's
// extension, else LAS when its first line that is not blank or a comment
// starts with '~'.
LogInput open_input(const LogJob& job) {
  LogInput in;
  in.axes = job.axes;
  in.file = std::make_unique<Input>(job.input, job.follow);
  if (job.input_format)
    in.format = *job.input_format;
  else if (const auto by_name = job.input == "-" ? std::nullopt : log_format_of_name(job.input))
    in.format = *by_name;
  else
    in.format = sniff_input(in);
  if (in.format == LogFormat::csv)
    open_csv(job, in);
  else
    open_las(job, in);
  return in;
}

// ----------------------------------------------------------------- the output

// The writer's view of the columns the run adds: `inserted` (after the
// input's) and `computed`, from output_columns.
struct WriterColumns {
  std::vector<LogColumn> inserted, computed;
};

// The flags column: words in CSV (`none` when no bit is set), the number in
// LAS; its description and the ~O legend from the flags' own table.
LogColumn flags_log_column(const OutputColumn& c, const std::string& none) {
  std::string bits;
  std::vector<std::string> legend{"FLAG: the sum of these bits (the words of the CSV output's flags column):"};
  for (const CorrectionFlagInfo& f : correction_flags) {
    bits += fmt::format("{}{} {}", bits.empty() ? "bits: " : ", ", unsigned(f.flag), f.word);
    legend.push_back(fmt::format("  {} {}: {}", unsigned(f.flag), f.word, f.meaning));
  }
  return {std::string(c.csv_name),
          std::string(c.mnemonic),
          "",
          bits,
          [none](unsigned flags) {
            std::string w = correction_flag_words(flags);
            return w.empty() ? none : w;
          },
          legend};
}

WriterColumns writer_columns(const LogJob& job, const ColumnSelection& selection, const LasRows::Units& units) {
  WriterColumns out;
  for (const OutputColumn& c : output_columns) {
    if (!selection.has(c.when)) continue;
    LogColumn column =
        c.kind == ColumnKind::flags
            ? flags_log_column(c, job.no_flags_word)
            : LogColumn{std::string(c.csv_name), std::string(c.mnemonic),
                        column_unit_text(c.unit, units.gravity_text, units.magnetic_text),
                        c.smooths ? fmt::format(fmt::runtime(c.description), job.smooth) : std::string(c.description)};
    column.mnemonic += job.suffix;
    (c.when == ColumnWhen::averaged ? out.inserted : out.computed).push_back(std::move(column));
  }
  return out;
}

LogFormat output_format(const LogJob& job, LogFormat input) {
  if (job.output_format) return *job.output_format;
  if (job.output != "-")
    if (const auto by_name = log_format_of_name(job.output)) return *by_name;
  return input;
}

// The writer of the output; a clash with an input curve says to use --suffix.
std::unique_ptr<LogWriter> open_writer(const LogJob& job, const LogInput& in, std::ostream& out, WriterColumns columns,
                                       bool same_rows) {
  try {
    return make_log_writer(output_format(job, in.format), out, *in.rows, std::move(columns.inserted),
                           std::move(columns.computed), same_rows);
  } catch (const DataError& e) {
    if (e.message().find("already has a curve") == std::string::npos) throw;
    throw DataError(
        e.file(), e.line(),
        e.message() + fmt::format("; or name plumb's curves apart with --suffix (e.g. --suffix _PL: INC_PL)"));
  }
}

// ------------------------------------------------------------------ the notes

void note_axes(const LogInput& in, LogWriter& out) {
  if (in.format == LogFormat::las) {
    out.note("triads read from: " + channel_note(in));
    return;
  }
  if (!in.axes.is_identity()) out.note("--axes " + in.axes.to_string());
}

void note_auto_average(LogInput& in, LogWriter& out) {
  const AutoAverage rule;
  const std::string text = fmt::format(
      "--average auto: {} raw rows per frame where the mean of the first {} is below {} deg inclination, {} from "
      "there up (paper, \"Problem statement\": 100 points are advisable only at small theta, at theta >= 7 deg "
      "frames may come much more often; more than 50 points filter the high-frequency noise)",
      rule.near_vertical, rule.inclined, rule.switch_inc_deg, rule.inclined);
  out.note(text);
  in.messages.push_back("plumb: note: " + text);
}

void note_smoothing(std::size_t smooth, LogWriter& out) {
  std::string names, mnemonics;
  for (const OutputColumn& c : output_columns) {
    if (c.when != ColumnWhen::smoothed) continue;
    names += fmt::format("{}{}", names.empty() ? "" : ", ", c.csv_name);
    mnemonics += fmt::format("{}{}", mnemonics.empty() ? "" : ", ", c.mnemonic);
  }
  out.note(fmt::format(
      "{} (LAS: {}): moving circular mean of the corrected toolface and azimuth over {} frames (centred, truncated "
      "at a change of station and at an empty or NULL value; paper, \"Problem statement\": filter the corrected "
      "curves)",
      names, mnemonics, smooth));
}

// |G| from the table's stand: in the stand file's unit, which a LAS log that
// states an implausible unit for it cannot be held to.
double stand_g_total(const StandGTotal& stand, const LogInput& in) {
  if (!stand.table->stand_g_total)
    throw DataError(stand.table_file, 0,
                    "the table records no stand |G| (made.stand_g_total: a table of an older plumb): give "
                    "--g-total as a number");
  const double g = *stand.table->stand_g_total;
  if (const auto w = in.format == LogFormat::las ? implausible_magnitudes(in.units, g, std::nullopt) : std::nullopt)
    throw DataError(in.rows->file(), 0,
                    fmt::format("--g-total stand: the table's stand |G| {:.9g} is not in this log's gravity unit "
                                "({}); give --g-total in the log's unit",
                                g, *w));
  return g;
}

// The site's field, noted in the output; the dip and (in a LAS log's
// magnetometer unit) |B| it expects, where the job's QC has none.
void apply_site(const WellSite& site, const LogInput& in, FrameQc& qc, std::string& b_from, std::string& dip_from,
                LogWriter& out, std::vector<std::string>& messages) {
  const MagneticElements& f = site.field;
  const std::string model = magnetic_model_info().name;
  out.note(
      fmt::format("site: lat {} deg, lon {} deg, {} m above the WGS84 ellipsoid, {:.4f}: {} declination {:.2f} "
                  "deg, dip {:.2f} deg, |B| {:.1f} nT; AZI_T / azi_true_deg = AZI + declination; AZI, AZI_C "
                  "are magnetic",
                  site.where.lat_deg, site.where.lon_deg, site.where.height_m, site.year, model, f.declination_deg,
                  f.dip_deg, f.total_nt));
  if (!qc.dip_deg) {
    qc.dip_deg = f.dip_deg;
    dip_from = model;
  }
  if (qc.b_total) return;
  if (in.units.magnetic) {
    qc.b_total = f.total_nt * 1e-9 / in.units.magnetic->to_si;
    b_from = fmt::format("{} in {}", model, in.units.magnetic_text);
  } else {
    messages.push_back(
        fmt::format("plumb: note: {}: the magnetometer's unit is not stated (a LAS curve's unit states "
                    "it): no |B| check from {}; give --b-total in the log's unit",
                    in.rows->file(), model));
  }
}

// The QC expectations (validated: ParameterError, named by its flag), noted
// in the output when there are any.
FrameQc resolve_qc(const LogJob& job, LogInput& in, LogWriter& out) {
  FrameQc qc = job.qc;
  std::string g_from = "--g-total", b_from, dip_from;  // |B| and dip: from the model when named
  if (job.g_total_stand) {
    qc.g_total = stand_g_total(*job.g_total_stand, in);
    g_from = fmt::format("the stand of {}", job.g_total_stand->table_file);
  }
  if (job.site) apply_site(*job.site, in, qc, b_from, dip_from, out, in.messages);
  validate(qc);
  if (!qc.any()) {
    out.note("QC not applied (no expected field given: --g-total, --b-total, --dip)");
    return qc;
  }
  std::string text = "QC:";
  if (qc.g_total)
    text += fmt::format(" |G| {:.9g} +- {:g} % ({}), else gtotal_off;", *qc.g_total, 100 * qc.g_tol, g_from);
  const auto from = [](const std::string& source) { return source.empty() ? "" : " (" + source + ")"; };
  if (qc.b_total)
    text += fmt::format(" |B| {:.9g} +- {:g} %{}, else btotal_off;", *qc.b_total, 100 * qc.b_tol, from(b_from));
  if (qc.dip_deg)
    text += fmt::format(" dip {:g} +- {:g} deg{}, else dip_off;", *qc.dip_deg, qc.dip_tol_deg, from(dip_from));
  text.pop_back();
  out.note(text);
  return qc;
}

// A LAS log's median |G| and |B| (of the first frames) against its units
// (implausible_magnitudes): a warning on stderr and in an output note when
// they do not fit. `b` may hold NaN (a frame without |B|).
void note_magnitudes(LogInput& in, LogWriter& out, std::vector<double> g, std::vector<double> b) {
  std::erase_if(b, [](double v) { return std::isnan(v); });
  if (in.format != LogFormat::las || g.empty()) return;
  const std::optional<double> median_b = b.empty() ? std::nullopt : std::optional<double>(median(b));
  if (const auto w = implausible_magnitudes(in.units, median(g), median_b)) {
    in.messages.push_back("plumb: warning: " + in.rows->file() + ": " + *w);
    out.note("warning: " + *w);
  }
}

// Gathers the first `rows` frames' magnitudes for note_magnitudes (LAS
// only), then closes the output's header (at once for a CSV input): the
// frame path's header waits for them.
class MagnitudeCheck {
 public:
  static constexpr std::size_t rows = 1000;
  // |G| and |B| of a frame (|B| NaN when it has none).
  void add(double g_total, double b_total, LogInput& in, LogWriter& out) {
    if (done_) return;
    if (in.format != LogFormat::las) return finish(in, out);  // a CSV gives no unit: nothing to check
    g_.push_back(g_total);
    b_.push_back(b_total);
    if (g_.size() == rows) finish(in, out);
  }
  void finish(LogInput& in, LogWriter& out) {
    if (done_) return;
    done_ = true;
    note_magnitudes(in, out, std::move(g_), std::move(b_));
    out.close_header();
  }

 private:
  std::vector<double> g_, b_;
  bool done_ = false;
};

// --average auto on a log already averaged into frames: the raw time step of
// its rows (the column t, in seconds) from its first two frames of one
// station, far above the raw sample period the rule is made for
// (paper::sample_period_s), is warned of once the run is done.
class AveragedInputCheck {
 public:
  /// Rows more than this many raw sample periods apart are frames already.
  static constexpr double frames_at = 10.0;

  void add(const Frame& frame, const RowSource& rows) {
    if (done_) return;
    if (!t_col_) {
      t_col_ = rows.find("t");
      if (!t_col_) return finish();
      const auto& means = rows.mean_columns();
      t_averaged_ = std::find(means.begin(), means.end(), *t_col_) != means.end();
    }
    const auto station = rows.find("station");
    csv::Row row{frame.fields, frame.line};
    if (rows.is_null(row, *t_col_)) return finish();
    double t = 0;
    try {
      t = rows.number(row, *t_col_);
    } catch (const DataError&) {  // a t that is no number (a LAS curve not averaged): no step known, not an error
      return finish();
    }
    if (!have_first_) {
      first_ = {t, frame.count, station ? frame.fields[*station] : std::string()};
      have_first_ = true;
      return;
    }
    if (station && frame.fields[*station] != first_.station) return finish();  // a new station: no step known
    // Two frames' first rows are count_1 raw steps apart; their means (count_1 + count_2) / 2.
    const double rows_apart = t_averaged_ ? 0.5 * double(first_.count + frame.count) : double(first_.count);
    const double step = (t - first_.t) / rows_apart;
    averaged_per_frame_ = first_.count;
    if (std::isfinite(step) && step > frames_at * paper::sample_period_s) step_ = step;
    finish();
  }

  /// The warning, when the rows were frames already; `frames` the frames written.
  std::optional<std::string> warning(std::size_t frames) const {
    if (!step_) return std::nullopt;
    return fmt::format(
        "--average auto: the rows are {:.4g} s apart (column t), {:.0f} times the raw sample period of {} s the rule "
        "averages: the input looks averaged into frames already, and was averaged again ({} rows per frame, {} "
        "frames written); give --average 1 to keep its rows",
        *step_, *step_ / paper::sample_period_s, paper::sample_period_s, averaged_per_frame_, frames);
  }

 private:
  void finish() { done_ = true; }
  struct First {
    double t = 0;
    std::size_t count = 0;
    std::string station;
  };
  bool done_ = false, have_first_ = false, t_averaged_ = false;
  std::optional<std::size_t> t_col_;
  First first_;
  std::size_t averaged_per_frame_ = 0;
  std::optional<double> step_;
};

// ------------------------------------------------------------------- the run

class LogRun {
 public:
  LogRun(const LogJob& job, OutputScope& outputs)
      : job_(job),
        in_(open_input(job)),
        frames_(job.average ? FrameReader(*in_.rows, in_.axes, *job.average)
                            : FrameReader(*in_.rows, in_.axes, AutoAverage{})),
        smoother_(job.smooth, smoothed_count()),  // ParameterError "smooth" unless odd >= 1
        selection_{!job.average || *job.average > 1, job.corrector != nullptr, job.corrector && job.noise,
                   job.smooth > 1, job.site.has_value()},
        format_{job.digits, selection_},
        words_(job.no_flags_word),
        live_(job.follow.follow || !in_.file->regular()),
        out_(job.output, outputs, live_) {
    WriterColumns columns = writer_columns(job, selection_, in_.units);
    n_computed_ = columns.computed.size();
    for (std::size_t k = 0; k < columns.computed.size(); ++k)
      for (const OutputColumn& c : output_columns)
        if (c.smooths && columns.computed[k].csv_name == c.csv_name) smoothed_at_.push_back(k);
    writer_ = open_writer(job, in_, out_.stream(), std::move(columns), !selection_.averaged);
    write_notes();
    qc_ = resolve_qc(job, in_, *writer_);
  }

  void run(std::ostream& messages) {
    if (block_path() && in_.format == LogFormat::csv)
      write_csv_blocks();
    else if (block_path())
      write_las_blocks();
    else
      write_frames();
    out_.commit();
    write_messages(messages);
  }

 private:
  std::optional<double> declination() const {
    return job_.site ? std::optional<double>(job_.site->field.declination_deg) : std::nullopt;
  }
  static std::size_t smoothed_count() {
    return static_cast<std::size_t>(std::count_if(output_columns.begin(), output_columns.end(),
                                                  [](const OutputColumn& c) { return c.smooths != nullptr; }));
  }

  void write_notes() {
    note_axes(in_, *writer_);
    for (const std::string& n : job_.notes) writer_->note(n);
    in_.messages.insert(in_.messages.end(), job_.messages.begin(), job_.messages.end());
    if (!job_.average) note_auto_average(in_, *writer_);
    if (selection_.smoothed) note_smoothing(job_.smooth, *writer_);
  }

  [[noreturn]] void refuse_header_only() const {
    in_.rows->fail(in_.rows->header_line(), "header only: the file has no data rows");
  }

  // CSV in and out, or LAS in and out; one row per frame, nothing smoothed.
  // A live LAS log goes frame by frame: its blocks are cut by size, the
  // CSV's at every line end that has come.
  bool block_path() const {
    return output_format(job_, in_.format) == in_.format && job_.average && *job_.average == 1 &&
           !selection_.smoothed && !(live_ && in_.format == LogFormat::las);
  }

  // A block's text written, its write checked, and in a live run passed on.
  void write_block(std::string_view text) {
    out_.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
    out_.check_writes();
    out_.flush();
  }

  // A live run's rows so far passed on (a streamed output: standard
  // output, a pipe, a FIFO); nothing for any other.
  void flush_rows() {
    if (!out_.streamed()) return;
    writer_->flush();
    out_.flush();
  }

  // The rows through correct_csv_blocks after the writer's header, each
  // block's write checked (a full disk stops the run with the system's
  // reason); a file without data rows is a DataError at its header line.
  void write_csv_blocks() {
    writer_->finish();  // the notes and the header, written
    CsvBlockJob job;
    job.reader = dynamic_cast<const csv::Reader*>(in_.rows.get());
    job.frames = &frames_;
    job.corrector = job_.corrector;
    if (selection_.uncertainty) row_noise_ = job_.noise(1);
    job.noise = selection_.uncertainty ? &row_noise_ : nullptr;
    job.tf_switch_deg = job_.tf_switch_deg;
    job.base = job_.base ? &*job_.base : nullptr;
    job.qc = qc_.any() ? &qc_ : nullptr;
    job.declination_deg = declination();
    job.counts = &counts_;
    job.format = format_;
    job.words = &words_;
    job.stream.threads = log_threads(job_.threads);
    job.stream.live = live_;
    out_.flush();  // a live feed's reader has the header before the first row
    const std::size_t rows = correct_csv_blocks(*in_.stream, job, [this](std::string_view text) { write_block(text); });
    if (rows == 0) refuse_header_only();
  }

  // The depth steps through correct_las_blocks, the first frames'
  // magnitudes noted before the header is closed (as the frame path notes
  // them), each block's write checked; a log without depth steps is refused
  // at its ~C line, as a CSV without data rows.
  void write_las_blocks() {
    LasBlockJob job;
    job.rows = dynamic_cast<LasRows*>(in_.rows.get());
    job.frames = &frames_;
    job.writer = writer_.get();
    job.corrector = job_.corrector;
    if (selection_.uncertainty) row_noise_ = job_.noise(1);
    job.noise = selection_.uncertainty ? &row_noise_ : nullptr;
    job.tf_switch_deg = job_.tf_switch_deg;
    job.base = job_.base ? &*job_.base : nullptr;
    job.format = format_;
    job.qc = qc_.any() ? &qc_ : nullptr;
    job.declination_deg = declination();
    job.counts = &counts_;
    job.stream.threads = log_threads(job_.threads);
    job.sample_frames = MagnitudeCheck::rows;
    job.before_rows = [this](const std::vector<double>& g, const std::vector<double>& b) {
      note_magnitudes(in_, *writer_, g, b);
    };
    const std::size_t rows = correct_las_blocks(job, [this](std::string_view text) { write_block(text); });
    if (rows == 0) refuse_header_only();
    writer_->finish();
  }

  // The angles of `frame` (with a corrector, its correction too) and its QC
  // flags in results_[0]: the block kernel on a block of one, as the block
  // path computes it. A G or B whose magnitude overflows is a DataError at
  // the frame's line (FrameReader::check_magnitudes).
  void compute(const Frame& frame) {
    block_.clear();
    block_.gx.push_back(frame.G.x);
    block_.gy.push_back(frame.G.y);
    block_.gz.push_back(frame.G.z);
    if (frame.B) {
      block_.bx.push_back(frame.B->x);
      block_.by.push_back(frame.B->y);
      block_.bz.push_back(frame.B->z);
    }
    if (selection_.uncertainty && frame.count != noise_rows_) {  // a frame of this many rows, kept while it repeats
      frame_noise_ = job_.noise(frame.count);
      noise_rows_ = frame.count;
    }
    compute_frames(job_.base ? &*job_.base : nullptr, job_.corrector, selection_.uncertainty ? &frame_noise_ : nullptr,
                   job_.tf_switch_deg, declination(), block_, results_);
    apply_qc(qc_, results_);
    frames_.check_magnitudes(frame.line, block_, results_, 0);
  }

  // The computed columns' texts of results_[0], one per column (the flags'
  // place holds their words).
  void append_text(std::vector<std::string>& text) const {
    struct Sink {
      std::vector<std::string>& text;
      std::string& field() { return text.emplace_back(); }
    } sink{text};
    write_frame_text(results_, 0, format_, words_, sink);
  }

  // The values of the smoothed columns' sources in results_[0], rad.
  void smoothing_input(std::vector<std::optional<double>>& angles) const {
    angles.clear();
    for (const OutputColumn& c : output_columns) {
      if (!c.smooths) continue;
      const double deg = (results_.*c.smooths)[0];
      angles.push_back(std::isnan(deg) ? std::nullopt : std::optional<double>(deg_to_rad(deg)));
    }
  }

  void write_frames() {
    const std::optional<std::size_t> station_col = in_.rows->find("station");
    MagnitudeCheck magnitudes;
    std::string last_station;
    bool last_null = false;
    LogValues values;
    Frame frame;
    std::vector<std::optional<double>> to_smooth;
    std::size_t n_frames = 0;
    while (frames_.next(frame)) {
      values.text.clear();
      values.flags = frame.null_input ? unsigned(CorrectionFlag::null_input) : 0u;
      values.line = frame.line;
      to_smooth.assign(smoother_.channels(), std::nullopt);
      if (frame.has_gravity) {
        compute(frame);
        append_text(values.text);
        values.flags |= results_.flags[0];
        if (selection_.smoothed) smoothing_input(to_smooth);
        magnitudes.add(results_.g_total[0], results_.b_total[0], in_, *writer_);
      }
      values.text.resize(n_computed_);  // a NULL gravity reading: nothing computed
      counts_.add(values.flags);
      if (!job_.average) averaged_input_.add(frame, *in_.rows);
      if (selection_.averaged) frame.fields.push_back(std::to_string(frame.count));
      if (selection_.smoothed) {
        const bool new_station = station_col && (n_frames == 0 || frame.fields[*station_col] != last_station);
        if (station_col) last_station = frame.fields[*station_col];
        // A row with a NULL triad value is a segment of its own: the window never crosses it.
        smoother_.push(to_smooth, n_frames == 0 || new_station || frame.null_input || last_null);
        last_null = frame.null_input;
        pending_.push_back({frame.fields, values});
        write_smoothed();
      } else {
        writer_->row(frame.fields, values);
      }
      flush_rows();
      ++n_frames;
    }
    smoother_.finish();
    write_smoothed();
    if (n_frames == 0) refuse_header_only();
    magnitudes.finish(in_, *writer_);
    writer_->finish();
  }

  // The rows whose window is complete (at most M / 2 + 1 of them wait).
  void write_smoothed() {
    while (smoother_.pop(smoothed_)) {
      Pending& p = pending_.front();
      for (std::size_t i = 0; i < smoothed_.size(); ++i) {
        std::string& text = p.values.text[smoothed_at_[i]];
        text.clear();
        if (smoothed_[i]) append_angle(text, rad_to_deg(*smoothed_[i]), job_.digits, 360);
      }
      writer_->row(p.fields, p.values);
      pending_.pop_front();
    }
  }

  void write_messages(std::ostream& messages) const {
    if (const auto* las = in_.las())
      for (const std::string& w : las->warnings()) messages << "plumb: warning: " << one_line(w) << '\n';
    for (const std::string& m : in_.messages) messages << one_line(m) << '\n';  // a file name may hold a newline
    if (const auto w = averaged_input_.warning(counts_.rows))
      messages << "plumb: warning: " << one_line(in_.rows->file() + ": " + *w) << '\n';
    messages << "plumb: note: " << one_line(in_.rows->file()) << ": "
             << flag_summary(counts_, job_.corrector != nullptr, qc_.any()) << '\n';
  }

  // An output row waiting for its smoothed values.
  struct Pending {
    std::vector<std::string> fields;
    LogValues values;
  };

  const LogJob& job_;
  LogInput in_;
  FrameReader frames_;
  MovingCircularMean smoother_;
  ColumnSelection selection_;
  FrameTextFormat format_;
  FlagWords words_;
  bool live_;  // the input comes as it is written: the output goes out row by row (when it can)
  AtomicOutput out_;
  std::unique_ptr<LogWriter> writer_;
  std::size_t n_computed_ = 0;
  std::vector<std::size_t> smoothed_at_;  // the smoothed columns' places among the computed ones, in table order
  FrameQc qc_;
  TriadBlock block_;
  AnglesBlock results_;
  ReadingNoise row_noise_;    // the block paths' (frames of one row)
  ReadingNoise frame_noise_;  // the frame path's, for frames of noise_rows_ rows
  std::size_t noise_rows_ = 0;
  std::deque<Pending> pending_;
  std::vector<std::optional<double>> smoothed_;
  FlagCounts counts_;                  // the flags of the rows written
  AveragedInputCheck averaged_input_;  // --average auto: whether the input is in frames already
};

}  // namespace

void run_log(const LogJob& job, OutputScope& outputs, std::ostream& messages) {
  LogRun run(job, outputs);
  run.run(messages);
}

}  // namespace plumb
