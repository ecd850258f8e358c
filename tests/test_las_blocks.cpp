// The LAS block path of `plumb angles` / `plumb correct` (correct_las_blocks,
// src/io/las_blocks.hpp) against the frame-by-frame path it stands in for, at
// the library level: LasRows -> FrameReader -> the block kernel on one frame
// -> a streaming LAS LogWriter, with the first 1000 frames' magnitudes noted
// before the header is closed (as apps/plumb/log_io.cpp's MagnitudeCheck
// does). The truth is that path: the same bytes (header, notes, every row)
// for 1, 2, 3 and 7 threads and blocks of one step and more, the same
// STRT/STOP/STEP warnings, and for a bad log the same first error (file, line
// and message) in input order. On the real LAS files of tests/data/las and
// on logs made here: NULL triad values, wrapped depth steps, comments and
// blank lines between steps, CRLF, axis signs and mixed units, a NULL that
// the output must change, and errors late in the log, in the first frames
// and at the reader's look-ahead.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/correction_flags.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/las.hpp>
#include <plumb/io/well_log.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "core/median.hpp"
#include "io/frame_compute.hpp"
#include "io/frame_text.hpp"
#include "io/las_blocks.hpp"

namespace plumb {
namespace {

namespace fs = std::filesystem;

// --- a run of either path --------------------------------------------------

enum class Kind { angles, spline, model };

struct Job {
  std::string text;    // the LAS file
  std::string curves;  // the mapping (AxisMap::parse); empty: the default mnemonics
  bool units = true;   // LasRows::set_triads (the CLI's unit check and factors)
  Kind kind = Kind::spline;
  FrameQc qc;
  int digits = default_angle_digits;
};

struct Outcome {
  std::string out;    // the output (complete only without error)
  std::string error;  // "FILE:LINE: MESSAGE" of the DataError, empty without one
  std::vector<std::string> warnings;
  std::size_t rows = 0;
  bool operator==(const Outcome&) const = default;
};

std::ostream& operator<<(std::ostream& os, const Outcome& o) {
  os << "error '" << o.error << "', " << o.rows << " rows, " << o.warnings.size() << " warnings, " << o.out.size()
     << " bytes";
  return os;
}

const Corrector* corrector_of(Kind kind) {
  // A table as calibrate makes it (a stand simulated with the default
  // sensor, its residual model, its limits): spline and model correct.
  static const CalibrationTable table = [] {
    CalibrationTable t =
        build_table(stand_positions(simulate_stand(default_sensor(), StandPlan{}, 5), "stand.csv"), {}, "stand.csv");
    t.model = fit_residual_model(t);
    t.limits = noise_limits(t, {1.274e-4, 1.223e-4, 1.211e-4}, {0, 0, 0}, 0.15);
    return t;
  }();
  static const Corrector spline(table, {InterpolationMethod::spline, Extrapolation::inverse_sine, 6.0}, "t.json");
  static const Corrector model(table, {InterpolationMethod::model, Extrapolation::inverse_sine, 6.0}, "t.json");
  return kind == Kind::angles ? nullptr : kind == Kind::spline ? &spline : &model;
}

// The readings' noise of the model kind's runs (their standard uncertainties).
const ReadingNoise kNoise{{1.2e-4, 1.1e-4, 1.3e-4}, Vec3<double>{9e-5, 9e-5, 9e-5}};
const ReadingNoise* noise_of(Kind kind) { return kind == Kind::model ? &kNoise : nullptr; }

FrameTextFormat format_of(const Job& job) {
  return {job.digits, {false, job.kind != Kind::angles, job.kind == Kind::model, false}};
}

// The computed columns of `angles` / `correct`, in the frame text's order.
std::vector<LogColumn> computed_columns(const FrameTextFormat& f) {
  std::vector<LogColumn> c;
  for (const char* m : {"INC", "TF", "AZI", "GTOT", "BTOT", "DIP", "GTF", "MTF", "TFREF"})
    c.push_back({m, m, "", "", {}});
  if (f.columns.corrected)
    for (const char* m : {"INC_C", "TF_C", "AZI_C", "GTF_C", "MTF_C", "TFREF_C"}) c.push_back({m, m, "", "", {}});
  c.push_back({"flags", "FLAG", "", "the sum of the flag bits", [](unsigned f) { return correction_flag_words(f); }});
  if (f.columns.uncertainty)
    for (const char* m : {"INC_C_SD", "TF_C_SD", "AZI_C_SD"}) c.push_back({m, m, "deg", "", {}});
  return c;
}

// The magnitudes of the first frames with gravity, noted in ~O: their
// count, medians and sums (so that any other sample changes the bytes), and
// the warning of implausible units.
constexpr std::size_t kSample = 1000;
void note_sample(LogWriter& writer, const LasRows::Units& units, std::vector<double> g, std::vector<double> b) {
  double g_sum = 0, b_sum = 0;
  for (double v : g) g_sum += v;
  std::vector<double> b_known;
  for (double v : b)
    if (!std::isnan(v)) b_known.push_back(v), b_sum += v;
  writer.note(fmt::format("sample: {} frames, {} with B; sums {} {}", g.size(), b_known.size(), g_sum, b_sum));
  if (g.empty()) return;
  const double g_median = median(g);
  const auto b_median = b_known.empty() ? std::nullopt : std::optional<double>(median(b_known));
  if (const auto w = implausible_magnitudes(units, g_median, b_median)) writer.note("warning: " + *w);
}

std::string located(const DataError& e) { return fmt::format("{}:{}: {}", e.file(), e.line(), e.message()); }

// Opens the log as the CLI does, runs `body` on it and finishes the writer;
// a DataError is the outcome's error.
template <class Body>
Outcome run_on(const Job& job, Body&& body) {
  Outcome r;
  std::ostringstream out;
  std::unique_ptr<LasRows> rows;
  try {
    rows = std::make_unique<LasRows>(std::make_unique<std::istringstream>(job.text), "made.las");
    const AxisMap axes = resolve_las_curves(*rows, AxisMap::parse(job.curves));
    const LasRows::Units units = job.units ? rows->set_triads(axes) : LasRows::Units{};
    FrameReader frames(*rows, axes, 1);
    const FrameTextFormat format = format_of(job);
    const auto writer = make_log_writer(LogFormat::las, out, *rows, {}, computed_columns(format), true);
    writer->note("made by test_las_blocks");
    r.rows = body(*rows, frames, *writer, units, format, out);
    writer->finish();
  } catch (const DataError& e) {
    r.error = located(e);
  }
  if (rows && r.error.empty()) r.warnings = rows->warnings();
  r.out = out.str();
  return r;
}

// The frame path: a frame at a time, its rows held by the writer until the
// sample is noted.
Outcome frame_path(const Job& job) {
  return run_on(job, [&](LasRows&, FrameReader& frames, LogWriter& writer, const LasRows::Units& units,
                         const FrameTextFormat& format, std::ostream&) {
    const FlagWords words("");
    const Corrector* corrector = corrector_of(job.kind);
    const std::size_t n_computed = computed_columns(format).size();
    std::vector<double> g, b;
    std::size_t n = 0;
    Frame frame;
    TriadBlock one;
    AnglesBlock results;
    LogValues values;
    for (; frames.next(frame); ++n) {
      values = {{}, frame.null_input ? unsigned(CorrectionFlag::null_input) : 0u, frame.line};
      if (frame.has_gravity) {
        one.clear();
        one.gx = {frame.G.x};
        one.gy = {frame.G.y};
        one.gz = {frame.G.z};
        if (frame.B) one.bx = {frame.B->x}, one.by = {frame.B->y}, one.bz = {frame.B->z};
        compute_frames(nullptr, corrector, noise_of(job.kind), default_tf_switch_deg, std::nullopt, one, results);
        apply_qc(job.qc, results);
        frames.check_magnitudes(frame.line, one, results, 0);
        struct Sink {
          std::vector<std::string>& text;
          std::string& field() { return text.emplace_back(); }
        } sink{values.text};
        write_frame_text(results, 0, format, words, sink);
        values.flags |= results.flags[0];
        if (g.size() < kSample) {
          g.push_back(results.g_total[0]);
          b.push_back(results.b_total[0]);
          if (g.size() == kSample) {
            note_sample(writer, units, g, b);
            writer.close_header();
          }
        }
      }
      values.text.resize(n_computed);
      writer.row(frame.fields, values);
    }
    if (!writer.header_closed()) note_sample(writer, units, g, b);
    return n;
  });
}

// The block path, writing to the writer's stream.
Outcome block_path(const Job& job, unsigned threads, std::size_t block_bytes) {
  return run_on(job, [&](LasRows& rows, FrameReader& frames, LogWriter& writer, const LasRows::Units& units,
                         const FrameTextFormat& format, std::ostream& out) {
    LasBlockJob b;
    b.rows = &rows;
    b.frames = &frames;
    b.writer = &writer;
    b.corrector = corrector_of(job.kind);
    b.noise = noise_of(job.kind);
    b.format = format;
    b.qc = job.qc.any() ? &job.qc : nullptr;
    b.stream = {threads, block_bytes};
    b.sample_frames = kSample;
    b.before_rows = [&](const std::vector<double>& g, const std::vector<double>& bt) {
      note_sample(writer, units, g, bt);
    };
    return correct_las_blocks(
        b, [&out](std::string_view text) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
  });
}

// Holds the block path to the frame path for each thread count and block
// size; returns the frame path's outcome.
Outcome expect_same(const Job& job, const std::string& what,
                    const std::vector<std::size_t>& block_sizes = {1, 700, 20000, std::size_t(1) << 18}) {
  SCOPED_TRACE(what);
  const Outcome want = frame_path(job);
  for (const std::size_t bytes : block_sizes)
    for (const unsigned threads : {1u, 2u, 3u, 7u}) {
      if (bytes == 1 && threads > 2) continue;  // a step per block: slow, and 2 threads see every hand-over
      const Outcome got = block_path(job, threads, bytes);
      EXPECT_EQ(got.error, want.error) << what << ", " << threads << " threads, blocks of " << bytes << " bytes";
      if (!want.error.empty()) continue;
      EXPECT_EQ(got.rows, want.rows) << threads << " threads, blocks of " << bytes;
      EXPECT_EQ(got.warnings, want.warnings) << threads << " threads, blocks of " << bytes;
      EXPECT_TRUE(got.out == want.out)
          << what << ", " << threads << " threads, blocks of " << bytes << ": the outputs differ (" << got.out.size()
          << " and " << want.out.size() << " bytes), first at byte "
          << std::mismatch(got.out.begin(), got.out.end(), want.out.begin(), want.out.end()).first - got.out.begin();
    }
  return want;
}

// --- logs made here ----------------------------------------------------------

// A LAS 2.0 log of `rows` depth steps of a tool going down from near
// vertical: DEPT, GX GY GZ (m/s2), BX BY BZ (nT) of the default sensor with
// its noise, and TEMP; each value's text by `edit` (row, curve, text) when
// given.
struct Made {
  std::size_t rows = 4000;
  std::string eol = "\n";
  std::optional<std::string> null = "-999.25";
  bool wrap = false;
  bool magnetometer = true;
  std::string g_unit = "m/s2";
  std::size_t comment_every = 0;  // a comment and a blank line before every such step (0: none)
  std::function<void(std::size_t row, std::size_t curve, std::string& text)> edit;
  std::string tail;  // after the last step
};

std::string make_las(const Made& m) {
  std::string t;
  const auto line = [&](const std::string& s) { t += s + m.eol; };
  line("~Version information");
  line(" VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0");
  line(m.wrap ? " WRAP.   YES : MULTIPLE LINES PER DEPTH STEP" : " WRAP.   NO  : ONE LINE PER DEPTH STEP");
  line("~Well information");
  line(" STRT.m  100.00 : START DEPTH");
  line(fmt::format(" STOP.m  {:.2f} : STOP DEPTH", 100.0 + 0.25 * double(m.rows - 1)));
  line(" STEP.m  0.25 : STEP");
  if (m.null) line(" NULL.   " + *m.null + " : NULL VALUE");
  line(" WELL.   MADE 1 : WELL");
  line("~Curve information");
  line(" DEPT.m : measured depth");
  for (const char* c : {"GX", "GY", "GZ"}) line(fmt::format(" {}.{} : accelerometer", c, m.g_unit));
  if (m.magnetometer)
    for (const char* c : {"BX", "BY", "BZ"}) line(fmt::format(" {}.nT : magnetometer", c));
  line(" TEMP.degC : temperature");
  line("~A  DEPT GX GY GZ");
  VirtualSensor sensor(default_sensor(), 17);
  std::vector<std::string> v;
  for (std::size_t r = 0; r < m.rows; ++r) {
    const double x = double(r) / double(m.rows);
    const RawSample s = sensor.sample({0.05 + 12.0 * x * x, 360.0 * std::fmod(7.3 * x, 1.0), 30.0 + 40.0 * x});
    v = {fmt::format("{:.2f}", 100.0 + 0.25 * double(r))};
    // Texts of several shapes: 7 significant digits, shortest round trip, an exponent.
    const auto text = [&](double value, std::size_t k) {
      return k % 3 == 0   ? fmt::format("{:.7g}", value)
             : k % 3 == 1 ? fmt::format("{}", value)
                          : fmt::format("{:.6e}", value);
    };
    const double g[3] = {s.g.x, s.g.y, s.g.z}, b[3] = {s.b.x, s.b.y, s.b.z};
    for (std::size_t k = 0; k < 3; ++k) v.push_back(text(g[k], r + k));
    if (m.magnetometer)
      for (std::size_t k = 0; k < 3; ++k) v.push_back(text(b[k], r + k));
    v.push_back(fmt::format("{:.1f}", 20.0 + 0.01 * double(r % 500)));
    if (m.edit)
      for (std::size_t k = 0; k < v.size(); ++k) m.edit(r, k, v[k]);
    if (m.comment_every && r % m.comment_every == 0) {
      line("# a comment between depth steps");
      line("");
    }
    if (m.wrap) {  // the index alone, then the values three to a line
      line(v[0]);
      for (std::size_t k = 1; k < v.size(); k += 3) {
        std::string l;
        for (std::size_t j = k; j < std::min(k + 3, v.size()); ++j) l += (j > k ? "  " : " ") + v[j];
        line(l);
      }
    } else {
      std::string l;
      for (std::size_t k = 0; k < v.size(); ++k) l += (k ? (k % 2 ? " " : "\t ") : "") + v[k];
      line(l);
    }
  }
  t += m.tail;
  return t;
}

Job job_of(const Made& m, Kind kind = Kind::spline) {
  Job j;
  j.text = make_las(m);
  j.kind = kind;
  return j;
}

// The 1-based line of a data row's step in a made log without comments or
// wrapping: the header's lines, then one a step.
std::size_t header_lines(const Made& m) {
  Made none = m;
  none.rows = 0;
  none.edit = nullptr;
  const std::string t = make_las(none);
  return std::size_t(std::count(t.begin(), t.end(), '\n'));
}

// --- the tests ----------------------------------------------------------------

TEST(LasBlocks, RealFilesGiveTheFramePathsBytes) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(PLUMB_LAS_CORPUS))
    if (e.path().extension() == ".las") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::size_t compared = 0, with_rows = 0;
  for (const fs::path& p : files) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    // The triads: the curves after the index, three or six of them, in
    // the file's own units where they are units of their kind.
    std::vector<std::string> curves;
    try {
      std::istringstream head(bytes.str());
      const LasReader reader(head, p.filename().string());
      for (const LasCurve& c : reader.header().curves) curves.push_back(c.mnemonic);
    } catch (const DataError&) {
      continue;  // refused in its header: neither path starts
    }
    if (curves.size() < 4) continue;
    std::string map;
    const char* channels[] = {"gx", "gy", "gz", "bx", "by", "bz"};
    for (std::size_t k = 0; k < (curves.size() >= 7 ? 6u : 3u); ++k)
      map += fmt::format("{}{}={}", k ? "," : "", channels[k], curves[k + 1]);
    for (const Kind kind : {Kind::angles, Kind::spline}) {
      Job job;
      job.text = bytes.str();
      job.curves = map;
      job.units = false;
      job.kind = kind;
      const Outcome want = expect_same(job, p.filename().string() + " --curves " + map, {1, 64, 4096});
      ++compared;
      with_rows += want.rows > 0;
    }
  }
  EXPECT_GE(compared, 30u) << "the corpus's files with four curves or more";
  EXPECT_GE(with_rows, 20u);
}

