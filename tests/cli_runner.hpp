// tests/cli_runner.hpp - runs the built `plumb` executable the way a user does
// and captures exit code, stdout and stderr.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace plumb::test {

struct CliResult {
  int exit_code = -1;  ///< -1 when a signal ended it
  int signal = 0;      ///< the signal that ended it, else 0
  std::string out;
  std::string err;
};

/// Runs PLUMB_EXE with `args` (each passed as one argument), feeding
/// `stdin_text` on standard input.
CliResult run_plumb(const std::vector<std::string>& args, const std::string& stdin_text = "");

/// The path of the built plumb executable (PLUMB_EXE), for a test that runs
/// it through a shell (`-o >(cmd)`).
std::string plumb_executable();

/// Runs PLUMB_EXE with `args`, standard input /dev/null, standard output
/// into `stdout_path` (e.g. /dev/full; empty: captured into out), standard
/// error captured; every signal at its default action. With `signal` > 0,
/// sends it once `signal_when()` is true (polled every 2 ms from the start,
/// for at most 60 s; an empty function: at once) and reports how it ended.
CliResult run_plumb_io(const std::vector<std::string>& args, const std::string& stdout_path, int signal = 0,
                       const std::function<bool()>& signal_when = {});

/// A fresh empty directory for one test, removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` inside the directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

std::string read_file(const std::string& path);

/// A CSV output read back whole: header and rows of text (plumb's own reader).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Index of a column; std::runtime_error when absent (the test fails).
  std::size_t col(const std::string& name) const;
  /// The number in row `row`, column `name`.
  double num(std::size_t row, const std::string& name) const;
};
CsvTable parse_csv(const std::string& text);

/// The files in a directory (names only), to check nothing was left behind.
std::vector<std::string> list_dir(const std::filesystem::path& dir);

}  // namespace plumb::test
