// Live feeds (docs/cli.md, "Inputs and outputs"; docs/logging.md, "Live
// feeds"): every input read once, whatever it is - a FIFO, a process
// substitution of cat or zcat, /dev/stdin and - piped - gives the bytes the
// same log gives from a regular file; a live input's rows come out on a
// pipe while the input is still open, each as soon as its frame is complete
// (a row, an averaged frame, a smoothed row once its window is full); a
// followed file ends at the idle time or at a signal, its output whole; and
// the demo's step ends with the demo. The truth: the regular file's run, and
// the operating system's (poll(2) on the output pipe, /proc, stat(2)).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"

extern char** environ;

namespace plumb::test {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

/// The inputs every case reads, made once by plumb itself.
class CliLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto must = [](const std::vector<std::string>& args) {
      const CliResult r = run_plumb(args);
      ASSERT_EQ(r.exit_code, 0) << r.err;
    };
    must({"simulate", "stand", "--samples", "20", "-o", f("stand.csv")});
    must({"calibrate", f("stand.csv"), "-o", f("table.json")});
    must({"simulate", "check", "--samples", "3", "-o", f("check.csv")});
    // A LAS log of the same rows (plumb's own writer), and the CSV without
    // its extension: the format told by the content.
    must({"angles", f("check.csv"), "-o", f("check.las")});
    fs::copy_file(f("check.csv"), f("check_csv"));
    fs::copy_file(f("check.las"), f("check_las"));
    ASSERT_EQ(std::system(("gzip -c " + f("check.csv") + " > " + f("check.csv.gz")).c_str()), 0);
    ASSERT_EQ(std::system(("gzip -c " + f("check.las") + " > " + f("check.las.gz")).c_str()), 0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string f(const std::string& name) { return dir_->file(name); }
  static TempDir* dir_;
};
TempDir* CliLive::dir_ = nullptr;

/// `script` run by bash, PLUMB set to the executable; stdout and stderr
/// captured.
CliResult bash(const std::string& script) {
  TempDir io;
  const std::string cmd =
      "PLUMB='" + plumb_executable() + "' bash -c '" + script + "' >" + io.file("out") + " 2>" + io.file("err");
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(io.file("out"));
  r.err = read_file(io.file("err"));
  return r;
}

/// plumb running with a pipe on its standard input and one on its standard
/// output (standard error into a file): a live feed and its reader.
class LivePlumb {
 public:
  explicit LivePlumb(const std::vector<std::string>& args) {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in[0], 0);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_addopen(&actions, 2, err_.file("err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<std::string> argv{plumb_executable()};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargs;
    for (auto& a : argv) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    const int rc = posix_spawn(&pid_, cargs[0], &actions, &attr, cargs.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(in[0]);
    ::close(out[1]);
    to_ = in[1];
    from_ = out[0];
    if (rc != 0) throw std::runtime_error("cannot run plumb");
  }
  ~LivePlumb() {
    close_input();
    if (from_ >= 0) ::close(from_);
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  void feed(const std::string& text) {
    ASSERT_EQ(::write(to_, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  }
  void close_input() {
    if (to_ >= 0) ::close(to_);
    to_ = -1;
  }
  /// Reads the output until it holds `lines` line ends or `timeout_s`
  /// passes; what has come so far.
  const std::string& read_lines(std::size_t lines, double timeout_s) {
    const auto end = clock_type::now() + std::chrono::duration<double>(timeout_s);
    while (std::count(out_.begin(), out_.end(), '\n') < static_cast<std::ptrdiff_t>(lines)) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - clock_type::now()).count();
      if (left <= 0) break;
      pollfd p{from_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) break;
      char buf[4096];
      const ssize_t n = ::read(from_, buf, sizeof buf);
      if (n <= 0) break;
      out_.append(buf, static_cast<std::size_t>(n));
    }
    return out_;
  }
  /// `rest` fed (from a thread: the output is read meanwhile, so that
  /// neither pipe fills), the input closed, the rest of the output read; the
  /// exit status.
  int finish(const std::string& rest = {}) {
    std::thread feeder([&] {
      std::size_t done = 0;
      while (done < rest.size()) {
        const ssize_t k = ::write(to_, rest.data() + done, rest.size() - done);
        if (k <= 0) break;
        done += static_cast<std::size_t>(k);
      }
      close_input();
    });
    char buf[4096];
    ssize_t n;
    while ((n = ::read(from_, buf, sizeof buf)) > 0) out_.append(buf, static_cast<std::size_t>(n));
    feeder.join();
    return wait();
  }
  const std::string& out() const { return out_; }
  std::string err() const { return read_file(err_.file("err")); }

 private:
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  TempDir err_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  std::string out_;
};

/// The header (comments included) and the data lines of a CSV text.
struct CsvLines {
  std::string header;  ///< every line up to and including the header
  std::vector<std::string> rows;
};
CsvLines split_csv(const std::string& text) {
  CsvLines out;
  std::istringstream in(text);
  std::string line;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (!header_seen) {
      out.header += line + "\n";
      header_seen = !line.empty() && line[0] != '#';
    } else {
      out.rows.push_back(line + "\n");
    }
  }
  return out;
}

/// `text` without its line that names the LAS input ("# LAS file NAME (VERS
/// ...)": the one line where the name the input was given by shows).
std::string without_input_name(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line))
    if (line.rfind("# LAS file ", 0) != 0) out += line + "\n";
  return out;
}

/// `text` without its line that holds a table's "content_sha256".
std::string without_content_digest(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line))
    if (line.find("\"content_sha256\"") == std::string::npos) out += line + "\n";
  return out;
}

