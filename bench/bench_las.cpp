// Reading and writing a large LAS 2.0 log against the CSV path (docs/las.md;
// docs/performance.md, "LAS reading and writing"):
//   BM_CsvRead          csv::Reader over the samples as CSV: every row
//                       (next()), the six triad columns as numbers (number())
//   BM_LasRead          read_las of the same samples as LAS 2.0 (WRAP NO),
//                       then LasFile::numbers() for the six triad curves
//   BM_LasStream        LasReader over the same LAS: every depth step
//                       (next()), the six triad values parsed as numbers
//                       (csv::parse_number, as BM_CsvRead), nothing kept
//   BM_LasReadOnly      read_las alone (the curves kept as text)
//   BM_LasNumbers       LasFile::numbers() alone for the six triad curves
//   BM_LasWrite         write_las of the file read, with three appended
//                       curves of numbers (every 97th value absent: NULL)
//   BM_CsvWrite         csv::RowWriter writing the same ten columns
//
// The data: kRows depth steps, a depth index (0.1 m step, "{:.4f}") and six
// curves GX GY GZ (m/s2, "{:.6f}") and BX BY BZ (nT, "{:.2f}") drawn once
// with a fixed seed; the LAS data lines hold the same value texts as the CSV
// rows, separated by one space (as write_las writes them) instead of a
// comma. Both inputs are read from memory through the same non-copying
// stream buffer, and the writers write into a sink that only counts the
// bytes, so the file system is not timed. items_per_second is depth steps
// per second.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <random>
#include <streambuf>
#include <string>
#include <vector>

#include <plumb/io/csv.hpp>
#include <plumb/io/las.hpp>

#include "memory_streams.hpp"

namespace {

constexpr std::size_t kRows = 1'000'000;
constexpr std::uint64_t kSeed = 11;
constexpr const char* kTriad[6] = {"GX", "GY", "GZ", "BX", "BY", "BZ"};

struct Inputs {
  std::string las;
  std::string csv;
};

const Inputs& inputs() {
  static const Inputs out = [] {
    std::mt19937_64 rng(kSeed);
    std::normal_distribution<double> g(0.0, 0.3), b(0.0, 2000.0);
    Inputs in;
    in.las =
        "~VERSION INFORMATION\n"
        " VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0\n"
        " WRAP.   NO  : ONE LINE PER DEPTH STEP\n"
        "~WELL INFORMATION\n";
    in.las += fmt::format(" STRT.M  {:.4f} : START DEPTH\n STOP.M  {:.4f} : STOP DEPTH\n", 100.0,
                          100.0 + 0.1 * static_cast<double>(kRows - 1));
    in.las +=
        " STEP.M  0.1 : STEP\n"
        " NULL.   -999.25 : NULL VALUE\n"
        " WELL.   BENCH 1 : WELL\n"
        "~CURVE INFORMATION\n"
        " DEPT.M   : DEPTH\n"
        " GX.m/s2  : ACCELERATION X\n GY.m/s2  : ACCELERATION Y\n GZ.m/s2  : ACCELERATION Z\n"
        " BX.nT    : MAGNETIC FIELD X\n BY.nT    : MAGNETIC FIELD Y\n BZ.nT    : MAGNETIC FIELD Z\n"
        "~A\n";
    in.csv = "depth_m,GX,GY,GZ,BX,BY,BZ\n";
    std::string row;
    for (std::size_t r = 0; r < kRows; ++r) {
      row.clear();
      fmt::format_to(std::back_inserter(row), "{:.4f} {:.6f} {:.6f} {:.6f} {:.2f} {:.2f} {:.2f}\n",
                     100.0 + 0.1 * static_cast<double>(r), g(rng), g(rng), 9.8 + g(rng), 20000.0 + b(rng), b(rng),
                     45000.0 + b(rng));
      in.las += row;
      for (char& c : row)
        if (c == ' ') c = ',';
      in.csv += row;
    }
    return in;
  }();
  return out;
}

using bench::CountingBuf;
using bench::ViewBuf;

void set_counters(benchmark::State& state, std::size_t bytes) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kRows));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

void BM_CsvRead(benchmark::State& state) {
  const std::string& text = inputs().csv;
  for (auto _ : state) {
    ViewBuf buf(text);
    std::istream in(&buf);
    plumb::csv::Reader reader(in, "bench.csv");
    std::size_t cols[6];
    for (int k = 0; k < 6; ++k) cols[k] = reader.require(kTriad[k]);
    plumb::csv::Row row;
    double sum = 0;
    while (reader.next(row))
      for (std::size_t c : cols) sum += reader.number(row, c);
    benchmark::DoNotOptimize(sum);
    if (reader.rows_read() != kRows) state.SkipWithError("wrong row count");
  }
  set_counters(state, text.size());
}
BENCHMARK(BM_CsvRead)->Unit(benchmark::kMillisecond);

