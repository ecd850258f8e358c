// `plumb correct` LAS -> LAS against CSV -> CSV on the same frames, at the
// library level: the two block paths of the log pipeline, each from its
// header to its last row (docs/performance.md):
//   BM_CsvToCsv/threads:N  csv::Reader's header, FrameReader, the CSV writer
//                          and its header, correct_csv_blocks (the data rows
//                          in blocks on N threads, src/io/csv_blocks.hpp)
//   BM_LasToLas/threads:N  LasRows' header, the triad curves and their units,
//                          FrameReader, the streaming LAS writer,
//                          correct_las_blocks (the first 1000 frames' median
//                          |G| and |B| checked into the header, as the CLI
//                          does; the depth steps in blocks on N threads,
//                          src/io/las_blocks.hpp), the writer's finish
// The frames: those of `plumb simulate survey --seed 1 --md-step 0.01
// --length 2999.99 --samples 1` (simulate_survey of the default sensor,
// kFrames of them), their values as the simulator writes them (shortest
// round trip), as md,gx,gy,gz,bx,by,bz (CSV) and as DEPT, GX GY GZ (m/s2),
// BX BY BZ (nT) in LAS 2.0, one blank between values: the same texts, the
// files bench/run_las_vs_csv.sh makes. The table: `simulate stand --seed 1`
// as calibrate builds it (build_table, its residual model); method spline.
// Both inputs are read from memory through the same non-copying stream
// buffer and both outputs go to a sink that counts the bytes (the file
// system is not timed). Wall time (UseRealTime); items_per_second is frames
// per second. bench/run_las_blocks.sh runs the two side by side and gives
// the ratio.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/correction_flags.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/las.hpp>
#include <plumb/io/well_log.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "core/median.hpp"
#include "io/csv_blocks.hpp"
#include "io/frame_text.hpp"
#include "io/las_blocks.hpp"
#include "memory_streams.hpp"

namespace {

constexpr std::size_t kFrames = 300'000;

struct Inputs {
  std::string csv, las;
};

const Inputs& inputs() {
  static const Inputs out = [] {
    plumb::SurveyPlan plan;
    plan.md_step_m = 0.01;
    plan.length_m = 0.01 * double(kFrames - 1);
    plan.samples_per_frame = 1;
    const auto frames = plumb::simulate_survey(plumb::default_sensor(), plan, 1);
    Inputs in;
    in.csv = "md,gx,gy,gz,bx,by,bz\n";
    in.las =
        "~Version information\n"
        " VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0\n"
        " WRAP.   NO  : ONE LINE PER DEPTH STEP\n"
        "~Well information\n"
        " STRT.m " +
        plumb::csv::format_number(frames.front().md_m) + " : START DEPTH\n STOP.m " +
        plumb::csv::format_number(frames.back().md_m) +
        " : STOP DEPTH\n"
        " STEP.m 0.01 : STEP\n"
        " NULL.   -999.25 : NULL VALUE\n"
        " WELL.   BENCH : WELL\n"
        "~Curve information\n"
        " DEPT.m : measured depth\n"
        " GX.m/s2 : accelerometer x\n GY.m/s2 : accelerometer y\n GZ.m/s2 : accelerometer z\n"
        " BX.nT : magnetometer x\n BY.nT : magnetometer y\n BZ.nT : magnetometer z\n"
        "~A\n";
    for (const plumb::SurveyFrame& f : frames) {
      const double v[7] = {f.md_m,        f.reading.g.x, f.reading.g.y, f.reading.g.z,
                           f.reading.b.x, f.reading.b.y, f.reading.b.z};
      for (int k = 0; k < 7; ++k) {
        const std::string t = plumb::csv::format_number(v[k]);
        in.csv += t + (k < 6 ? ',' : '\n');
        in.las += t + (k < 6 ? ' ' : '\n');
      }
    }
    return in;
  }();
  return out;
}

const plumb::Corrector& corrector() {
  static const plumb::Corrector c = [] {
    plumb::CalibrationTable t = plumb::build_table(
        plumb::stand_positions(plumb::simulate_stand(plumb::default_sensor(), plumb::StandPlan{}, 1), "stand.csv"), {},
        "stand.csv");
    t.model = plumb::fit_residual_model(t);
    return plumb::Corrector(t, {plumb::InterpolationMethod::spline, plumb::Extrapolation::inverse_sine, {}},
                            "table.json");
  }();
  return c;
}

// correct's computed columns (apps/plumb/cmd_correct.cpp), in LAS and CSV.
std::vector<plumb::LogColumn> correct_columns() {
  std::vector<plumb::LogColumn> out;
  const char* names[][2] = {{"inc_deg", "INC"}, {"tf_deg", "TF"},   {"azi_deg", "AZI"},      {"gtotal", "GTOT"},
                            {"btotal", "BTOT"}, {"dip_deg", "DIP"}, {"tf_corr_deg", "TF_C"}, {"azi_corr_deg", "AZI_C"}};
  for (const auto& n : names) out.push_back({n[0], n[1], "", "", {}});
  out.push_back({"flags", "FLAG", "", "", [](unsigned f) { return plumb::correction_flag_words(f); }});
  return out;
}

constexpr plumb::FrameTextFormat kFormat{plumb::default_angle_digits, {false, true, false, false}};

// Times run(in, out, threads), which reads the log `text` from `in`, writes
// its output to `out` and returns the rows it wrote.
template <class Run>
void time_runs(benchmark::State& state, const std::string& text, Run&& run) {
  const auto threads = static_cast<unsigned>(state.range(0));
  std::size_t out_bytes = 0;
  for (auto _ : state) {
    bench::ViewBuf in_buf(text);
    std::istream in(&in_buf);
    bench::CountingBuf sink;
    std::ostream out(&sink);
    if (run(in, out, threads) != kFrames) state.SkipWithError("wrong row count");
    out_bytes = sink.bytes;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kFrames));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["out_bytes"] = double(out_bytes);
}

