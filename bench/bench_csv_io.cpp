// The limits of the CSV path of `plumb angles` / `plumb correct` (docs/
// performance.md, "Speed against a NumPy script"): how fast one core can
// read, split, parse and format the text, apart from everything else.
//   BM_ReadFile        read(2) of the input file in 1 MiB blocks (warm page
//                      cache), nothing done with the bytes
//   BM_FindLines       memchr for every line end of the text in memory
//   BM_ParseFromChars  every data line split at its commas (memchr), the six
//                      triad fields parsed by std::from_chars
//   BM_ParseNumber     the same with csv::parse_number (plumb's strict rule)
//   BM_FormatAngles    the computed columns of `plumb correct` per frame:
//                      six angles by csv::append_fixed (6 decimals), |G| and
//                      |B| by csv::append_significant (9 digits), commas, a
//                      flag word and the line end, into one buffer
//   BM_FormatFmt       the same text by fmt::format_to("{:.6f}" / "{:.9g}")
//   BM_AppendFixed, BM_AppendSignificant  one angle / one |B| per call, to
//                      split BM_FormatAngles (items_per_second: numbers)
// The text: the file named by the environment variable PLUMB_SPEED_CSV
// (bench/run_speed.sh passes its input, md + six triad columns), else 1,000,000
// lines of the same shape made here with a fixed seed (md "%.2f", triads
// "%.7g" of a near-vertical tool: m/s^2 and nT). bytes_per_second is bytes of
// input (for the formatters: input bytes per frame times frames, the rate
// at which the format would keep up with the input); out_bytes/s the text
// made. items_per_second is lines (frames) per second.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/io/csv.hpp>

namespace {

constexpr std::size_t kLines = 1'000'000;

const char* input_path() {
  const char* p = std::getenv("PLUMB_SPEED_CSV");
  return p && *p ? p : nullptr;
}

// The text after the header (data lines only) and the header's columns of
// the six triads.
struct Input {
  std::string text;
  std::size_t lines = 0;
  int cols[6] = {};
};

const Input& input() {
  static const Input in = [] {
    Input r;
    std::string all;
    if (const char* p = input_path()) {
      std::ifstream f(p, std::ios::binary);
      std::ostringstream s;
      s << f.rdbuf();
      all = s.str();
    } else {
      std::mt19937_64 rng(5);
      std::normal_distribution<double> n(0.0, 1.0);
      all = "md,gx,gy,gz,bx,by,bz\n";
      for (std::size_t i = 0; i < kLines; ++i)
        all += fmt::format("{:.2f},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g}\n", 0.01 * double(i), 0.05 * n(rng),
                           0.05 * n(rng), 9.81 + 1e-3 * n(rng), -15000 + 50 * n(rng), 8000 + 50 * n(rng),
                           47000 + 50 * n(rng));
    }
    // The header: the first line that is not a comment; comments after it are
    // not expected in this input (run_speed.sh writes none).
    std::size_t pos = 0;
    while (pos < all.size() && all[pos] == '#') pos = all.find('\n', pos) + 1;
    const std::size_t end = all.find('\n', pos);
    const std::string header = all.substr(pos, end - pos);
    const char* names[6] = {"gx", "gy", "gz", "bx", "by", "bz"};
    std::vector<std::string> fields = *plumb::csv::split_line(header);
    for (int k = 0; k < 6; ++k) {
      r.cols[k] = -1;
      for (std::size_t c = 0; c < fields.size(); ++c)
        if (fields[c] == names[k]) r.cols[k] = int(c);
    }
    r.text = all.substr(end + 1);
    for (char c : r.text) r.lines += c == '\n';
    return r;
  }();
  return in;
}

void BM_ReadFile(benchmark::State& state) {
  const char* p = input_path();
  if (!p) {
    state.SkipWithError("set PLUMB_SPEED_CSV to a file");
    return;
  }
  std::vector<char> buf(1 << 20);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const int fd = ::open(p, O_RDONLY);
    if (fd < 0) {
      state.SkipWithError("cannot open PLUMB_SPEED_CSV");
      return;
    }
    ssize_t n;
    while ((n = ::read(fd, buf.data(), buf.size())) > 0) bytes += std::size_t(n);
    ::close(fd);
    benchmark::DoNotOptimize(buf.data());
  }
  state.SetBytesProcessed(std::int64_t(bytes));
}

