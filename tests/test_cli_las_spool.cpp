// A LAS output whose header needs every row (CSV in, or averaged frames:
// docs/las.md, "What the writer writes") is written from a spool on disk,
// in bounded memory: the peak resident set of `plumb correct big.csv -o
// big.las` stays below 64 MiB whatever the input's length (the kernel's
// count, wait4(2)'s ru_maxrss); a text column's codes, the index's range and
// a value equal to the output's NULL come out as the rules say, checked against values worked out by hand here.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

extern char** environ;

namespace plumb::test {
namespace {

/// The lines of `text` from the one after "~A" on.
std::vector<std::string> data_lines(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  bool data = false;
  for (std::string line; std::getline(in, line);) {
    if (data) out.push_back(line);
    if (line.rfind("~A", 0) == 0) data = true;
  }
  return out;
}

/// The ~W line of `item` (STRT, STOP, STEP).
std::string well_item(const std::string& text, const std::string& item) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(item + " ", 0) == 0 || line.rfind(item + ".", 0) == 0) return line;
  return {};
}

TEST(CliLasSpool, TextColumnsBecomeCodesInOrderOfFirstAppearance) {
  TempDir d;
  // `label` reads as numbers until its third row: the whole column is text,
  // codes 1 ("2.5"), 2 ("A"), 1, 3 ("B") in order of first appearance; an
  // empty value is NULL. `md` is the index: numbers, a regular step 0.5.
  const std::string csv = d.write("in.csv",
                                  "md,label,gx,gy,gz\n"
                                  "10,2.5,0.1,0,9.8\n"
                                  "10.5,A,0,0.1,9.8\n"
                                  "11,2.5,-0.1,0,9.8\n"
                                  "11.5,B,0,-0.1,9.8\n"
                                  "12,,0.1,0.1,9.8\n");
  const CliResult r = run_plumb({"angles", csv, "-o", d.file("out.las")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string las = read_file(d.file("out.las"));
  EXPECT_NE(well_item(las, "STRT").find(" 10 "), std::string::npos) << well_item(las, "STRT");
  EXPECT_NE(well_item(las, "STOP").find(" 12 "), std::string::npos) << well_item(las, "STOP");
  EXPECT_NE(well_item(las, "STEP").find(" 0.5 "), std::string::npos) << well_item(las, "STEP");
  const std::vector<std::string> rows = data_lines(las);
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string> starts = {"10 1 0.1 0 9.8 ", "10.5 2 0 0.1 9.8 ", "11 1 -0.1 0 9.8 ",
                                           "11.5 3 0 -0.1 9.8 ", "12 -999.25 0.1 0.1 9.8 "};
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].rfind(starts[i], 0), 0u) << rows[i];
  EXPECT_NE(las.find("label 1 = 2.5"), std::string::npos);
  EXPECT_NE(las.find("label 2 = A"), std::string::npos);
  EXPECT_NE(las.find("label 3 = B"), std::string::npos);
}

TEST(CliLasSpool, ANumberThatIsTheOutputsNullIsRefusedAtItsFirstLine) {
  TempDir d;
  // Column `x` is all numbers and holds -999.25 twice: the first, line 3, is
  // the error; the text column `s` holding it too is no error (it is a code).
  const std::string csv = d.write("in.csv",
                                  "s,x,gx,gy,gz\n"
                                  "-999.25,1,0.1,0,9.8\n"
                                  "a,-999.25,0,0.1,9.8\n"
                                  "b,-999.250,0,0.1,9.8\n");
  const CliResult r = run_plumb({"angles", csv, "-o", d.file("out.las")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + csv +
                       ":3: column 'x': the value -999.25 is the NULL value of the LAS output and would read back as "
                       "no value\n");
  EXPECT_FALSE(std::filesystem::exists(d.file("out.las")));
}

TEST(CliLasSpool, CsvToLasRunsInBoundedMemory) {
  TempDir d;
  // About 45 MB of CSV (300,000 frames): held whole, its LAS output took
  // about 13 times that; spooled, the resident set stays far below 64 MiB.
  const std::string csv = d.file("big.csv");
  CliResult r = run_plumb(
      {"simulate", "survey", "--seed", "2", "--length", "45000", "--md-step", "0.15", "--samples", "1", "-o", csv});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_plumb({"simulate", "stand", "--samples", "20", "-o", d.file("stand.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_plumb({"calibrate", d.file("stand.csv"), "-o", d.file("table.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_GT(std::filesystem::file_size(csv), 40u << 20);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, d.file("err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv{plumb_executable(), "correct", d.file("table.json"), csv, "-o", d.file("big.las")};
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, cargs[0], &actions, nullptr, cargs.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(d.file("err"));
  // AddressSanitizer's shadow memory and quarantine add tens of MiB to any
  // run (the sanitizer build, docs/testing.md): the bound is the plain
  // build's there, a few times over
#if defined(__SANITIZE_ADDRESS__)
  constexpr long bound_kib = 256L * 1024;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  constexpr long bound_kib = 256L * 1024;
#else
  constexpr long bound_kib = 64L * 1024;
#endif
#else
  constexpr long bound_kib = 64L * 1024;
#endif
  EXPECT_LT(usage.ru_maxrss, bound_kib) << "peak resident set " << usage.ru_maxrss << " KiB";
  // Every frame is a row of the output.
  EXPECT_EQ(data_lines(read_file(d.file("big.las"))).size(), 300001u);
}

}  // namespace
}  // namespace plumb::test