TEST(LasBlocks, NullTriadValuesCommentsAndBlankLines) {
  Made m;
  m.rows = 9000;
  m.comment_every = 37;
  m.edit = [](std::size_t r, std::size_t k, std::string& t) {
    if ((r == 3 || r == 2500 || r == 8999) && k == 2) t = "-999.25";  // gravity: nothing computed
    if ((r == 4 || r == 6001) && k == 5) t = "-999.250";              // magnetic: no B (NULL as a number)
    if (r == 7000 && k == 7) t = "-999.25";                           // TEMP: not a triad
  };
  for (const Kind kind : {Kind::angles, Kind::spline, Kind::model}) {
    const Outcome want = expect_same(job_of(m, kind), "NULL triads, comments");
    EXPECT_EQ(want.error, "");
    EXPECT_EQ(want.rows, 9000u);
  }
}

TEST(LasBlocks, WrappedStepsWithCrlfAndQc) {
  Made m;
  m.rows = 6000;
  m.eol = "\r\n";
  m.wrap = true;
  m.comment_every = 101;
  m.edit = [](std::size_t r, std::size_t k, std::string& t) {
    if (r == 777 && k == 4) t = "-999.25";
  };
  Job job = job_of(m, Kind::spline);
  job.qc.g_total = 9.81;
  job.qc.b_total = 50000;
  job.qc.dip_deg = 60;
  const Outcome want = expect_same(job, "wrapped, CRLF, QC");
  EXPECT_EQ(want.error, "");
  job.kind = Kind::angles;
  job.digits = 2;
  expect_same(job, "wrapped, CRLF, QC, angles, 2 digits");
}