plumb::BlockWriter writing_to(std::ostream& out) {
  return [&out](std::string_view t) { out.write(t.data(), static_cast<std::streamsize>(t.size())); };
}

void BM_CsvToCsv(benchmark::State& state) {
  const plumb::Corrector& table = corrector();
  const plumb::FlagWords words("");
  time_runs(state, inputs().csv, [&](std::istream& in, std::ostream& out, unsigned threads) {
    plumb::csv::Reader reader(in, "log.csv");
    const plumb::FrameReader frames(reader, plumb::AxisMap{}, 1);
    const auto writer = plumb::make_log_writer(plumb::LogFormat::csv, out, reader, {}, correct_columns(), true);
    writer->finish();  // the header; the rows go past the writer
    const plumb::CsvBlockJob job{&reader, &frames, &table, kFormat, &words, nullptr, {threads}};
    return plumb::correct_csv_blocks(in, job, writing_to(out));
  });
}

void BM_LasToLas(benchmark::State& state) {
  const plumb::Corrector& table = corrector();
  time_runs(state, inputs().las, [&](std::istream& in, std::ostream& out, unsigned threads) {
    plumb::LasRows rows(plumb::LasReader(in, "log.las"));
    const plumb::AxisMap axes = plumb::resolve_las_curves(rows, plumb::AxisMap{});
    const plumb::LasRows::Units units = rows.set_triads(axes);
    const plumb::FrameReader frames(rows, axes, 1);
    const auto writer = plumb::make_log_writer(plumb::LogFormat::las, out, rows, {}, correct_columns(), true);
    plumb::LasBlockJob job{&rows, &frames, writer.get(), &table, kFormat, nullptr, {threads}, 1000, {}};
    job.before_rows = [&](const std::vector<double>& g, const std::vector<double>& b) {
      // The CLI's check of the first frames' median |G| and |B| against the units.
      std::vector<double> g_sample = g, b_sample;
      for (double v : b)
        if (!std::isnan(v)) b_sample.push_back(v);
      const auto b_median = b_sample.empty() ? std::nullopt : std::optional<double>(plumb::median(b_sample));
      if (const auto w = plumb::implausible_magnitudes(units, plumb::median(g_sample), b_median))
        writer->note("warning: " + *w);
    };
    const std::size_t n = plumb::correct_las_blocks(job, writing_to(out));
    writer->finish();
    return n;
  });
}

// 1 and 2 threads; wall time, and the CPU time of every thread.
void on_threads(benchmark::internal::Benchmark* b) {
  b->ArgName("threads")->Arg(1)->Arg(2)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_CsvToCsv)->Apply(on_threads);
BENCHMARK(BM_LasToLas)->Apply(on_threads);

}  // namespace

BENCHMARK_MAIN();