std::size_t line_ends(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

// ------------------------------------------------------------- read once

TEST_F(CliLive, EveryInputGivesTheRegularFilesBytes) {
  struct Run {
    std::string name;
    std::vector<std::string> head;  ///< the command before the input
    std::string file;               ///< the regular file
  };
  const std::vector<Run> runs = {
      {"angles csv", {"angles"}, f("check.csv")},
      {"angles las", {"angles"}, f("check.las")},
      {"correct csv", {"correct", f("table.json")}, f("check.csv")},
      {"correct las", {"correct", f("table.json")}, f("check.las")},
      {"correct csv averaged", {"correct", f("table.json"), "--average", "4"}, f("check.csv")},
  };
  for (const Run& run : runs) {
    SCOPED_TRACE(run.name);
    std::vector<std::string> args = run.head;
    args.push_back(run.file);
    args.insert(args.end(), {"--format", "csv", "-o", "-"});
    const CliResult want = run_plumb(args);
    ASSERT_EQ(want.exit_code, 0) << want.err;
    ASSERT_GT(line_ends(want.out), 10u);
    std::string cmd = "\"$PLUMB\"";
    for (const std::string& a : run.head) cmd += " " + a;
    const std::string tail = " --format csv -o -";
    const std::string bare = run.file.substr(0, run.file.size() - 4) + "_" + run.file.substr(run.file.size() - 3);
    const std::map<std::string, std::string> cases = {
        {"a name without extension (the content tells)", cmd + " " + bare + tail},
        {"<(cat f)", cmd + " <(cat " + run.file + ")" + tail},
        {"<(zcat f.gz)", cmd + " <(zcat " + run.file + ".gz)" + tail},
        {"cat f | /dev/stdin", "cat " + run.file + " | " + cmd + " /dev/stdin" + tail},
        {"zcat f.gz | -", "zcat " + run.file + ".gz | " + cmd + " -" + tail},
        {"a FIFO", "mkfifo \"$D/fifo\" && { cat " + run.file + " > \"$D/fifo\" & } && " + cmd + " \"$D/fifo\"" + tail},
    };
    for (const auto& [what, script] : cases) {
      SCOPED_TRACE(what);
      TempDir d;
      const CliResult got = bash("D=" + d.path().string() + "; " + script);
      EXPECT_EQ(got.exit_code, 0) << got.err;
      EXPECT_EQ(without_input_name(got.out), without_input_name(want.out));
      if (run.file.ends_with(".csv")) EXPECT_EQ(got.out, want.out);
    }
  }
}

TEST_F(CliLive, EveryCommandThatReadsALogReadsAFifo) {
  const CliResult st = run_plumb({"simulate", "stationary", "--duration", "20", "-o", f("stationary.csv")});
  ASSERT_EQ(st.exit_code, 0) << st.err;
  const std::vector<std::pair<std::vector<std::string>, std::string>> runs = {
      {{"noise", "IN", "--average", "10", "-o", "-"}, f("stationary.csv")},
      {{"calibrate", "IN", "-o", "-"}, f("stand.csv")},
      {{"evaluate", f("table.json"), "IN"}, f("check.csv")},
  };
  for (const auto& [run, file] : runs) {
    SCOPED_TRACE(run.front());
    TempDir d;
    const std::string fifo = d.file("in.csv");
    std::vector<std::string> args = run;
    std::replace(args.begin(), args.end(), std::string("IN"), file);
    CliResult want = run_plumb(args);
    ASSERT_EQ(want.exit_code, 0) << want.err;
    // The input's name, where the output gives it, is the FIFO's.
    for (std::size_t at; (at = want.out.find(file)) != std::string::npos;) want.out.replace(at, file.size(), fifo);
    std::string cmd = "\"$PLUMB\"";
    for (const std::string& a : run) cmd += " " + (a == "IN" ? fifo : a);
    const CliResult got = bash("mkfifo " + fifo + " && { cat " + file + " > " + fifo + " & } && " + cmd);
    EXPECT_EQ(got.exit_code, 0) << got.err;
    // (A table's content digest covers its source's name, which differs.)
    EXPECT_EQ(without_content_digest(got.out), without_content_digest(want.out));
  }
}

TEST_F(CliLive, AFifoWithAnErrorGivesOneLineAndNoOutput) {
  TempDir d;
  const CliResult r = bash("mkfifo " + d.file("f") + " && { printf \"gx,gy\\n1,2\\n\" > " + d.file("f") +
                           " & } && \"$PLUMB\" angles " + d.file("f") + " -o " + d.file("out.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + d.file("f") + ":1: missing required column 'gz'\n");
  EXPECT_FALSE(fs::exists(d.file("out.csv")));
}

// ---------------------------------------------------------- streaming out

// Each case: the rows go in one by one on a pipe that stays open; every
// output row must come before the next input row is written (within 10 s:
// a held-back output never comes before the input ends), and the whole
// output equals the regular file's.
TEST_F(CliLive, EachFrameComesOutAsSoonAsItIsComplete) {
  const CsvLines input = split_csv(read_file(f("check.csv")));
  ASSERT_GE(input.rows.size(), 40u);
  struct Case {
    std::string name;
    std::vector<std::string> head;
    std::size_t rows_per_output;  ///< input rows per output row (an averaged frame)
    std::size_t lag;              ///< output rows that wait for later input (the smoothing window's half)
  };
  // check.csv: stations of 3 rows (--samples 3): --average 3 is one frame a station.
  const std::vector<Case> cases = {
      {"angles (the threaded block path)", {"angles", "--threads", "2"}, 1, 0},
      {"correct", {"correct", f("table.json")}, 1, 0},
      {"correct --average 3", {"correct", f("table.json"), "--average", "3"}, 3, 0},
      {"correct --smooth 3", {"correct", f("table.json"), "--smooth", "3"}, 1, 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<std::string> args = c.head;
    args.insert(args.end(), {f("check.csv"), "-o", "-"});
    const CliResult want = run_plumb(args);
    ASSERT_EQ(want.exit_code, 0) << want.err;
    const CsvLines want_lines = split_csv(want.out);

    args = c.head;
    args.insert(args.end(), {"-", "-o", "-"});
    LivePlumb live(args);
    live.feed(input.header);
    const std::size_t n = 24;  // input rows fed one at a time
    for (std::size_t i = 0; i < n; ++i) {
      live.feed(input.rows[i]);
      if ((i + 1) % c.rows_per_output != 0) continue;
      const std::size_t outputs = (i + 1) / c.rows_per_output;
      if (outputs <= c.lag) continue;
      const std::size_t expected = line_ends(want_lines.header) + outputs - c.lag;
      const auto t0 = clock_type::now();
      const std::string& got = live.read_lines(expected, 10.0);
      ASSERT_EQ(line_ends(got), expected) << "after input row " << i + 1 << ", "
                                          << std::chrono::duration<double>(clock_type::now() - t0).count() << " s";
    }
    std::string rest;
    for (std::size_t i = n; i < input.rows.size(); ++i) rest += input.rows[i];
    EXPECT_EQ(live.finish(rest), 0) << live.err();
    EXPECT_EQ(live.out(), want.out);
  }
}

TEST_F(CliLive, ARegularFileOutputStaysWholeOrNothing) {
  const CsvLines input = split_csv(read_file(f("check.csv")));
  TempDir d;
  const std::string out = d.write("out.csv", "previous\n");
  LivePlumb live({"angles", "-", "-o", out});
  live.feed(input.header + input.rows[0] + input.rows[1]);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(read_file(out), "previous\n");  // nothing replaced while the run goes on
  std::string rest;
  for (std::size_t i = 2; i < input.rows.size(); ++i) rest += input.rows[i];
  EXPECT_EQ(live.finish(rest), 0) << live.err();
  EXPECT_EQ(read_file(out), run_plumb({"angles", f("check.csv"), "-o", "-"}).out);
}

// ------------------------------------------------------------------ follow

TEST_F(CliLive, AFollowedFileEndsAtItsIdleTimeWithTheWholeOutput) {
  const std::string text = read_file(f("check.csv"));
  const CsvLines input = split_csv(text);
  const std::string want = run_plumb({"correct", f("table.json"), f("check.csv"), "-o", "-"}).out;
  TempDir d;
  const std::string log = d.file("live.csv"), out = d.file("out.csv");
  {
    std::ofstream w(log, std::ios::binary);
    w << input.header << input.rows[0];
  }
  const auto t0 = clock_type::now();
  std::thread writer([&] {
    for (std::size_t i = 1; i < input.rows.size(); ++i) {
      if (i % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(150));
      std::ofstream w(log, std::ios::binary | std::ios::app);
      w << input.rows[i];
    }
  });
  const CliResult r = run_plumb({"correct", f("table.json"), "--follow", log, "--until-idle", "1", "-o", out});
  writer.join();
  const double took = std::chrono::duration<double>(clock_type::now() - t0).count();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(out), want);
  EXPECT_GE(took, 1.0);  // it waited for the rows written after its start, then for the idle second
}

TEST_F(CliLive, AFollowedFileEndsAtASignalWithTheWholeOutput) {
  const std::string want = run_plumb({"angles", f("check.csv"), "-o", "-"}).out;
  const std::string text = read_file(f("check.csv"));
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(strsignal(sig));
    TempDir d;
    const std::string log = d.write("live.csv", text.substr(0, text.size() / 2));
    const std::string out = d.file("out.csv");
    bool appended = false;
    const auto start = clock_type::now();
    const CliResult r = run_plumb_io({"angles", "--follow", log, "-o", out}, "", sig, [&] {
      if (clock_type::now() - start < std::chrono::milliseconds(300)) return false;
      if (!appended) {
        std::ofstream w(log, std::ios::binary | std::ios::app);
        w << text.substr(text.size() / 2);
        appended = true;
        return false;
      }
      return clock_type::now() - start > std::chrono::milliseconds(600);
    });
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_file(out), want);
  }
}

TEST_F(CliLive, UntilIdleNeedsFollow) {
  const CliResult r = run_plumb({"angles", f("check.csv"), "--until-idle", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "plumb: usage: --until-idle: only with --follow (the input a file still being written)\n");
}

// -------------------------------------------------------------------- demo

/// The children of `pid` (/proc/PID/task/PID/children).
std::vector<pid_t> children_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t c; in >> c;) out.push_back(c);
  return out;
}

