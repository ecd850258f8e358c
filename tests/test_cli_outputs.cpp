// Outputs under hostile conditions, case by case (docs/cli.md, "Exit status
// and messages", "An output file is written whole or not at all"): a full
// device or file system as standard output or -o, FIFOs, pipes, symbolic
// links, a file's mode and owner, names at NAME_MAX, empty names, metadata
// with line breaks, and SIGINT / SIGTERM / SIGHUP in the middle of a large
// run. Each case gives its exit code, the message it must print, and that no
// temporary file is left and an existing output is untouched. The truth is
// the operating system's: /dev/full, a tmpfs of 64 KiB, stat(2), kill(2).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"
#include "core/text_escape.hpp"
#include "io/output_file.hpp"
#include "report/process.hpp"

namespace plumb::test {
namespace {

namespace fs = std::filesystem;

/// The inputs every case reads, made once by plumb itself.
class CliOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto must = [](const std::vector<std::string>& args) {
      const CliResult r = run_plumb_io(args, "");
      ASSERT_EQ(r.exit_code, 0) << r.err;
    };
    must({"simulate", "stand", "--samples", "20", "-o", f("stand.csv")});
    must({"calibrate", f("stand.csv"), "-o", f("table.json")});
    must({"simulate", "stationary", "--duration", "30", "-o", f("stationary.csv")});
    must({"noise", f("stationary.csv"), "--average", "10", "-o", f("noise.json")});
    must({"simulate", "check", "--samples", "5", "-o", f("check.csv")});
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string f(const std::string& name) { return dir_->file(name); }
  static TempDir* dir_;
};
TempDir* CliOutputs::dir_ = nullptr;

/// Names in `dir` that look like plumb's temporary files.
std::vector<std::string> temp_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const std::string& n : list_dir(dir))
    if (n.find(".tmp") != std::string::npos) found.push_back(n);
  return found;
}

struct Case {
  const char* name;
  std::vector<std::string> args;  ///< {in}: the input directory, {out}: the case's own directory
  std::string stdout_to;          ///< empty: captured
  int exit_code;
  const char* message;  ///< regex the standard error must match (search)
};

