#include "log_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include <plumb/core/correction.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/median.hpp>

#include "cli_options.hpp"
#include "core/text_escape.hpp"
#include "io/csv_blocks.hpp"
#include "io/input_file.hpp"

namespace plumb::cli {

void add_log_options(CLI::App& cmd, LogOptions& o) {
  input_file(cmd.add_option("input", o.input,
                            "samples CSV or LAS well log (gx,gy,gz required; bx,by,bz for azimuth); - for stdin"))
      ->required();
  output_file(cmd.add_option("-o,--output", o.output, "output CSV or LAS; - for stdout"))->capture_default_str();
  cmd.add_option("--input-format", o.input_format,
                 "las or csv (default: by the input's extension, .las or .csv; else by its content)")
      ->check(CLI::IsMember({"las", "csv"}));
  cmd.add_option("--format", o.format,
                 "output format, las or csv (default: by the output's extension, else the input's)")
      ->check(CLI::IsMember({"las", "csv"}));
  cmd.add_option("--curves", o.curves,
                 "which columns / LAS curves hold the triads, e.g. gx=ACCX,gy=ACCY,gz=ACCZ,bx=MAGX,by=MAGY,bz=MAGZ "
                 "(a sign allowed: gx=-ACCY); LAS default: GX..BZ or the common vendor mnemonics (docs/logging.md)");
  cmd.add_option("--axes", o.axes, "axis mapping, e.g. gx=-Ay,gy=Ax,gz=Az (the same mapping as --curves)");
  cmd.add_option("--digits", o.digits,
                 fmt::format("decimals of the angles written (resolution 10^-D deg), 0 to {}; |G| and |B| have {} "
                             "significant digits",
                             csv::max_fixed_decimals, magnitude_digits))
      ->check(CLI::Range(0, csv::max_fixed_decimals))
      ->capture_default_str();
  cmd.add_option("--threads", o.threads,
                 "threads for a CSV read and written row by row (no --average, no --smooth); default: the "
                 "machine's; the output is the same for any number")
      ->check(CLI::Range(1u, 64u));
  cmd.add_option("--g-total", o.g_total,
                 "expected |G| in the accelerometer's unit: frames outside --g-tol of it are flagged gtotal_off; "
                 "correct: 'stand' for the table's stand |G| (in the stand file's unit)");
  cmd.add_option("--b-total", o.qc.b_total,
                 "expected |B| in the magnetometer's unit (the site's field): frames outside --b-tol are flagged "
                 "btotal_off");
  cmd.add_option("--dip", o.qc.dip_deg,
                 "expected magnetic dip, deg, positive down (the site's): frames outside --dip-tol are flagged "
                 "dip_off");
  cmd.add_option("--g-tol", o.qc.g_tol, "relative tolerance of |G| (0.006: 0.6 %)")->capture_default_str();
  cmd.add_option("--b-tol", o.qc.b_tol, "relative tolerance of |B|")->capture_default_str();
  cmd.add_option("--dip-tol", o.qc.dip_tol_deg, "tolerance of the dip, deg")->capture_default_str();
  cmd.add_option("--suffix", o.suffix,
                 "LAS output: append this to the mnemonic of every curve plumb writes (INC_PL with _PL), for an input "
                 "that already holds curves of those names");
}

namespace {

// A stream of `prefix` then what `rest` holds: standard input after the
// lines read from it to tell its format.
class PrefixedBuffer final : public std::streambuf {
 public:
  PrefixedBuffer(std::string prefix, std::streambuf& rest) : prefix_(std::move(prefix)), rest_(rest) {
    setg(prefix_.data(), prefix_.data(), prefix_.data() + prefix_.size());
  }