TEST(LasBlocks, AxisSignsMixedUnitsAndNoMagnetometer) {
  Made m;
  m.rows = 3000;
  m.magnetometer = false;
  m.edit = [](std::size_t r, std::size_t k, std::string& t) {
    if (k == 1) t = fmt::format("{}", std::stod(t) / 9.80665 * 1000.0);  // GX in mg
    if (r == 10 && k == 0) t = "+102.60";                                // off STEP: a warning
  };
  Job job = job_of(m, Kind::angles);
  job.text.replace(job.text.find("GX.m/s2"), 7, "GX.mg  ");
  job.curves = "gx=-GY,gy=GX,gz=GZ";
  const Outcome want = expect_same(job, "signs, units, no magnetometer");
  EXPECT_EQ(want.error, "");
  EXPECT_FALSE(want.warnings.empty()) << "the edited index steps off STEP";
}

TEST(LasBlocks, TheMagnitudeWarningOfTheFirstFramesGoesIntoTheHeader) {
  Made m;
  m.rows = 2500;
  m.g_unit = "g";  // values in m/s2: |G| about 9.8 g
  m.edit = [](std::size_t r, std::size_t k, std::string& t) {
    if (r % 3 == 0 && k == 1) t = "-999.25";  // a third without gravity: the sample reaches further
  };
  const Outcome want = expect_same(job_of(m), "implausible |G|");
  EXPECT_NE(want.out.find("warning: the median |G|"), std::string::npos);
  m.rows = 300;  // fewer frames than the sample: all of them, at the end
  expect_same(job_of(m), "a short log");
}