void BM_FindLines(benchmark::State& state) {
  const Input& in = input();
  std::size_t lines = 0;
  for (auto _ : state) {
    const char* p = in.text.data();
    const char* end = p + in.text.size();
    while (const void* nl = std::memchr(p, '\n', std::size_t(end - p))) {
      p = static_cast<const char*>(nl) + 1;
      ++lines;
    }
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(std::int64_t(lines));
  state.SetBytesProcessed(std::int64_t(state.iterations() * in.text.size()));
}

// Every line's fields by memchr, the six triad fields given to `parse`.
template <class Parse>
void parse_lines(benchmark::State& state, Parse&& parse) {
  const Input& in = input();
  for (int c : in.cols)
    if (c < 0) {
      state.SkipWithError("the input has no gx..bz column");
      return;
    }
  int want[64] = {};
  for (int k = 0; k < 6; ++k) want[in.cols[k]] = k + 1;
  double sum = 0;
  for (auto _ : state) {
    const char* p = in.text.data();
    const char* end = p + in.text.size();
    double v[6];
    while (p < end) {
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
      if (!eol) eol = end;
      int col = 0;
      while (true) {
        const char* comma = static_cast<const char*>(std::memchr(p, ',', std::size_t(eol - p)));
        const char* f_end = comma ? comma : eol;
        if (col < 64 && want[col]) v[want[col] - 1] = parse(std::string_view(p, std::size_t(f_end - p)));
        ++col;
        if (!comma) break;
        p = comma + 1;
      }
      sum += v[0] + v[5];
      p = eol + 1;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * in.lines));
  state.SetBytesProcessed(std::int64_t(state.iterations() * in.text.size()));
}

void BM_ParseFromChars(benchmark::State& state) {
  parse_lines(state, [](std::string_view f) {
    double x = 0;
    std::from_chars(f.data(), f.data() + f.size(), x);
    return x;
  });
}

void BM_ParseNumber(benchmark::State& state) {
  parse_lines(state, [](std::string_view f) { return plumb::csv::parse_number(f).value_or(0.0); });
}

// The values of 65,536 frames, as a survey near vertical gives them.
struct Values {
  std::vector<double> angle[6], g, b;
};
const Values& values() {
  static const Values v = [] {
    Values r;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 65536; ++i) {
      r.angle[0].push_back(20 * u(rng));       // inc
      r.angle[1].push_back(360 * u(rng));      // tf
      r.angle[2].push_back(360 * u(rng));      // azi
      r.angle[3].push_back(60 + 20 * u(rng));  // dip
      r.angle[4].push_back(360 * u(rng));      // tf_corr
      r.angle[5].push_back(360 * u(rng));      // azi_corr
      r.g.push_back(9.81 + 1e-3 * u(rng));
      r.b.push_back(50000 + 100 * u(rng));
    }
    return r;
  }();
  return v;
}

template <class Format>
void format_frames(benchmark::State& state, Format&& format) {
  const Values& v = values();
  const Input& in = input();
  const double in_bytes_per_line = double(in.text.size()) / double(in.lines);
  std::string out;
  out.reserve(1 << 22);
  std::size_t frames = 0, made = 0;
  for (auto _ : state) {
    out.clear();
    for (std::size_t i = 0; i < v.g.size(); ++i) format(out, v, i);
    frames += v.g.size();
    made += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(std::int64_t(frames));
  state.SetBytesProcessed(std::int64_t(double(frames) * in_bytes_per_line));
  state.counters["out_bytes/s"] = benchmark::Counter(double(made), benchmark::Counter::kIsRate);
}

void BM_FormatAngles(benchmark::State& state) {
  format_frames(state, [](std::string& out, const Values& v, std::size_t i) {
    constexpr double wrap[6] = {0, 360, 360, 0, 360, 360};
    for (int k = 0; k < 3; ++k) {
      out += ',';
      plumb::csv::append_fixed(out, v.angle[k][i], 6, wrap[k]);
    }
    out += ',';
    plumb::csv::append_significant(out, v.g[i], 9);
    out += ',';
    plumb::csv::append_significant(out, v.b[i], 9);
    for (int k = 3; k < 6; ++k) {
      out += ',';
      plumb::csv::append_fixed(out, v.angle[k][i], 6, wrap[k]);
    }
    out += ",corrected\n";
  });
}

void BM_FormatFmt(benchmark::State& state) {
  format_frames(state, [](std::string& out, const Values& v, std::size_t i) {
    fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6f},{:.6f},{:.9g},{:.9g},{:.6f},{:.6f},{:.6f},corrected\n",
                   v.angle[0][i], v.angle[1][i], v.angle[2][i], v.g[i], v.b[i], v.angle[3][i], v.angle[4][i],
                   v.angle[5][i]);
  });
}

// One number per call, to split BM_FormatAngles: items_per_second is numbers.
template <class Append>
void format_numbers(benchmark::State& state, const std::vector<double>& x, Append&& append) {
  std::string out;
  out.reserve(1 << 21);
  std::size_t n = 0;
  for (auto _ : state) {
    out.clear();
    for (double v : x) append(out, v);
    n += x.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(std::int64_t(n));
}

void BM_AppendFixed(benchmark::State& state) {
  format_numbers(state, values().angle[1],
                 [](std::string& out, double v) { plumb::csv::append_fixed(out, v, 6, 360); });
}

void BM_AppendSignificant(benchmark::State& state) {
  format_numbers(state, values().b, [](std::string& out, double v) { plumb::csv::append_significant(out, v, 9); });
}

BENCHMARK(BM_ReadFile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FindLines)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseFromChars)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseNumber)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FormatAngles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FormatFmt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AppendFixed)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AppendSignificant)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