void BM_LasRead(benchmark::State& state) {
  const std::string& text = inputs().las;
  for (auto _ : state) {
    ViewBuf buf(text);
    std::istream in(&buf);
    const plumb::LasFile las = plumb::read_las(in, "bench.las");
    double sum = 0;
    for (const char* mnemonic : kTriad)
      for (const std::optional<double>& v : las.numbers(*las.find_curve(mnemonic))) sum += v.value_or(0.0);
    benchmark::DoNotOptimize(sum);
    if (las.rows() != kRows) state.SkipWithError("wrong row count");
  }
  set_counters(state, text.size());
}
BENCHMARK(BM_LasRead)->Unit(benchmark::kMillisecond);

void BM_LasStream(benchmark::State& state) {
  const std::string& text = inputs().las;
  for (auto _ : state) {
    ViewBuf buf(text);
    std::istream in(&buf);
    plumb::LasReader reader(in, "bench.las");
    std::size_t cols[6];
    for (int k = 0; k < 6; ++k) cols[k] = *reader.header().find_curve(kTriad[k]);
    std::vector<std::string_view> values;
    std::size_t line = 0;
    double sum = 0;
    while (reader.next(values, line))
      for (std::size_t c : cols) sum += plumb::csv::parse_number(values[c]).value_or(0.0);
    benchmark::DoNotOptimize(sum);
    if (reader.rows() != kRows) state.SkipWithError("wrong row count");
  }
  set_counters(state, text.size());
}
BENCHMARK(BM_LasStream)->Unit(benchmark::kMillisecond);

void BM_LasReadOnly(benchmark::State& state) {
  const std::string& text = inputs().las;
  for (auto _ : state) {
    ViewBuf buf(text);
    std::istream in(&buf);
    const plumb::LasFile las = plumb::read_las(in, "bench.las");
    benchmark::DoNotOptimize(las.curves.back().text.back());
    if (las.rows() != kRows) state.SkipWithError("wrong row count");
  }
  set_counters(state, text.size());
}
BENCHMARK(BM_LasReadOnly)->Unit(benchmark::kMillisecond);

void BM_LasNumbers(benchmark::State& state) {
  ViewBuf buf(inputs().las);
  std::istream in(&buf);
  const plumb::LasFile las = plumb::read_las(in, "bench.las");
  for (auto _ : state) {
    double sum = 0;
    for (const char* mnemonic : kTriad)
      for (const std::optional<double>& v : las.numbers(*las.find_curve(mnemonic))) sum += v.value_or(0.0);
    benchmark::DoNotOptimize(sum);
  }
  set_counters(state, inputs().las.size());
}
BENCHMARK(BM_LasNumbers)->Unit(benchmark::kMillisecond);

// Three computed curves, as `plumb angles` appends them.
std::vector<plumb::LasAppendedCurve> appended_curves() {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  std::vector<plumb::LasAppendedCurve> out = {
      {"INC", "deg", "INCLINATION", {}}, {"TF", "deg", "TOOLFACE", {}}, {"AZI", "deg", "AZIMUTH", {}}};
  for (plumb::LasAppendedCurve& c : out) {
    c.values.resize(kRows);
    for (std::size_t r = 0; r < kRows; ++r)
      if (r % 97 != 0) c.values[r] = angle(rng);
  }
  return out;
}

void BM_LasWrite(benchmark::State& state) {
  ViewBuf buf(inputs().las);
  std::istream in(&buf);
  const plumb::LasFile las = plumb::read_las(in, "bench.las");
  const std::vector<plumb::LasAppendedCurve> appended = appended_curves();
  std::size_t bytes = 0;
  for (auto _ : state) {
    CountingBuf sink;
    std::ostream out(&sink);
    plumb::write_las(out, las, appended);
    bytes = sink.bytes;
    benchmark::DoNotOptimize(bytes);
  }
  set_counters(state, bytes);
}
BENCHMARK(BM_LasWrite)->Unit(benchmark::kMillisecond);

void BM_CsvWrite(benchmark::State& state) {
  ViewBuf buf(inputs().las);
  std::istream in(&buf);
  const plumb::LasFile las = plumb::read_las(in, "bench.las");
  const std::vector<plumb::LasAppendedCurve> appended = appended_curves();
  std::size_t bytes = 0;
  for (auto _ : state) {
    CountingBuf sink;
    std::ostream out(&sink);
    plumb::csv::RowWriter writer(out);
    for (std::size_t r = 0; r < kRows; ++r) {
      for (const plumb::LasCurve& c : las.curves) writer.text(c.text[r]);
      for (const plumb::LasAppendedCurve& c : appended)
        if (c.values[r])
          writer.number(*c.values[r]);
        else
          writer.text("");
      writer.end_row();
    }
    writer.flush();
    bytes = sink.bytes;
    benchmark::DoNotOptimize(bytes);
  }
  set_counters(state, bytes);
}
BENCHMARK(BM_CsvWrite)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