bool alive(pid_t pid) {
  // A process that is gone, or a zombie nobody reaped yet (not running).
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(in, text)) return false;
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z';
}

/// Every file under `dir` with its size and modification time.
std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> snapshot(const fs::path& dir) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.is_regular_file(ec)) out[e.path().string()] = {e.file_size(ec), e.last_write_time(ec)};
  return out;
}

TEST_F(CliLive, TheDemosStepEndsWithTheDemo) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    SCOPED_TRACE(strsignal(sig));
    TempDir d;
    const std::string dir = d.file("demo");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, d.file("out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, d.file("err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<std::string> argv{plumb_executable(), "demo", "-o", dir};
    std::vector<char*> cargs;
    for (auto& a : argv) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    pid_t pid = -1;
    ASSERT_EQ(posix_spawn(&pid, cargs[0], &actions, &attr, cargs.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    // Wait for a step to run (a child of the demo), then signal the demo alone.
    std::vector<pid_t> kids;
    for (int k = 0; k < 30000 && kids.empty(); ++k) {
      kids = children_of(pid);
      if (kids.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_FALSE(kids.empty()) << "no step started";
    for (pid_t k : std::vector<pid_t>(kids))
      for (pid_t g : children_of(k)) kids.push_back(g);  // gnuplot under a step, if one runs now
    const auto signalled = clock_type::now();
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    // The step got the signal too: the demo did not wait for it to finish its work.
    EXPECT_LT(std::chrono::duration<double>(clock_type::now() - signalled).count(), 2.0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig)
        << "status " << status << ": " << read_file(d.file("err"));
    for (pid_t k : kids) EXPECT_FALSE(alive(k)) << "step " << k << " outlived the demo";
    const auto before = snapshot(dir);
    std::this_thread::sleep_for(std::chrono::seconds(4));
    EXPECT_EQ(snapshot(dir), before) << "a file changed after the demo ended";
    for (const auto& [name, what] : before) EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace plumb::test