TEST(LasBlocks, ANullTheOutputMustChange) {
  Made m;
  m.rows = 5000;
  m.null = "0";  // plumb's curves take 0: written as -999.25
  m.edit = [](std::size_t r, std::size_t k, std::string& t) {
    if ((r == 40 || r == 4000) && k == 7) t = "0";
    if (r == 41 && k == 3) t = "0.000";
  };
  const Outcome want = expect_same(job_of(m), "NULL 0");
  EXPECT_EQ(want.error, "");
  EXPECT_NE(want.out.find("NULL changed from 0 to -999.25"), std::string::npos);
  m.null.reset();  // none declared: -999.25 added
  expect_same(job_of(m, Kind::angles), "no NULL");
}

TEST(LasBlocks, HeaderOnly) {
  Made m;
  m.rows = 0;
  const Outcome want = expect_same(job_of(m), "no depth step");
  EXPECT_EQ(want.rows, 0u);
  EXPECT_EQ(want.error, "");
}

// --- errors: the first in input order, as the frame path meets it ---------------

// Values of a made log replaced: curves first..last of step `row` (0-based)
// take `text`, or get it appended.
struct Edit {
  std::size_t row, first, last;
  std::string text;
  bool append = false;
};

struct ErrorCase {
  std::string name;
  std::vector<Edit> edits;
  std::string expect;            // a part of the error message
  std::size_t row = 0;           // the step whose line the error names
  std::string null = "-999.25";  // the log's NULL
  bool wrap = false;
  std::string tail;  // after the last step
};

