#include "cli_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <plumb/io/csv.hpp>

extern char** environ;

namespace plumb::test {

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}
}  // namespace

std::size_t CsvTable::col(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("no column " + name);
}

double CsvTable::num(std::size_t row, const std::string& name) const {
  const auto v = csv::parse_number(rows.at(row).at(col(name)));
  if (!v) throw std::runtime_error("not a number in column " + name + ": '" + rows[row][col(name)] + "'");
  return *v;
}

CsvTable parse_csv(const std::string& text) {
  std::istringstream in(text);
  csv::Reader r(in, "output");
  CsvTable t{r.header(), {}};
  csv::Row row;
  while (r.next(row)) t.rows.push_back(row.fields);
  return t;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  path_ =
      std::filesystem::temp_directory_path() / ("plumb-test-" + std::to_string(rd()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  const auto p = file(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::vector<std::string> list_dir(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

CliResult run_plumb(const std::vector<std::string>& args, const std::string& stdin_text) {
  TempDir io;
  const auto in = io.write("stdin", stdin_text);
  std::string cmd = shell_quote(PLUMB_EXE);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " <" + shell_quote(in) + " >" + shell_quote(io.file("stdout")) + " 2>" + shell_quote(io.file("stderr"));
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(io.file("stdout"));
  r.err = read_file(io.file("stderr"));
  return r;
}

std::string plumb_executable() { return PLUMB_EXE; }

CliResult run_plumb_io(const std::vector<std::string>& args, const std::string& stdout_path, int signal,
                       const std::function<bool()>& signal_when) {
  TempDir io;
  const std::string out_path = stdout_path.empty() ? io.file("stdout") : stdout_path;
  const std::string err_path = io.file("stderr");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);  // not a shell's SIGINT ignored in the background
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<std::string> argv{PLUMB_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, cargs[0], &actions, &attr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot run " + std::string(PLUMB_EXE));
  if (signal > 0) {
    const timespec poll{0, 2000000L};
    for (int k = 0; k < 30000 && signal_when && !signal_when(); ++k) nanosleep(&poll, nullptr);
    ::kill(pid, signal);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  if (stdout_path.empty()) r.out = read_file(out_path);
  r.err = read_file(err_path);
  return r;
}

}  // namespace plumb::test
