// src/report/process.hpp - running another program: the one place plumb starts a
// child process (gnuplot for the report's figures, plumb itself for the
// demo's steps). POSIX: posix_spawnp, three pipes and a poll loop, so that
// neither side can block the other however much either writes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/error.hpp>

namespace plumb {

struct ProcessResult {
  int exit_code = -1;  ///< the exit status, 0-255; -1 when a signal ended the program
  int signal = 0;      ///< the signal that ended it, else 0
  std::string out;     ///< all it wrote on standard output
  std::string err;     ///< all it wrote on standard error
};

/// The program could not be run: not found, not executable, or the pipes to
/// it could not be made or read. file() is the program as given.
class ProcessError : public DataError {
 public:
  ProcessError(const std::string& program, int error_number, const std::string& message);
  /// The errno of the failure: ENOENT when the program was not found.
  int error_number() const noexcept { return error_number_; }

 private:
  int error_number_;
};

/// Runs argv[0] (searched on PATH unless it contains a '/') with the
/// arguments argv[1..], `input` on its standard input, and waits for it to
/// end. The child has this process's environment and working directory, an
/// empty signal mask and SIGPIPE at its default action. Reads, writes, polls
/// and the wait are retried on EINTR. The pipes are close-on-exec, so no other
/// child inherits them, and they are closed on every way out; if anything
/// fails after the start, the child is killed and reaped. A child that exits
/// without reading all its input is no error (the SIGPIPE of the write is
/// absorbed; its exit status tells). ProcessError when the program cannot
/// be run; std::invalid_argument when argv is empty.
ProcessResult run_process(const std::vector<std::string>& argv, std::string_view input = {});

}  // namespace plumb