const ErrorCase error_cases[] = {
    {"a bad value in a late block", {{11000, 2, 2, "1.2.3"}}, "curve GY: value '1.2.3' is not a number", 11000},
    {"a bad index late", {{9000, 0, 0, "x"}}, "index DEPT value 'x' is not a number", 9000},
    {"the value -999.25 where the NULL becomes it",
     {{10000, 7, 7, "-999.25"}},
     "would read back as the NULL",
     10000,
     "0"},
    // The frame path holds the first rows until their magnitudes are
    // checked: a later bad value there comes first.
    {"-999.25 in the first frames, a bad value after it",
     {{5, 7, 7, "-999.25"}, {20, 4, 4, "abc"}},
     "value 'abc' is not a number",
     20,
     "0"},
    {"-999.25 in the first frames", {{5, 7, 7, "-999.25"}}, "curve TEMP: the value -999.25 would read back", 5, "0"},
    // A G of zero length is refused before the next step is read (a live
    // feed's frame goes out without waiting for the next): its error comes
    // before the reader's error on that step.
    {"a zero G before a step with a value too many",
     {{8000, 1, 3, "0"}, {8001, 7, 7, " 5", true}},
     "gravity reading (0, 0, 0) has zero length",
     8000},
    {"a zero G alone", {{8000, 1, 3, "0"}, {8000, 2, 2, "-0"}}, "gravity reading (0, 0, 0) has zero length", 8000},
    {"a zero G beside a NULL magnetic value",
     {{7000, 1, 3, "0"}, {7000, 5, 5, "-999.25"}},
     "gravity reading has zero length",
     7000},
    {"a G whose magnitude overflows", {{9500, 1, 3, "1.5e308"}}, "gravity reading GX,GY,GZ: its magnitude", 9500},
    {"a B whose magnitude overflows", {{9600, 4, 6, "-1.5e308"}}, "magnetometer reading BX,BY,BZ", 9600},
    // No sum is checked in a step with a NULL: the kernel finds no |G|.
    {"a G that overflows beside a NULL magnetic value",
     {{9700, 1, 3, "1.5e308"}, {9700, 6, 6, "-999.25"}},
     "gravity reading GX,GY,GZ",
     9700},
    // A step with a NULL magnetic value reads no magnetic value.
    {"a bad magnetic value in a NULL step, then one in a step without",
     {{10500, 4, 4, "-999.25"}, {10500, 5, 5, "--1"}, {10600, 5, 5, "--1"}},
     "curve BY: value '--1'",
     10600},
    {"a wrapped step cut off at the end",
     {},
     "truncated: the depth step from line",
     0,
     "-999.25",
     true,
     "400.00\n1 2 3\n"},
};

TEST(LasBlocks, TheFirstErrorInInputOrderWithTheFramePathsMessageAndLine) {
  for (const ErrorCase& c : error_cases) {
    Made m;
    m.rows = c.wrap ? 3000 : 12000;
    m.null = c.null;
    m.wrap = c.wrap;
    m.tail = c.tail;
    m.edit = [&c](std::size_t r, std::size_t k, std::string& t) {
      for (const Edit& e : c.edits)
        if (e.row == r && k >= e.first && k <= e.last) t = e.append ? t + e.text : e.text;
    };
    const Outcome want = expect_same(job_of(m), c.name);
    EXPECT_NE(want.error.find(c.expect), std::string::npos) << c.name << ": " << want.error;
    if (!c.wrap)
      EXPECT_EQ(want.error.substr(0, want.error.find(": ")), fmt::format("made.las:{}", header_lines(m) + c.row + 1))
          << c.name;
  }
}

}  // namespace
}  // namespace plumb
