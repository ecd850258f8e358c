// plumb demo [-o DIR] [--seed N]
// The main job on the embedded default sensor: a virtual inclinometer with the
// paper's noise on a virtual stand, through every step of the method, into
// DIR/report.html. Each step runs this very executable with the same
// arguments a user would type, so every artifact in DIR can be re-made, and
// every headline number re-checked, by hand (DIR/commands.sh lists them).
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/method.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/evaluation_file.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/output_file.hpp"
#include "report/process.hpp"

namespace plumb::cli {

namespace {

struct DemoOptions {
  std::string dir = "plumb-demo";
  std::uint64_t seed = 1;
  double inc_accuracy_deg = paper::inc_accuracy_deg;
  double duration_s = paper::stationary_record_s;
};

// A word of a POSIX sh command line: as it is when it holds only characters
// no shell reads specially, else single-quoted (inside which only ' itself
// needs care; a newline stays literal).
std::string quoted(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                       "0123456789_-+./=:,%@") == std::string::npos;
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `plumb ARGS` (this executable) through plumb::run_process, its
// standard output kept in `stdout_path` when given (written whole); a failing
// step is a DataError naming it, after the step's own message.
class Steps {
 public:
  Steps(const std::string& dir, OutputScope& outputs)
      : dir_(dir), script_path_(dir + "/commands.sh"), outputs_(outputs) {
    exe_ = std::filesystem::read_symlink("/proc/self/exe").string();
    script_ = "#!/bin/sh\n# The steps of plumb demo, to run by hand from this directory's parent.\nset -e\n";
  }
  void run(const std::string& what, const std::vector<std::string>& args, const std::string& stdout_path = "") {
    const auto t0 = std::chrono::steady_clock::now();
    std::cerr << fmt::format("plumb demo: {:<44}", what) << std::flush;
    std::string line = "plumb";
    for (const auto& a : args) line += " " + quoted(a);
    if (!stdout_path.empty()) line += " > " + quoted(stdout_path);
    script_ += line + "\n";
    {  // written again after every step: it lists the steps run so far, whole
      AtomicOutput script(script_path_, outputs_);
      script.stream() << script_;
      script.commit_now();  // in place now: it lists the steps so far, whatever ends the demo
    }
    std::vector<std::string> argv{exe_};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult r = run_process(argv);
    if (r.exit_code != 0) {
      std::cerr << (r.signal ? fmt::format("  killed by signal {}\n", r.signal)
                             : fmt::format("  failed (exit {})\n", r.exit_code))
                << r.err << std::flush;
      throw DataError(dir_, 0, fmt::format("demo step '{}' failed: {}", what, line));
    }
    if (!stdout_path.empty()) {
      AtomicOutput out(stdout_path, outputs_);
      out.stream() << r.out;
      out.commit_now();  // in place now: a later step reads it (report --model)
    }
    std::cerr << fmt::format("{:6.1f} s\n",
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
              << r.err << std::flush;  // the step's own notes, e.g. "plumb: wrote report.html"
  }

 private:
  std::string dir_, exe_, script_path_;
  std::string script_;
  OutputScope& outputs_;
};

// The steps' options, checked before the first step runs (by the library's
// own checks): a bad one is a usage error that leaves nothing.
void check_demo_options(const DemoOptions& o) {
  StationaryPlan record;
  record.duration_s = o.duration_s;
  validate(default_sensor(), record);
  validate_inc_accuracy(o.inc_accuracy_deg);
  const double min_duration_s = double(min_noise_frames * paper::samples_per_frame) * default_sensor().sample_period_s;
  if (!(o.duration_s >= min_duration_s))
    throw UsageError(
        fmt::format("--duration: the noise step needs {} frames of {} samples, a record of at least "
                    "{:g} s; got {} s",
                    min_noise_frames, paper::samples_per_frame, min_duration_s, o.duration_s));
  if (o.dir == "-")
    throw UsageError("-o: the demo writes a directory of files; '-' (standard output) cannot hold them");
}

// The output directory, made; as the steps are given it (a name that starts
// with '-' as "./-x": every step would read it as an option).
std::string demo_directory(const DemoOptions& o) {
  const std::string dir = o.dir.front() == '-' ? "./" + o.dir : o.dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw DataError(o.dir, 0, "cannot create the output directory: " + ec.message());
  return dir;
}

// Every step, as a user would type it; `f` names a file in the directory.
void run_steps(Steps& steps, const DemoOptions& o, const std::function<std::string(const char*)>& f) {
  const std::string s0 = std::to_string(o.seed), s1 = std::to_string(o.seed + 1), s2 = std::to_string(o.seed + 2);
  const std::string acc = csv::format_number(o.inc_accuracy_deg);
  // The default sensor samples every paper::sample_period_s; the noise step
  // averages the paper's samples_per_frame into a frame.
  steps.run(fmt::format("stationary record ({:g} h at {:g} ms)", o.duration_s / 3600, paper::sample_period_s * 1e3),
            {"simulate", "stationary", "--seed", s0, "--duration", csv::format_number(o.duration_s), "-o",
             f("stationary.csv")});
  steps.run("noise of the sensors", {"noise", f("stationary.csv"), "--average",
                                     std::to_string(paper::samples_per_frame), "-o", f("noise.json")});
  steps.run("noise model (paper Fig. 1 sweep)", {"model", "--noise", f("noise.json"), "--seed", s0, "--json"},
            f("model.json"));
  steps.run("calibration stand", {"simulate", "stand", "--seed", s1, "-o", f("stand.csv")});
  steps.run("calibration table",
            {"calibrate", f("stand.csv"), "-o", f("table.json"), "--sensor-id", "virtual plumb-default", "--json"},
            f("calibrate.json"));
  steps.run(
      "limits (eq. 7, 9)",
      {"limits", f("table.json"), "--noise", f("noise.json"), "--inc-accuracy", acc, "-o", f("table.json"), "--json"},
      f("limits.json"));
  steps.run("check positions", {"simulate", "check", "--seed", s2, "-o", f("check.csv")});
  steps.run("evaluation (the table's default method)",
            {"evaluate", f("table.json"), f("check.csv"), "--noise", f("noise.json"), "--json", "-o",
             f("check_positions.csv")},
            f("evaluation.json"));
  std::string every;
  for (const MethodInfo& info : methods) every += (every.empty() ? "" : ",") + std::string(info.name);
  steps.run("evaluation (every method)",
            {"evaluate", f("table.json"), f("check.csv"), "--method", every, "--noise", f("noise.json"), "--json"},
            f("evaluation_methods.json"));
  // The report shows the evaluations the two steps wrote: every method's
  // bands, and the positions of the table's default method (the report's).
  steps.run("report", {"report", f("table.json"), "--noise", f("noise.json"), "--stand", f("stand.csv"), "--check",
                       f("check.csv"), "--model", f("model.json"), "--evaluation", f("evaluation_methods.json"),
                       "--positions", f("check_positions.csv"), "-o", f("report.html")});
}

// Per band: <inc>, raw and the noise limit, then each method's corrected
// mean and its ratio to the limit; the default method starred.
void print_bands(const Evaluation& ev, const std::string& default_method) {
  std::cout << fmt::format("  toolface mean |error| per band, deg, and corrected / noise limit ({}); * default\n",
                           ev.has_clean ? "limit from the clean readings" : "limit from the noise model");
  std::string head = fmt::format("    {:>7} {:>7} {:>7}", "<inc>", "raw", "limit");
  for (const auto& m : ev.methods) head += fmt::format(" {:>15}", m == default_method ? m + "*" : m);
  std::cout << head << "\n";
  const auto ratio = [](const std::optional<double>& v) { return v ? fmt::format("{:.2f}x", *v) : std::string("-"); };
  for (const BandStats& b : ev.bands) {
    std::string line = fmt::format("    {:7.3f} {:7.4f} {:>7}", b.inc_mean_deg, b.tf_raw_mean,
                                   b.tf_limit_mean ? fmt::format("{:.4f}", *b.tf_limit_mean) : std::string("-"));
    for (const MethodBand& m : b.methods) line += fmt::format(" {:7.4f} {:>7}", m.tf.mean, ratio(m.tf_to_limit));
    std::cout << line << "\n";
  }
}

// The summary: the limits the table stores, its default method, and the
// evaluation of every method as its step wrote it.
void print_summary(const CalibrationTable& table, const Evaluation& ev, double secs, const std::string& report,
                   const std::string& script) {
  const std::string default_method = method_name(recorded_default_method(table));
  const MethodLimits& limits = *table.limits;
  std::cout << fmt::format("plumb demo: done in {:.1f} s; the report is {}\n", secs, one_line(report));
  std::cout << fmt::format("  dead zone theta_lim = {:.4f} deg (eq. 7), theta_min = {} (eq. 9)\n", limits.inc_lim_deg,
                           limits.inc_min_deg ? fmt::format("{:.4f} deg", *limits.inc_min_deg) : std::string("none"));
  std::cout << fmt::format(
      "  default method: {} ({})\n", default_method,
      table.default_method ? "calibrate's cross-validation, recorded in the table" : "the table records none");
  if (table.default_method) std::cout << "    why: " << table.default_method->reason << "\n";
  print_bands(ev, default_method);
  std::cout << "  every step can be re-run by hand: " << one_line(script) << "\n";
}

void run_demo(const DemoOptions& o, OutputScope& outputs) {
  check_demo_options(o);
  const std::string dir = demo_directory(o);
  const auto f = [&](const char* name) { return (std::filesystem::path(dir) / name).string(); };
  const auto t0 = std::chrono::steady_clock::now();
  Steps steps(dir, outputs);
  run_steps(steps, o, f);
  const CalibrationTable table = read_table_file(f("table.json"));
  if (!table.limits) throw DataError(f("table.json"), 0, "the limits step stored no limits in the table");
  const EvaluationSummary evaluated = read_evaluation_file(f("evaluation_methods.json"));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  print_summary(table, evaluated.evaluation, secs, std::filesystem::absolute(f("report.html")).string(),
                f("commands.sh"));
}

}  // namespace

void add_demo(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "The whole method on a virtual inclinometer, into DIR/report.html");
  output_file(cmd->add_option("-o,--output", o->dir, "output directory"))->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of every simulated record; the stand uses N + 1, the check N + 2")
      ->check(whole_number(UINT64_MAX - 2))
      ->capture_default_str();
  cmd->add_option("--inc-accuracy", o->inc_accuracy_deg, "the virtual tool's permitted inclination error, deg")
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "length of the stationary record, s")->capture_default_str();
  cmd->callback([o, &outputs] { run_demo(*o, outputs); });
}

}  // namespace plumb::cli