 private:
  int_type underflow() override {
    const std::streamsize n = rest_.sgetn(block_.data(), static_cast<std::streamsize>(block_.size()));
    // (block_ is on the heap: a PrefixedBuffer is a local of the commands,
    // and plumb runs in a 100 KiB stack, docs/cli.md.)
    if (n <= 0) return traits_type::eof();
    setg(block_.data(), block_.data(), block_.data() + n);
    return traits_type::to_int_type(block_[0]);
  }
  std::string prefix_;
  std::streambuf& rest_;
  std::vector<char> block_ = std::vector<char>(std::size_t{1} << 16);
};

LogFormat input_format(const LogOptions& o) {
  if (!o.input_format.empty()) return parse_log_format(o.input_format);
  if (o.input != "-")
    if (const auto by_name = log_format_of_name(o.input)) return *by_name;
  if (o.input == "-") return LogFormat::csv;  // decided by open_log from the first lines
  Input f(o.input);
  std::string head(4096, '\0');
  f.stream().read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.stream().gcount()));
  return log_format_of_text(head);
}

std::string channel_note(const LogInput& in) {
  const auto& header = in.rows->header();
  std::string out;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto col = in.rows->find(in.axes.channel[k].column);
    if (!col) continue;
    const auto* las = dynamic_cast<const LasRows*>(in.rows.get());
    const std::string& unit = las->las().curves[*col].unit;
    if (!out.empty()) out += ", ";
    out += fmt::format("{}={}{} [{}]", AxisMap::names[k], in.axes.channel[k].sign < 0 ? "-" : "", header[*col],
                       unit.empty() ? "no unit" : unit);
  }
  return out;
}

}  // namespace

LogInput open_log(const LogOptions& o) {
  if (!o.axes.empty() && !o.curves.empty())
    throw UsageError("--curves and --axes are one mapping (channel=[-]column): give one of them");
  LogInput in;
  try {
    in.axes = AxisMap::parse(o.curves.empty() ? o.axes : o.curves);
  } catch (const ParameterError& e) {
    if (o.curves.empty()) throw;
    throw UsageError(fmt::format("--curves: {}", e.what()));
  }
  in.format = input_format(o);
  std::istream* sniffed = nullptr;
  if (o.input == "-" && o.input_format.empty()) {
    // Read standard input up to its first line that is not blank or a
    // comment; whichever reader reads it then reads those lines again.
    std::string head, line;
    std::size_t line_no = 0;
    while (read_line_bounded(std::cin, line)) {
      if (++line_no, line.size() > max_line_bytes) throw DataError("-", line_no, line_too_long());
      head += line;
      head += '\n';
      const auto first = line.find_first_not_of(" \t\r");
      if (first != std::string::npos && line[first] != '#') break;
    }
    if (std::cin.bad()) throw DataError("-", 0, "read error");
    in.format = log_format_of_text(head);
    in.sniffed_buf = std::make_unique<PrefixedBuffer>(std::move(head), *std::cin.rdbuf());
    in.sniffed = std::make_unique<std::istream>(in.sniffed_buf.get());
    sniffed = in.sniffed.get();
  }
  if (in.format == LogFormat::csv) {
    std::unique_ptr<csv::Reader> reader;
    if (sniffed) {
      reader = std::make_unique<csv::Reader>(*sniffed, "-");
      in.stream = sniffed;
    } else {
      in.csv_file = std::make_unique<Input>(o.input);
      reader = std::make_unique<csv::Reader>(in.csv_file->stream(), in.csv_file->name());
      in.stream = &in.csv_file->stream();
    }
    if (reader->header().size() == 1 && !reader->header()[0].empty() && reader->header()[0][0] == '~')
      reader->fail(reader->header_line(), "this is a LAS file, not a CSV: give --input-format las");
    for (std::size_t k = 0; k < 6; ++k)
      if (in.axes.given[k] && !reader->find(in.axes.channel[k].column))
        reader->fail(reader->header_line(),
                     fmt::format("no column '{}' for {} (named by {})", in.axes.channel[k].column, AxisMap::names[k],
                                 o.curves.empty() ? "--axes" : "--curves"));
    in.rows = std::move(reader);
    return in;
  }
  // The depth steps are read as the frames need them: the reader's warnings
  // are known at the end (print_messages).
  std::unique_ptr<LasRows> rows;
  if (sniffed) {
    rows = std::make_unique<LasRows>(LasReader(*sniffed, "-"));
  } else {
    in.csv_file = std::make_unique<Input>(o.input);
    rows = std::make_unique<LasRows>(LasReader(in.csv_file->stream(), in.csv_file->name()));
  }
  in.axes = resolve_las_curves(*rows, in.axes);
  // Every gravity channel must have its curve, and a magnetometer channel
  // named by the mapping too (a misspelt name must not drop the azimuth).
  for (std::size_t k = 0; k < 6; ++k) {
    if (rows->find(in.axes.channel[k].column) || (k >= 3 && !in.axes.given[k])) continue;
    std::string candidates, curves;
    for (std::string_view m : default_curve_mnemonics[k])
      candidates += (candidates.empty() ? "" : ", ") + std::string(m);
    for (const std::string& c : rows->header()) curves += (curves.empty() ? "" : " ") + c;
    rows->fail(rows->header_line(),
               in.axes.given[k]
                   ? fmt::format("no curve {} for {} in ~C (named by {}; its curves: {})", in.axes.channel[k].column,
                                 AxisMap::names[k], o.curves.empty() ? "--axes" : "--curves", curves)
                   : fmt::format("no curve for {} (none of {}): name it with --curves {}=MNEMONIC (the curves: {})",
                                 AxisMap::names[k], candidates, AxisMap::names[k], curves));
  }
  in.units = rows->set_triads(in.axes);
  in.rows = std::move(rows);
  in.messages.push_back("plumb: note: " + in.rows->file() + ": " + channel_note(in));
  if (!in.units.gravity)
    in.messages.push_back("plumb: note: " + in.rows->file() +
                          ": the accelerometer curves have no unit: GTOT is written in their unknown unit, unchecked");
  const bool magnetic = in.rows->find(in.axes.channel[3].column) && in.rows->find(in.axes.channel[4].column) &&
                        in.rows->find(in.axes.channel[5].column);
  if (magnetic && !in.units.magnetic)
    in.messages.push_back("plumb: note: " + in.rows->file() +
                          ": the magnetometer curves have no unit: BTOT is written in their unknown unit, unchecked");
  return in;
}