std::string expand(std::string s, const std::string& in, const std::string& out) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{in}", in}, {"{out}", out}})
    for (std::size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

// Every command with every output it writes, to a full device: as standard
// output and as -o. The previous content of {out}/prev stays.
TEST_F(CliOutputs, WriteErrorsOnEveryOutputAreExitOne) {
  const std::vector<Case> cases = {
      {"angles > full", {"angles", "{in}/stationary.csv"}, "/dev/full", 1, "^plumb: error: -: write error"},
      {"correct > full", {"correct", "{in}/table.json", "{in}/stationary.csv"}, "/dev/full", 1, "No space left"},
      {"simulate stand > full", {"simulate", "stand", "--samples", "2"}, "/dev/full", 1, "standard output"},
      {"simulate check > full", {"simulate", "check", "--samples", "2"}, "/dev/full", 1, "standard output"},
      {"simulate stationary > full", {"simulate", "stationary", "--duration", "5"}, "/dev/full", 1, "standard output"},
      {"simulate survey > full", {"simulate", "survey", "--length", "5"}, "/dev/full", 1, "standard output"},
      {"simulate sensor > full", {"simulate", "sensor"}, "/dev/full", 1, "standard output"},
      {"model > full",
       {"model", "--noise", "{in}/noise.json", "--samples", "50", "--inc", "1:2:1"},
       "/dev/full",
       1,
       "standard output: No space left on device"},
      {"model --json > full",
       {"model", "--noise", "{in}/noise.json", "--samples", "50", "--inc", "1:2:1", "--json"},
       "/dev/full",
       1,
       "standard output: No space left on device"},
      {"noise > full", {"noise", "{in}/stationary.csv", "--average", "10"}, "/dev/full", 1, "standard output"},
      {"noise --json > full",
       {"noise", "{in}/stationary.csv", "--average", "10", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"evaluate > full", {"evaluate", "{in}/table.json", "{in}/check.csv"}, "/dev/full", 1, "standard output"},
      {"evaluate --json > full",
       {"evaluate", "{in}/table.json", "{in}/check.csv", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"limits --json > full",
       {"limits", "{in}/table.json", "--noise", "{in}/noise.json", "--inc-accuracy", "0.15", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"calibrate summary > full",
       {"calibrate", "{in}/stand.csv", "-o", "{out}/t.json"},
       "/dev/full",
       1,
       "standard output"},
      {"calibrate --json > full",
       {"calibrate", "{in}/stand.csv", "-o", "{out}/t.json", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"export -o - > full",
       {"export", "{in}/table.json", "--format", "c-header", "-o", "-"},
       "/dev/full",
       1,
       "standard output"},
      {"--help > full", {"--help"}, "/dev/full", 1, "standard output"},
      {"--version > full", {"--version"}, "/dev/full", 1, "standard output"},
      {"angles -o full",
       {"angles", "{in}/stationary.csv", "-o", "/dev/full"},
       "",
       1,
       "^plumb: error: /dev/full: write error: No space left on device\n$"},
      {"correct -o full",
       {"correct", "{in}/table.json", "{in}/stationary.csv", "-o", "/dev/full"},
       "",
       1,
       "/dev/full: write error"},
      {"simulate -o full", {"simulate", "stand", "--samples", "2", "-o", "/dev/full"}, "", 1, "/dev/full: write error"},
      {"model -o full",
       {"model", "--noise", "{in}/noise.json", "--samples", "50", "--inc", "1:2:1", "-o", "/dev/full"},
       "",
       1,
       "/dev/full: write error"},
      {"noise -o full",
       {"noise", "{in}/stationary.csv", "--average", "10", "-o", "/dev/full"},
       "",
       1,
       "/dev/full: write error"},
      {"evaluate -o full",
       {"evaluate", "{in}/table.json", "{in}/check.csv", "-o", "/dev/full"},
       "",
       1,
       "/dev/full: write error"},
      {"calibrate -o full", {"calibrate", "{in}/stand.csv", "-o", "/dev/full"}, "", 1, "/dev/full: write error"},
      {"export -o full",
       {"export", "{in}/table.json", "--format", "c-header", "-o", "/dev/full"},
       "",
       1,
       "/dev/full: write error"},
      // A failed write on standard output replaces no file output: the
      // renames are the last step, after standard output is checked.
      {"noise -o FILE > full",
       {"noise", "{in}/stationary.csv", "--average", "10", "-o", "{out}/prev"},
       "/dev/full",
       1,
       "^plumb: error: -: write error on standard output: No space left on device\n$"},
      {"noise -o FILE --json > full",
       {"noise", "{in}/stationary.csv", "--average", "10", "-o", "{out}/prev", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"calibrate -o FILE > full",
       {"calibrate", "{in}/stand.csv", "-o", "{out}/prev"},
       "/dev/full",
       1,
       "standard output"},
      {"calibrate -o FILE --json > full",
       {"calibrate", "{in}/stand.csv", "-o", "{out}/prev", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"model -o FILE > full",
       {"model", "--noise", "{in}/noise.json", "--samples", "50", "--inc", "1:2:1", "-o", "{out}/prev"},
       "/dev/full",
       1,
       "standard output"},
      {"model -o FILE --json > full",
       {"model", "--noise", "{in}/noise.json", "--samples", "50", "--inc", "1:2:1", "-o", "{out}/prev", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"evaluate -o FILE > full",
       {"evaluate", "{in}/table.json", "{in}/check.csv", "-o", "{out}/prev"},
       "/dev/full",
       1,
       "standard output"},
      {"evaluate -o FILE --json > full",
       {"evaluate", "{in}/table.json", "{in}/check.csv", "-o", "{out}/prev", "--json"},
       "/dev/full",
       1,
       "standard output"},
      {"limits -o FILE > full",
       {"limits", "{in}/table.json", "--noise", "{in}/noise.json", "--inc-accuracy", "0.15", "-o", "{out}/prev"},
       "/dev/full",
       1,
       "standard output"},
      {"limits -o FILE --json > full",
       {"limits", "{in}/table.json", "--noise", "{in}/noise.json", "--inc-accuracy", "0.15", "-o", "{out}/prev",
        "--json"},
       "/dev/full",
       1,
       "standard output"},
      // An empty name is a usage error naming the option, never '-'.
      {"-o ''",
       {"angles", "{in}/stationary.csv", "-o", ""},
       "",
       2,
       "^plumb: usage: --output: '': an empty file name\n$"},
      {"input ''", {"angles", ""}, "", 2, "^plumb: usage: input: '': an empty file name\n$"},
      {"table ''", {"correct", "", "{in}/stationary.csv", "-o", "{out}/prev"}, "", 2, "^plumb: usage: table: '': "},
      {"-o a directory", {"angles", "{in}/stationary.csv", "-o", "{out}"}, "", 1, "is a directory"},
      {"-o in a missing directory",
       {"angles", "{in}/stationary.csv", "-o", "{out}/no/such.csv"},
       "",
       1,
       "no/such.csv: cannot create a file in .*no: No such file or directory"},
      {"a sensor id that is not UTF-8",
       {"calibrate", "{in}/stand.csv", "-o", "{out}/prev", "--sensor-id", "\xff"},
       "",
       2,
       "^plumb: usage: --sensor-id: not valid UTF-8"},
      {"a bad input, the output kept", {"angles", "{in}/table.json", "-o", "{out}/prev"}, "", 1, "table.json:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir out;
    const std::string prev = out.write("prev", "previous\n");
    std::vector<std::string> args;
    for (const std::string& a : c.args) args.push_back(expand(a, dir_->path().string(), out.path().string()));
    const CliResult r = run_plumb_io(args, c.stdout_to);
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(c.message))) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_EQ(read_file(prev), "previous\n");
    EXPECT_TRUE(temp_files(out.path()).empty());
    EXPECT_TRUE(temp_files(dir_->path()).empty());
  }
}

// report refuses the output of `plumb model --inc 0:20:0.5` (a row at 0
// deg) naming that file.
TEST_F(CliOutputs, ReportNamesTheModelFileItRefuses) {
  TempDir d;
  const std::string model = d.file("model.json");
  CliResult r =
      run_plumb_io({"model", "--noise", f("noise.json"), "--samples", "50", "--inc", "0:20:0.5", "--json"}, model);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string prev = d.write("report.html", "previous\n");
  r = run_plumb_io({"report", f("table.json"), "--noise", f("noise.json"), "--stand", f("stand.csv"), "--check",
                    f("check.csv"), "--model", model, "-o", prev},
                   "");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("plumb: error: " + model + ": ", 0), 0u) << r.err;
  EXPECT_EQ(read_file(prev), "previous\n");
  EXPECT_TRUE(temp_files(d.path()).empty());
}

// A full file system (a tmpfs of 64 KiB): standard output redirected into it
// and -o on it are exit 1; -o leaves the previous file as it was.
TEST_F(CliOutputs, FullFileSystem) {
  TempDir mnt;
  ASSERT_EQ(::mount("tmpfs", mnt.path().c_str(), "tmpfs", 0, "size=64k"), 0)
      << "the test runs as root (it mounts a tmpfs): " << std::strerror(errno);
  struct Unmount {
    std::string at;
    ~Unmount() { ::umount(at.c_str()); }
  } unmount{mnt.path().string()};
  const std::vector<std::string> model = {"model", "--noise", f("noise.json"), "--samples",
                                          "50",    "--inc",   "0.1:20:0.01",   "--json"};
  const CliResult r = run_plumb_io(model, mnt.file("model.json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "plumb: error: -: write error on standard output: No space left on device\n");
  fs::remove(mnt.file("model.json"));

  const std::string prev = mnt.write("model.csv", "previous\n");
  std::vector<std::string> to_file(model.begin(), model.end() - 1);
  to_file.insert(to_file.end(), {"-o", prev});
  const CliResult w = run_plumb_io(to_file, "/dev/null");
  EXPECT_EQ(w.exit_code, 1) << w.err;
  EXPECT_EQ(w.err, "plumb: error: " + prev + ": write error: No space left on device\n");
  EXPECT_EQ(read_file(prev), "previous\n");
  EXPECT_EQ(list_dir(mnt.path()), std::vector<std::string>{"model.csv"});
}

// What is not a regular file is written in place, never replaced: a FIFO
// stays a FIFO, /dev/null stays a device; a pipe given as /dev/fd/N works.
TEST_F(CliOutputs, DevicesFifosAndPipesAreWrittenInPlace) {
  const CliResult want = run_plumb_io({"angles", f("stationary.csv")}, "");
  ASSERT_EQ(want.exit_code, 0) << want.err;
  TempDir d;
  const std::string fifo = d.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read_file(fifo); });
  const CliResult r = run_plumb_io({"angles", f("stationary.csv"), "-o", fifo}, "");
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(got == want.out);
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));

  const CliResult null = run_plumb_io({"angles", f("stationary.csv"), "-o", "/dev/null"}, "");
  EXPECT_EQ(null.exit_code, 0) << null.err;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));

  // `-o >(cat > FILE)`: the shell gives plumb /dev/fd/N, a link to a pipe.
  const std::string into = d.file("through-pipe.csv");
  const std::string cmd =
      "bash -c '" + plumb_executable() + " angles " + f("stationary.csv") + " -o >(cat > " + into + "); wait $!'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(read_file(into) == want.out);
}

// A regular output through a symbolic link: the file is replaced, the link
// stays; an existing output keeps its mode and owner; a name of NAME_MAX
// bytes works (its temporary name is cut to fit).
TEST_F(CliOutputs, LinksModesOwnersAndLongNames) {
  const CliResult want = run_plumb_io({"angles", f("stationary.csv")}, "");
  TempDir d;
  const std::string target = d.write("target.csv", "previous\n");
  fs::create_symlink("target.csv", d.file("link.csv"));
  fs::create_symlink("missing.csv", d.file("dangling.csv"));
  EXPECT_EQ(run_plumb_io({"angles", f("stationary.csv"), "-o", d.file("link.csv")}, "").exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(d.file("link.csv")));
  EXPECT_TRUE(read_file(target) == want.out);
  EXPECT_EQ(run_plumb_io({"angles", f("stationary.csv"), "-o", d.file("dangling.csv")}, "").exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(d.file("dangling.csv")));
  EXPECT_TRUE(read_file(d.file("missing.csv")) == want.out);

  const std::string owned = d.write("owned.csv", "previous\n");
  ASSERT_EQ(::chmod(owned.c_str(), 0640), 0);
  ASSERT_EQ(::chown(owned.c_str(), 65534, 65534), 0) << "the test runs as root";
  EXPECT_EQ(run_plumb_io({"angles", f("stationary.csv"), "-o", owned}, "").exit_code, 0);
  struct stat st {};
  ASSERT_EQ(::stat(owned.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_EQ(st.st_uid, 65534u);
  EXPECT_EQ(st.st_gid, 65534u);
  EXPECT_TRUE(read_file(owned) == want.out);

  const std::string longest = d.file(std::string(251, 'a') + ".csv");  // 255 bytes
  const CliResult r = run_plumb_io({"angles", f("stationary.csv"), "-o", longest}, "");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_file(longest) == want.out);
  EXPECT_TRUE(temp_files(d.path()).empty());
}

// A line feed, a carriage return and "*/" in the sensor id and in file
// names: every output still reads back (plumb reads its own CSV, LAS and
// JSON), the C header compiles, messages stay one line.
TEST_F(CliOutputs, MetadataWithLineBreaksKeepsEveryOutputReadable) {
  TempDir d;
  const std::string id = "line\nfeed\rreturn */ end \x01";
  const std::string table = d.file("ta\nble.json");
  CliResult r = run_plumb_io({"calibrate", f("stand.csv"), "-o", table, "--sensor-id", id, "--json"}, "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(table).find(R"("id": "line\nfeed\rreturn */ end \u0001")"), std::string::npos);
  const std::string input = d.file("in\nput.csv");
  fs::copy_file(f("stationary.csv"), input);
  for (const char* ext : {".csv", ".las"}) {
    SCOPED_TRACE(ext);
    const std::string out = d.file(std::string("corrected") + ext);
    r = run_plumb_io({"correct", table, input, "-o", out}, "");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The note on a table without limits, and the flags summary.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
    EXPECT_NE(r.err.find("ta\\nble.json"), std::string::npos) << r.err;
    const std::string text = read_file(out);
    EXPECT_NE(text.find("line\\nfeed\\rreturn */ end \\x01"), std::string::npos);
    // Read back by plumb (the CSV reader; the LAS through angles): the rows are all there.
    std::string csv = text;
    if (std::string(ext) == ".las") {
      r = run_plumb_io({"angles", out, "-o", d.file("again.csv")}, "");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      csv = read_file(d.file("again.csv"));
    }
    EXPECT_EQ(parse_csv(csv).rows.size(), parse_csv(read_file(f("stationary.csv"))).rows.size());
  }
  // The noise file named with a line feed, in the model CSV's comment.
  const std::string noise = d.file("noi\nse.json");
  fs::copy_file(f("noise.json"), noise);
  r = run_plumb_io({"model", "--noise", noise, "--samples", "50", "--inc", "1:3:1", "-o", d.file("model.csv")}, "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parse_csv(read_file(d.file("model.csv"))).rows.size(), 3u);
  // The C header: a comment and a string literal; compiled as C with trigraphs on.
  r = run_plumb_io({"export", table, "--format", "c-header", "-o", d.file("table.h")}, "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string check = d.write("check.c", "#include \"table.h\"\nconst char* id = PLUMB_TABLE_SENSOR_ID;\n");
  const std::string cc = "cc -std=c99 -trigraphs -Wall -Werror -fsyntax-only -I" + d.path().string() + " -I" +
                         PLUMB_FIRMWARE_DIR + " " + check;
  EXPECT_EQ(std::system(cc.c_str()), 0) << read_file(d.file("table.h"));
  // A message naming a file with a line feed is one line.
  r = run_plumb_io({"angles", d.file("no\nsuch.csv")}, "");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + d.path().string() + "/no\\nsuch.csv: cannot open for reading\n");
}

// Every header comment records the command as given, every option in it
// (the options left out are not made up), each argument quoted as a shell
// reads it back; a control character is shown as '?', so it stays one line.
TEST_F(CliOutputs, EveryHeaderRecordsTheWholeCommandAsGiven) {
  TempDir d;
  CliResult r;
  const std::string header = d.file("t.h");
  r = run_plumb_io({"export", f("table.json"), "--grid-method", "model", "--grid-cols", "90", "-o", header}, "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(header).find(" * Generated by plumb 0.1.0: plumb export " + f("table.json") +
                                   " --grid-method model --grid-cols 90 -o " + header + ". Do not edit.\n"),
            std::string::npos)
      << read_file(header).substr(0, 300);
  const std::string model = d.file("model.csv");
  r = run_plumb_io({"model", "--sigma", "1e-4,1e-4,1e-4", "--inc", "1:2:1", "--samples", "50", "-o", model}, "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(model).rfind(
                "# command: plumb model --sigma 1e-4,1e-4,1e-4 --inc 1:2:1 --samples 50 -o " + model + "\n", 0),
            0u);
  // A quote and a line feed in an argument.
  const std::string odd = d.file("it's\nodd.csv");
  r = run_plumb_io({"model", "--sigma", "1e-4,1e-4,1e-4", "--inc", "1", "--samples", "50", "-o", odd}, "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string quoted = "'" + d.path().string() + "/it'\\''s?odd.csv'";
  EXPECT_NE(read_file(odd).find("# command: plumb model --sigma 1e-4,1e-4,1e-4 --inc 1 --samples 50 -o " + quoted + "\n"),
            std::string::npos)
      << read_file(odd).substr(0, 400);
}

// A run interrupted by SIGINT, SIGTERM or SIGHUP once its temporary output
// is there: it ends by that signal, no temporary file is left, the previous
// output is untouched. correct and angles read a FIFO that the test holds
// open (O_RDWR: opening it does not block, and it never ends) with a header
// and a few rows in it, so that they are still running when the signal comes
// however fast they are (a 1,000,000-row file was read to its end before a
// fixed delay once the block path got faster); simulate stationary writes
// 1.25 million samples (0.6 s of writing).
TEST_F(CliOutputs, SignalsRemoveTheTemporaryFile) {
  TempDir d;
  std::string rows = "gx,gy,gz\n";
  for (int i = 0; i < 200; ++i) rows += "0.0" + std::to_string(i % 97) + ",0.02,9.81\n";
  const std::vector<std::vector<std::string>> runs = {
      {"correct", f("table.json"), "FIFO", "--threads", "2", "-o"},
      {"angles", "FIFO", "--threads", "2", "-o"},
      {"simulate", "stationary", "--duration", "20000", "-o"},
  };
  int n = 0;
  for (const auto& run : runs) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      SCOPED_TRACE(run.front() + " " + strsignal(sig));
      TempDir out;
      const std::string prev = out.write("out.csv", "previous\n");
      const std::string fifo = d.file("in" + std::to_string(n++) + ".csv");
      ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
      const int hold = open(fifo.c_str(), O_RDWR);
      ASSERT_GE(hold, 0) << std::strerror(errno);
      ASSERT_EQ(write(hold, rows.data(), rows.size()), static_cast<ssize_t>(rows.size()));
      std::vector<std::string> args = run;
      std::replace(args.begin(), args.end(), std::string("FIFO"), fifo);
      args.push_back(prev);
      // The signal goes once the temporary output is there.
      bool seen_temp = false;
      const CliResult r = run_plumb_io(args, "", sig, [&] {
        for (const std::string& name : list_dir(out.path()))
          if (name.rfind(".out.csv.tmp", 0) == 0) seen_temp = true;
        return seen_temp;
      });
      close(hold);
      EXPECT_EQ(r.signal, sig) << "exit " << r.exit_code << ": " << r.err;
      EXPECT_TRUE(seen_temp);
      EXPECT_EQ(read_file(prev), "previous\n");
      EXPECT_EQ(list_dir(out.path()), std::vector<std::string>{"out.csv"});
    }
  }
}

/// A CSV of `rows` triads, written by the test (plumb reads it as any survey).
std::string write_big_csv(const TempDir& d, const std::string& name, int rows) {
  const std::string path = d.file(name);
  std::ofstream out(path, std::ios::binary);
  out << "gx,gy,gz\n";
  for (int i = 0; i < rows; ++i) out << "0.0" << i % 97 << ",0.02,9.81\n";
  return path;
}

// A file larger than `ulimit -f`: SIGXFSZ removes the temporary file like the
// other signals; with SIGXFSZ ignored the write fails with EFBIG, given with
// the system's reason on the block path (CSV to CSV), the frame path (LAS,
// whose rows are spooled in TMPDIR first) and simulate alike. The limit is the kernel's (setrlimit through sh).
TEST_F(CliOutputs, FileSizeLimitRemovesTheTemporaryFile) {
  TempDir in;
  const std::string big = write_big_csv(in, "big.csv", 200'000);
  const std::vector<std::vector<std::string>> runs = {
      {"angles", big, "--threads", "2", "-o"},
      {"angles", big, "--format", "las", "-o"},
      {"simulate", "stationary", "--duration", "600", "-o"},
  };
  for (const auto& run : runs) {
    for (const bool ignored : {false, true}) {
      SCOPED_TRACE(run.front() + " " + run[2] + (ignored ? ", SIGXFSZ ignored" : ""));
      TempDir out;
      const std::string prev = out.write("prev", "previous\n");
      // ulimit -f counts 512-byte blocks in dash and bash's POSIX mode: 64 KiB here.
      std::vector<std::string> argv = {
          "/bin/sh", "-c", std::string(ignored ? "trap '' XFSZ; " : "") + "ulimit -f 128 && exec \"$0\" \"$@\"",
          plumb_executable()};
      argv.insert(argv.end(), run.begin(), run.end());
      argv.push_back(prev);
      const ProcessResult r = run_process(argv);
      if (ignored) {
        EXPECT_EQ(r.exit_code, 1) << r.err;
        // CSV to LAS: the rows go first into the spool in TMPDIR (its header
        // needs the last row), which the limit stops before the output.
        const char* tmpdir = std::getenv("TMPDIR");
        const std::string spool_dir = tmpdir && *tmpdir ? tmpdir : "/tmp";
        EXPECT_EQ(r.err, run[2] == "--format"
                             ? "plumb: error: " + spool_dir + ": cannot write the temporary file: File too large\n"
                             : "plumb: error: " + prev + ": write error: File too large\n");
      } else {
        EXPECT_EQ(r.signal, SIGXFSZ) << "exit " << r.exit_code << ": " << r.err;
      }
      EXPECT_EQ(read_file(prev), "previous\n");
      EXPECT_EQ(list_dir(out.path()), std::vector<std::string>{"prev"});
    }
  }
}

// The outcome of a signal is the outcome for the output: a run that a
// signal ends has not replaced the file; a run that replaced it exits 0
// (its renames are the last step, after which the signals are held
// pending). SIGTERM at times around the end of a run, measured first.
TEST_F(CliOutputs, ASignalNearTheEndNeverEndsARunThatReplacedTheFile) {
  TempDir in;
  const std::string big = write_big_csv(in, "big.csv", 1'000'000);
  const std::vector<std::string> run = {"correct", f("table.json"), big, "--threads", "2", "-o"};
  TempDir ref;
  std::vector<std::string> args = run;
  args.push_back(ref.file("want.csv"));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_plumb_io(args, "").exit_code, 0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const auto want_size = fs::file_size(ref.file("want.csv"));
  int ended = 0, finished = 0;
  for (int k = 0; k <= 16; ++k) {
    const int at = static_cast<int>(ms * (0.6 + 0.05 * k));
    SCOPED_TRACE("SIGTERM after " + std::to_string(at) + " ms of " + std::to_string(static_cast<int>(ms)));
    TempDir out;
    const std::string prev = out.write("out.csv", "previous\n");
    args = run;
    args.push_back(prev);
    const auto start = std::chrono::steady_clock::now();
    const CliResult r = run_plumb_io(
        args, "", SIGTERM, [&] { return std::chrono::steady_clock::now() - start >= std::chrono::milliseconds(at); });
    if (r.signal == SIGTERM) {
      ++ended;
      EXPECT_EQ(read_file(prev), "previous\n");
    } else {
      ++finished;
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(fs::file_size(prev), want_size);
    }
    EXPECT_EQ(list_dir(out.path()), std::vector<std::string>{"out.csv"});
  }
  EXPECT_EQ(ended + finished, 17);
}

// The same, in the process: a held output is in place only after
// publish(); a signal before it leaves the previous file and no temporary
// file; one after it is never delivered (the program ends by its status).
TEST(OutputScope, RenamesLastAndASignalAfterThemIsNotDelivered) {
  for (const bool after : {false, true}) {
    SCOPED_TRACE(after ? "SIGTERM after publish()" : "SIGTERM before publish()");
    TempDir d;
    const std::string target = d.write("out.csv", "previous\n");
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      OutputScope held;
      held.remove_on_signals();
      {
        AtomicOutput out(target, held);
        out.stream() << "new\n";
        out.commit();
      }
      if (read_file(target) != "previous\n") ::_exit(3);  // renamed before publish()
      if (!after) ::raise(SIGTERM);
      held.publish();
      ::raise(SIGTERM);
      ::_exit(0);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (after) {
      ASSERT_TRUE(WIFEXITED(status)) << "signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      EXPECT_EQ(WEXITSTATUS(status), 0);
      EXPECT_EQ(read_file(target), "new\n");
    } else {
      ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
      EXPECT_EQ(WTERMSIG(status), SIGTERM);
      EXPECT_EQ(read_file(target), "previous\n");
    }
    EXPECT_EQ(list_dir(d.path()), std::vector<std::string>{"out.csv"});
  }
  // Without an OutputScope (a program of the library's own) commit() renames
  // at once, even while a scope of others' outputs lives and holds them.
  TempDir d;
  OutputScope others;
  AtomicOutput held(d.file("held.csv"), others);
  held.stream() << "held\n";
  held.commit();
  AtomicOutput out(d.file("now.csv"));
  out.stream() << "now\n";
  out.commit();
  EXPECT_EQ(read_file(d.file("now.csv")), "now\n");
  EXPECT_FALSE(fs::exists(d.file("held.csv")));
  others.publish();
  EXPECT_EQ(read_file(d.file("held.csv")), "held\n");
}

// One scope at a time has the signals: a second is refused until the first
// has gone, which gives the handlers it replaced back.
TEST(OutputScope, OneScopeHasTheSignals) {
  struct sigaction before {};
  ASSERT_EQ(::sigaction(SIGTERM, nullptr, &before), 0);
  {
    OutputScope first;
    first.remove_on_signals();
    struct sigaction now {};
    ASSERT_EQ(::sigaction(SIGTERM, nullptr, &now), 0);
    EXPECT_NE(now.sa_handler, before.sa_handler);
    OutputScope second;
    EXPECT_THROW(second.remove_on_signals(), std::logic_error);
  }
  struct sigaction after {};
  ASSERT_EQ(::sigaction(SIGTERM, nullptr, &after), 0);
  EXPECT_EQ(after.sa_handler, before.sa_handler);
  OutputScope again;
  EXPECT_NO_THROW(again.remove_on_signals());
}

// A stand file whose name is not UTF-8: the table stores it as U+FFFD and
// seals what it stores, so that plumb reads its own table back.
TEST_F(CliOutputs, ATableFromAStandNamedInAnotherEncodingReadsBack) {
  TempDir d;
  const std::string stand = d.file("st\xff\xfe.csv");
  fs::copy_file(f("stand.csv"), stand);
  const std::string table = d.file("t.json");
  CliResult r = run_plumb_io({"calibrate", stand, "-o", table}, "/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(table).find("st\xef\xbf\xbd\xef\xbf\xbd.csv"), std::string::npos);
  r = run_plumb_io({"correct", table, f("stationary.csv"), "-o", d.file("c.csv")}, "");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_plumb_io({"limits", table, "--noise", f("noise.json"), "--inc-accuracy", "0.15", "--stand", stand, "-o",
                    d.file("t2.json")},
                   "/dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_plumb_io({"evaluate", d.file("t2.json"), f("check.csv")}, "/dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A line feed and bytes that are not UTF-8 in a file name: the LAS ~O line
// that names the input and the noise report's first line hold it escaped,
// as one line of UTF-8 (one_line), and plumb reads the LAS back.
TEST_F(CliOutputs, FileNamesAreEscapedInLasAndTextReports) {
  TempDir d;
  const std::string input = d.file("su\nrvey\xff.csv");
  fs::copy_file(f("stationary.csv"), input);
  const std::string escaped = d.path().string() + "/su\\nrvey\\xff.csv";
  for (const bool corrected : {false, true}) {
    SCOPED_TRACE(corrected ? "correct" : "angles");
    const std::string las = d.file(corrected ? "c.las" : "a.las");
    const CliResult r = corrected ? run_plumb_io({"correct", f("table.json"), input, "-o", las}, "")
                                  : run_plumb_io({"angles", input, "-o", las}, "");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string text = read_file(las);
    EXPECT_NE(text.find("\nWritten by plumb from the CSV file " + escaped + ".\n"), std::string::npos) << text;
    EXPECT_TRUE(is_valid_utf8(text));
    EXPECT_EQ(run_plumb_io({"angles", las, "-o", d.file("again.csv")}, "").exit_code, 0);
  }
  const CliResult n = run_plumb_io({"noise", input, "--average", "10"}, "");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_EQ(n.out.rfind(escaped + ": ", 0), 0u) << n.out.substr(0, 200);
  EXPECT_TRUE(is_valid_utf8(n.out));
}

// one_line against hand-written escapes: control characters, and each byte
// of what is not well-formed UTF-8 (a stray continuation byte, a truncated
// sequence, an overlong form, a surrogate, above U+10FFFF) as \xNN, while
// well-formed characters of 2, 3 and 4 bytes stay.
TEST(OneLine, EscapesControlCharactersAndBytesThatAreNotUtf8) {
  EXPECT_EQ(one_line("plain name.csv"), "plain name.csv");
  EXPECT_EQ(one_line("a\nb\rc\x01\x7f\td"), "a\\nb\\rc\\x01\\x7f\td");
  EXPECT_EQ(one_line("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
            "\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");
  EXPECT_EQ(one_line("st\xff\xfe.csv"), "st\\xff\\xfe.csv");
  EXPECT_EQ(one_line("\x80x"), "\\x80x");
  EXPECT_EQ(one_line("end\xe2\x82"), "end\\xe2\\x82");
  EXPECT_EQ(one_line("\xc0\xaf"), "\\xc0\\xaf");
  EXPECT_EQ(one_line("\xed\xa0\x80"), "\\xed\\xa0\\x80");
  EXPECT_EQ(one_line("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");
  EXPECT_TRUE(has_control_characters("\xff"));
  EXPECT_FALSE(has_control_characters("\xc3\xa9"));
}

TEST(AtomicOutput, UncommittedOutputLeavesNothing) {
  TempDir dir;
  {
    AtomicOutput out(dir.file("out.csv"));
    out.stream() << "partial";
    EXPECT_TRUE(fs::exists(out.temp_path()));
  }
  EXPECT_TRUE(list_dir(dir.path()).empty());
  {
    AtomicOutput out(dir.file("out.csv"));
    out.stream() << "whole\n";
    out.commit();
    EXPECT_TRUE(out.temp_path().empty());
  }
  EXPECT_EQ(list_dir(dir.path()), std::vector<std::string>{"out.csv"});
  EXPECT_EQ(read_file(dir.file("out.csv")), "whole\n");
}

}  // namespace
}  // namespace plumb::test
