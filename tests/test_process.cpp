// The process runner (src/report/process.hpp): input in, output and error out
// whole, exit status and signal, programs that cannot run, a child that does
// not read its input, interrupted system calls, and no descriptor left open.
// The programs are POSIX sh, cat, true and head.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/time.h>

#include <cerrno>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <plumb/core/error.hpp>

#include "report/process.hpp"

namespace plumb {
namespace {

std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

/// 3 MB of varied bytes: far more than a pipe holds (64 KiB on Linux).
std::string big_input() {
  std::string s;
  for (std::size_t k = 0; s.size() < 3'000'000; ++k) s += std::to_string(k * 2654435761u) + (k % 7 ? ' ' : '\n');
  return s;
}

TEST(RunProcess, PassesInputAndCollectsOutputWhole) {
  const std::string input = big_input();
  const ProcessResult r = run_process({"cat"}, input);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.signal, 0);
  EXPECT_TRUE(r.out == input) << r.out.size() << " bytes back of " << input.size();
  EXPECT_EQ(r.err, "");
}

TEST(RunProcess, KeepsStandardErrorApartAndReportsTheExitStatus) {
  // Both streams far beyond a pipe's capacity at once: the poll loop drains both.
  const ProcessResult r =
      run_process({"sh", "-c", "i=0; while [ $i -lt 20000 ]; do echo out$i; echo err$i >&2; i=$((i+1)); done; exit 3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out.substr(0, 10), "out0\nout1\n");
  EXPECT_EQ(r.err.substr(0, 10), "err0\nerr1\n");
  EXPECT_EQ(r.out.find("err"), std::string::npos);
  EXPECT_NE(r.out.find("out19999\n"), std::string::npos);
  EXPECT_NE(r.err.find("err19999\n"), std::string::npos);
}

TEST(RunProcess, ArgumentsArePassedAsTheyAreWithoutAShell) {
  const ProcessResult r = run_process({"sh", "-c", "printf '%s|' \"$@\"", "sh", "a b", "'q'", "$HOME", ""});
  EXPECT_EQ(r.out, "a b|'q'|$HOME||");
}

TEST(RunProcess, ASignalEndingTheChildIsReported) {
  const ProcessResult r = run_process({"sh", "-c", "kill -TERM $$"});
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_EQ(r.signal, SIGTERM);
}

TEST(RunProcess, AChildThatReadsNoInputIsNoError) {
  // `true` exits at once; the writes of 3 MB then fail with EPIPE, which must
  // neither kill this process (SIGPIPE) nor be an error.
  const ProcessResult r = run_process({"true"}, big_input());
  EXPECT_EQ(r.exit_code, 0);
  const ProcessResult h = run_process({"head", "-c", "5"}, big_input());
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_EQ(h.out, big_input().substr(0, 5));
}

TEST(RunProcess, AProgramNotFoundIsAProcessErrorNamingIt) {
  try {
    (void)run_process({"plumb-test-no-such-program", "x"});
    FAIL() << "no error";
  } catch (const ProcessError& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_EQ(e.file(), "plumb-test-no-such-program");
    EXPECT_STREQ(e.what(), "plumb-test-no-such-program: not found");
  }
  try {
    (void)run_process({"/proc/self/fd"});  // a directory: found, but not executable
    FAIL() << "no error";
  } catch (const ProcessError& e) {
    EXPECT_EQ(e.error_number(), EACCES) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("/proc/self/fd: cannot run: ", 0), 0u) << e.what();
  }
  EXPECT_THROW((void)run_process({}), std::invalid_argument);
}

extern "C" void ignore_alarm(int) {}

TEST(RunProcess, InterruptedSystemCallsAreRetried) {
  // A timer interrupts poll, read, write and waitpid every millisecond
  // (no SA_RESTART): the result must be as without it.
  struct sigaction action {
  }, old_action{};
  action.sa_handler = ignore_alarm;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  ASSERT_EQ(sigaction(SIGALRM, &action, &old_action), 0);
  itimerval every_ms{{0, 1000}, {0, 1000}}, off{};
  ASSERT_EQ(setitimer(ITIMER_REAL, &every_ms, nullptr), 0);
  const std::string input = big_input();
  const ProcessResult r = run_process({"sh", "-c", "sleep 0.2; cat; echo done >&2"}, input);
  setitimer(ITIMER_REAL, &off, nullptr);
  sigaction(SIGALRM, &old_action, nullptr);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.out == input) << r.out.size() << " bytes back of " << input.size();
  EXPECT_EQ(r.err, "done\n");
}

TEST(RunProcess, LeavesNoDescriptorOpen) {
  const std::size_t before = open_descriptors();
  for (int k = 0; k < 20; ++k) {
    (void)run_process({"cat"}, "x");
    (void)run_process({"true"}, big_input());
    EXPECT_THROW((void)run_process({"plumb-test-no-such-program"}), ProcessError);
  }
  EXPECT_EQ(open_descriptors(), before);
  // The child gets its three pipes as 0, 1, 2 and no other of them: any
  // further descriptor it has was open in this process before the call.
  std::set<std::string> mine;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) mine.insert(e.path().filename());
  const ProcessResult r = run_process({"sh", "-c", "ls /proc/$$/fd"});
  std::istringstream lines(r.out);
  std::set<std::string> child;
  for (std::string fd; std::getline(lines, fd);) child.insert(fd);
  EXPECT_TRUE(child.count("0") && child.count("1") && child.count("2")) << r.out;
  for (const std::string& fd : child)
    if (fd != "0" && fd != "1" && fd != "2") EXPECT_TRUE(mine.count(fd)) << "child has descriptor " << fd;
}

}  // namespace
}  // namespace plumb