LogFormat output_format(const LogOptions& o, LogFormat input) {
  if (!o.format.empty()) return parse_log_format(o.format);
  if (o.output != "-")
    if (const auto by_name = log_format_of_name(o.output)) return *by_name;
  return input;
}

std::unique_ptr<LogWriter> open_log_writer(const LogOptions& o, const LogInput& in, std::ostream& out,
                                           std::vector<LogColumn> inserted, std::vector<LogColumn> computed,
                                           bool same_rows) {
  if (o.suffix.find_first_of(" \t.:\r\n") != std::string::npos ||
      std::any_of(o.suffix.begin(), o.suffix.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    throw UsageError(fmt::format(
        "--suffix: '{}' cannot be part of a LAS mnemonic (no blank, '.', ':' or control character)", o.suffix));
  for (auto* columns : {&inserted, &computed})
    for (LogColumn& c : *columns) c.mnemonic += o.suffix;
  try {
    return make_log_writer(output_format(o, in.format), out, *in.rows, std::move(inserted), std::move(computed),
                           same_rows);
  } catch (const DataError& e) {
    if (e.message().find("already has a curve") == std::string::npos) throw;
    throw DataError(
        e.file(), e.line(),
        e.message() + fmt::format("; or name plumb's curves apart with --suffix (e.g. --suffix _PL: INC_PL)"));
  }
}

void add_average_option(CLI::App& cmd, std::string& average) {
  cmd.add_option("--average", average,
                 "average N consecutive rows into one frame (never across a station or a LAS row with a NULL triad "
                 "value); auto: 100 below 7 deg inclination, 50 from 7 deg (the paper's advice; docs/method.md, "
                 "section 6)")
      ->check(
          CLI::Validator([](std::string& text) { return text == "auto" ? std::string() : whole_number()(text); }, ""))
      ->capture_default_str();
}

std::optional<std::size_t> parse_average(const std::string& text) {
  if (text == "auto") return std::nullopt;
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw UsageError(fmt::format("--average: expected a whole number >= 1 or 'auto', got '{}'", text));
  return value;
}

FrameReader open_frames(RowSource& rows, const AxisMap& axes, std::optional<std::size_t> average) {
  return average ? FrameReader(rows, axes, *average) : FrameReader(rows, axes, AutoAverage{});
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

std::vector<LogColumn> station_columns(const LasRows::Units& units) {
  return {{"inc_deg", "INC", "deg", "inclination (eq. 2)", {}},
          {"tf_deg", "TF", "deg", "toolface, uncorrected (eq. 1)", {}},
          {"azi_deg", "AZI", "deg", "azimuth from the uncorrected toolface (eq. 3)", {}},
          {"gtotal", "GTOT", units.gravity_text, "|G|, total gravity", {}},
          {"btotal", "BTOT", units.magnetic_text, "|B|, total magnetic field", {}},
          {"dip_deg", "DIP", "deg", "magnetic dip", {}}};
}

LogColumn flags_column(const std::string& none) {
  // The description and the ~O legend from the flags' own table.
  std::string bits;
  std::vector<std::string> legend{"FLAG: the sum of these bits (the words of the CSV output's flags column):"};
  for (const CorrectionFlagInfo& f : correction_flags) {
    bits += fmt::format("{}{} {}", bits.empty() ? "bits: " : ", ", unsigned(f.flag), f.word);
    legend.push_back(fmt::format("  {} {}: {}", unsigned(f.flag), f.word, f.meaning));
  }
  return {"flags",
          "FLAG",
          "",
          bits,
          [none](unsigned flags) {
            std::string w = correction_flag_words(flags);
            return w.empty() ? none : w;
          },
          legend};
}

std::string angle_field(const std::optional<double>& rad, int digits) {
  std::string text;
  if (rad) append_angle(text, rad_to_deg(*rad), digits, 360);
  return text;
}

void append_frame_text(std::vector<std::string>& text, const AnglesBlock& b, std::size_t i,
                       const FrameTextFormat& format, const FlagWords& words) {
  struct Sink {
    std::vector<std::string>& text;
    std::string& field() { return text.emplace_back(); }
  } sink{text};
  write_frame_text(b, i, format, words, sink);
}

void compute_frame(const Frame& frame, const Corrector* corrector, const FrameQc& qc, const FrameReader& frames,
                   TriadBlock& block, AnglesBlock& results) {
  block.clear();
  block.gx.push_back(frame.G.x);
  block.gy.push_back(frame.G.y);
  block.gz.push_back(frame.G.z);
  if (frame.B) {
    block.bx.push_back(frame.B->x);
    block.by.push_back(frame.B->y);
    block.bz.push_back(frame.B->z);
  }
  if (corrector)
    corrector->correct_block(block, results);
  else
    station_angles_block(block, results);
  apply_qc(qc, results);
  frames.check_magnitudes(frame.line, block, results, 0);
}

unsigned thread_count(const LogOptions& o) {
  if (o.threads > 0) return o.threads;
  return std::clamp(std::thread::hardware_concurrency(), 1u, 64u);
}

bool block_path(const LogOptions& o, const LogInput& in, std::optional<std::size_t> average, std::size_t smooth) {
  return in.format == LogFormat::csv && output_format(o, in.format) == LogFormat::csv && average && *average == 1 &&
         smooth == 1;
}

void write_csv_blocks(const LogOptions& o, LogInput& in, LogWriter& writer, AtomicOutput& out,
                      const FrameReader& frames, const Corrector* corrector, const FrameQc& qc,
                      const FrameTextFormat& format, const FlagWords& words) {
  writer.finish();  // the notes and the header, written
  CsvBlockJob job;
  job.reader = dynamic_cast<const csv::Reader*>(in.rows.get());
  job.frames = &frames;
  job.corrector = corrector;
  job.qc = qc.any() ? &qc : nullptr;
  job.format = format;
  job.words = &words;
  job.stream.threads = thread_count(o);
  const std::size_t rows = correct_csv_blocks(*in.stream, job, [&out](std::string_view text) {
    out.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
    out.check_writes();
  });
  if (rows == 0) in.rows->fail(in.rows->header_line(), "header only: the file has no data rows");
}

FrameQc resolve_qc(const LogOptions& o, const CalibrationTable* table, const std::string& table_file, LogInput& in,
                   LogWriter& out) {
  FrameQc qc = o.qc;
  std::string g_from = "--g-total";
  if (o.g_total == "stand") {
    if (!table) throw UsageError("--g-total stand: only correct has a table whose stand gives |G|; give a number");
    if (!table->stand_g_total)
      throw DataError(table_file, 0,
                      "the table records no stand |G| (made.stand_g_total: a table of an older plumb): give "
                      "--g-total as a number");
    // The stand's |G| is in the stand file's unit: a LAS log that states a
    // unit it is implausible in cannot be held to it.
    if (const auto w = in.format == LogFormat::las
                           ? implausible_magnitudes(in.units, *table->stand_g_total, std::nullopt)
                           : std::nullopt)
      throw DataError(in.rows->file(), 0,
                      fmt::format("--g-total stand: the table's stand |G| {:.9g} is not in this log's gravity unit "
                                  "({}); give --g-total in the log's unit",
                                  *table->stand_g_total, *w));
    qc.g_total = table->stand_g_total;
    g_from = fmt::format("the stand of {}", table_file);
  } else if (!o.g_total.empty()) {
    const auto g = csv::parse_number(o.g_total);
    if (!g) throw UsageError(fmt::format("--g-total: expected a number or 'stand', got '{}'", o.g_total));
    qc.g_total = *g;
  }
  validate(qc);
  if (!qc.any()) return qc;
  std::string text = "QC:";
  if (qc.g_total)
    text += fmt::format(" |G| {:.9g} +- {:g} % ({}), else gtotal_off;", *qc.g_total, 100 * qc.g_tol, g_from);
  if (qc.b_total) text += fmt::format(" |B| {:.9g} +- {:g} %, else btotal_off;", *qc.b_total, 100 * qc.b_tol);
  if (qc.dip_deg) text += fmt::format(" dip {:g} +- {:g} deg, else dip_off;", *qc.dip_deg, qc.dip_tol_deg);
  text.pop_back();
  out.note(text);
  return qc;
}

void MagnitudeCheck::add(double g_total, double b_total, LogInput& in, LogWriter& out) {
  if (done_) return;
  if (in.format != LogFormat::las) return finish(in, out);  // a CSV gives no unit: nothing to check
  g_.push_back(g_total);
  if (!std::isnan(b_total)) b_.push_back(b_total);
  if (g_.size() == rows) finish(in, out);
}

void MagnitudeCheck::finish(LogInput& in, LogWriter& out) {
  if (done_) return;
  done_ = true;
  if (in.format == LogFormat::las && !g_.empty()) {
    const double g = median(g_);
    const std::optional<double> b = b_.empty() ? std::nullopt : std::optional<double>(median(b_));
    if (const auto w = implausible_magnitudes(in.units, g, b)) {
      in.messages.push_back("plumb: warning: " + in.rows->file() + ": " + *w);
      out.note("warning: " + *w);
    }
  }
  out.close_header();
}

void print_messages(const LogInput& in) {
  if (const auto* las = dynamic_cast<const LasRows*>(in.rows.get()))
    for (const std::string& w : las->warnings()) std::cerr << "plumb: warning: " << one_line(w) << '\n';
  for (const std::string& m : in.messages) std::cerr << one_line(m) << '\n';  // a file name may hold a newline
}

void note_axes(const LogInput& in, LogWriter& out) {
  if (in.format == LogFormat::las) {
    out.note("triads read from: " + channel_note(in));
    return;
  }
  if (!in.axes.is_identity()) out.note("--axes " + in.axes.to_string());
}

}  // namespace plumb::cli
