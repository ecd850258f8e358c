// A live feed through the plumb executable (docs/performance.md, "Live
// feeds"):
//   BM_LiveLatency/<command>  one `plumb angles - -o -` (or `plumb correct
//                             TABLE - -o -`) kept running on two pipes; each
//                             iteration writes one data row and waits until
//                             its output row has come back (poll(2)): the time
//                             from a frame's last input line to its output
//                             line, with plumb's own read, compute, write and
//                             flush and two pipe hops. Manual time per row;
//                             counters p50_us, p99_us, max_us over the rows.
//   BM_Throughput/<input>     the rows of the survey below into
//                             `plumb angles -o -` from a regular file or a
//                             pipe fed as fast as plumb reads, the output to a
//                             pipe drained as fast as it comes: rows per second
//                             of the whole run, start to exit (wall time).
// The rows: `plumb simulate survey --seed 1 --length 20000 --md-step 0.1
// --samples 1` (200,001 rows, 33 MB), made
// by the executable itself once; the table: `simulate stand --seed 1`,
// `calibrate`. PLUMB_EXE is the built executable.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

/// The work directory and its files, made once.
struct Files {
  fs::path dir;
  std::string header;             ///< the survey's lines up to its header
  std::vector<std::string> rows;  ///< its data lines, each with its '\n'
  std::string survey, table;
  Files() {
    dir = fs::temp_directory_path() / ("plumb-bench-live-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    survey = (dir / "survey.csv").string();
    table = (dir / "table.json").string();
    const std::string exe = PLUMB_EXE;
    const std::string cmds = exe + " simulate stand --seed 1 -o " + (dir / "stand.csv").string() + " && " + exe +
                             " calibrate " + (dir / "stand.csv").string() + " -o " + table + " && " + exe +
                             " simulate survey --seed 1 --length 20000 --md-step 0.1 --samples 1 -o " + survey +
                             " >/dev/null 2>&1";
    if (std::system(cmds.c_str()) != 0) throw std::runtime_error("cannot make the bench inputs");
    std::ifstream in(survey);
    std::string line;
    bool header_seen = false;
    while (std::getline(in, line)) {
      if (!header_seen) {
        header += line + "\n";
        header_seen = !line.empty() && line[0] != '#';
      } else {
        rows.push_back(line + "\n");
      }
    }
  }
  ~Files() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

Files& files() {
  static Files f;
  return f;
}

/// plumb with `args`, standard input from `in_fd`, standard output to
/// `out_fd` (both closed here), standard error to /dev/null.
pid_t spawn(const std::vector<std::string>& args, int in_fd, int out_fd) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_fd, 0);
  posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> argv{PLUMB_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, cargs[0], &actions, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(in_fd);
  ::close(out_fd);
  if (rc != 0) throw std::runtime_error("cannot run plumb");
  return pid;
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t k = ::write(fd, text.data() + done, text.size() - done);
    if (k <= 0) throw std::runtime_error("write to plumb failed");
    done += static_cast<std::size_t>(k);
  }
}

void BM_LiveLatency(benchmark::State& state, bool correct) {
  Files& f = files();
  ::signal(SIGPIPE, SIG_IGN);
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  std::vector<std::string> args = correct ? std::vector<std::string>{"correct", f.table, "-", "-o", "-"}
                                          : std::vector<std::string>{"angles", "-", "-o", "-"};
  const pid_t pid = spawn(args, in[0], out[1]);
  const int to = in[1], from = out[0];
  std::string got;
  char buf[1 << 16];
  std::size_t lines = 0;  // line ends received so far
  const auto wait_lines = [&](std::size_t want) {
    while (lines < want) {
      pollfd p{from, POLLIN, 0};
      if (::poll(&p, 1, 10000) <= 0) throw std::runtime_error("no output within 10 s");
      const ssize_t n = ::read(from, buf, sizeof buf);
      if (n <= 0) throw std::runtime_error("plumb ended");
      for (ssize_t i = 0; i < n; ++i) lines += buf[i] == '\n';
    }
  };
  // The header and a first row: the output's header (its '#' notes and the
  // column names) and the first row come back before the timing starts.
  write_all(to, f.header + f.rows[0]);
  std::string first;
  const auto non_comment_lines = [&] {
    std::size_t n = 0;
    std::istringstream s(first);
    for (std::string l; std::getline(s, l);)
      if (!s.eof() && !l.empty() && l[0] != '#') ++n;
    return n;
  };
  while (non_comment_lines() < 2) {
    pollfd p{from, POLLIN, 0};
    if (::poll(&p, 1, 10000) <= 0) throw std::runtime_error("no output within 10 s");
    const ssize_t n = ::read(from, buf, sizeof buf);
    if (n <= 0) throw std::runtime_error("plumb ended");
    first.append(buf, static_cast<std::size_t>(n));
  }
  lines = static_cast<std::size_t>(std::count(first.begin(), first.end(), '\n'));
  std::size_t next = 1;
  std::vector<double> times;  // each row's latency, s
  for (auto _ : state) {
    const std::string& row = f.rows[next % f.rows.size()];
    ++next;
    const auto t0 = std::chrono::steady_clock::now();
    write_all(to, row);
    wait_lines(lines + 1);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(seconds);
    times.push_back(seconds);
  }
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    state.counters["p50_us"] = 1e6 * times[times.size() / 2];
    state.counters["p99_us"] = 1e6 * times[times.size() * 99 / 100];
    state.counters["max_us"] = 1e6 * times.back();
  }
  ::close(to);
  while (::read(from, buf, sizeof buf) > 0) {
  }
  ::close(from);
  int status = 0;
  ::waitpid(pid, &status, 0);
  state.SetLabel(correct ? "correct" : "angles");
}

void BM_Throughput(benchmark::State& state, bool piped) {
  Files& f = files();
  ::signal(SIGPIPE, SIG_IGN);
  std::string all = f.header;
  for (const std::string& r : f.rows) all += r;
  std::size_t bytes = 0;
  for (auto _ : state) {
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    int in_fd = -1, feed = -1;
    if (piped) {
      int in[2];
      if (::pipe2(in, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
      in_fd = in[0];
      feed = in[1];
    } else {
      in_fd = ::open(f.survey.c_str(), O_RDONLY | O_CLOEXEC);
    }
    const pid_t pid =
        spawn({"angles", piped ? "-" : f.survey, "-o", "-"}, piped ? in_fd : ::open("/dev/null", O_RDONLY), out[1]);
    if (!piped) ::close(in_fd);
    std::thread feeder;
    if (piped)
      feeder = std::thread([&] {
        write_all(feed, all);
        ::close(feed);
      });
    char buf[1 << 16];
    ssize_t n;
    while ((n = ::read(out[0], buf, sizeof buf)) > 0) bytes += static_cast<std::size_t>(n);
    ::close(out[0]);
    if (feeder.joinable()) feeder.join();
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("plumb failed");
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.rows.size()));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * all.size()));
  state.SetLabel(piped ? "pipe" : "regular file");
}

BENCHMARK_CAPTURE(BM_LiveLatency, angles, false)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LiveLatency, correct, true)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Throughput, regular_file, false)->UseRealTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Throughput, pipe, true)->UseRealTime()->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
