// plumb model (--sigma SX,SY,SZ | --noise NOISE.json) [--mu MX,MY,MZ] [--samples N]
//   [--inc FROM:TO:STEP] [--tf-step DEG] [--seed N] [--method mc|analytic|both]
//   [--threads N] [--azi DEG] [--dip DEG] [--mag-sigma SX,SY,SZ] [--json] [-o OUT.csv]
// How the primary converters' noise spreads into toolface, inclination and
// azimuth, per inclination, averaged over toolface (paper Figs. 1-2;
// docs/noise.md). The run and its JSON: plumb/core/model_run.hpp.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/model_run.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/model_run_file.hpp>
#include <plumb/io/noise_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {
struct ModelCliOptions {
  std::string sigma, noise, mu, mag_sigma, inc = "0.05:20:0.05", method = "mc", output;
  ModelOptions model;
  bool json = false;
};

/// FROM:TO:STEP (deg) -> FROM, FROM + STEP, ... <= TO (+ a rounding margin).
std::vector<double> parse_inc_range(const std::string& text) {
  std::vector<double> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t colon = text.find(':', start);
    const auto v =
        csv::parse_number(text.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (!v) throw UsageError(fmt::format("--inc: expected FROM:TO:STEP in degrees, got '{}'", text));
    parts.push_back(*v);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() == 1) parts = {parts[0], parts[0], 1.0};
  if (parts.size() != 3) throw UsageError(fmt::format("--inc: expected FROM:TO:STEP in degrees, got '{}'", text));
  const double from = parts[0], to = parts[1], step = parts[2];
  if (!(from >= 0 && to <= 180 && from <= to))
    throw UsageError(fmt::format("--inc: need 0 <= FROM <= TO <= 180, got '{}'", text));
  if (!(step > 0)) throw UsageError(fmt::format("--inc: STEP must be > 0, got '{}'", text));
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > 1e6) throw UsageError(fmt::format("--inc: '{}' makes more than 10^6 inclinations", text));
  std::vector<double> out;
  for (std::size_t k = 0; k < std::size_t(count); ++k) out.push_back(from + double(k) * step);
  return out;
}

/// A value of the text table; the model's only values that are not finite
/// are infinities (first order at 0 deg, the circular sd of a uniform angle).
// An empty value (not finite: the circular sd at inclination 0, where R = 0)
// is "-", as in evaluate's summary; the CSV leaves it empty, the JSON null.
std::string shown(const std::optional<double>& v, int digits = 5) {
  return v ? fmt::format("{:.{}g}", *v, digits) : std::string("-");
}

void run_model_command(const ModelCliOptions& o, OutputScope& outputs) {
  refuse_json_beside_stdout_output(o.json, o.output);
  if (o.sigma.empty() == o.noise.empty()) throw UsageError("give exactly one of --sigma and --noise");
  const ModelMethod method = parse_model_method(o.method);
  ModelOptions m = o.model;
  std::string source = "--sigma";
  if (!o.sigma.empty()) {
    m.sigma = parse_triple("--sigma", o.sigma);
  } else {
    const NoiseSummary n = read_noise_json(o.noise);
    m.sigma = n.sigma;          // the noise mean of a stationary record is 0 by construction
    m.mag_sigma = n.mag_sigma;  // the record's magnetometer, when it had one (--mag-sigma overrides it)
    source = fmt::format("{} (average {})", o.noise, n.average);
  }
  if (!o.mu.empty()) m.mu = parse_triple("--mu", o.mu);
  if (!o.mag_sigma.empty()) m.mag_sigma = parse_triple("--mag-sigma", o.mag_sigma);
  validate(m);
  const ModelRun run = plumb::run_model(m, method, parse_inc_range(o.inc));
  const auto columns = model_columns(method);

  if (!o.output.empty()) {
    AtomicOutput out(o.output, outputs);
    out.stream() << "# command: " << command_line() << "\n";
    out.stream() << fmt::format("# plumb model --method {} --samples {} --seed {} --tf-step {} --azi {} --dip {}\n",
                                o.method, m.samples, m.seed, m.tf_step_deg, m.azi_deg, m.dip_deg);
    out.stream() << fmt::format("# sigma {},{},{} from {}; mu {},{},{}; magnetometer {}\n", m.sigma.x, m.sigma.y,
                                m.sigma.z, one_line(source), m.mu.x, m.mu.y, m.mu.z,
                                m.mag_sigma
                                    ? fmt::format("sigma {},{},{}", m.mag_sigma->x, m.mag_sigma->y, m.mag_sigma->z)
                                    : std::string("noise-free"));
    std::vector<std::string> header{"inc_deg"};
    for (const ModelColumn& c : columns) header.push_back(c.name);
    csv::write_row(out.stream(), header);
    for (const ModelRunRow& row : run.rows) {
      std::vector<std::string> cells{csv::format_number(row.inc_deg)};
      for (const ModelColumn& c : columns) {
        const std::optional<double>& v = row.*c.value;
        cells.push_back(v ? csv::format_number(*v) : std::string());  // not finite: empty
      }
      csv::write_row(out.stream(), cells);
    }
    out.commit();
  }

  if (o.json) {
    std::cout << model_run_to_json(run);
    return;
  }
  if (o.output.empty() || o.output != "-") {
    const bool mc = method != ModelMethod::analytic, an = method != ModelMethod::monte_carlo;
    std::cout << fmt::format(
        "noise model ({}), sigma = {:.4g}, {:.4g}, {:.4g} from {}; averaged over toolface every {} deg\n",
        mc ? (an ? "Monte Carlo and analytic" : fmt::format("Monte Carlo, {} draws per point", m.samples)) : "analytic",
        m.sigma.x, m.sigma.y, m.sigma.z, source, m.tf_step_deg);
    std::cout << fmt::format("{:>9} {:>13} {:>13} {:>13} {:>13}\n", "inc_deg", "sigma_tf_deg", "sigma_inc_deg",
                             "sigma_azi_deg", "circ_sd_deg");
    for (const ModelRunRow& row : run.rows)
      std::cout << fmt::format("{:>9.4g} {:>13} {:>13} {:>13} {:>13}\n", row.inc_deg, shown(row.sigma_tf_deg),
                               shown(row.sigma_inc_deg), shown(row.sigma_azi_deg), shown(row.circ_sd_tf_deg));
    std::cout << fmt::format("mean sigma_inc = {} deg\n", shown(run.mean_sigma_inc_deg, 4));
  }
}
}  // namespace

void add_model(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<ModelCliOptions>();
  auto* cmd = app.add_subcommand("model", "Spread of toolface, inclination and azimuth caused by sensor noise");
  cmd->add_option("--sigma", o->sigma, "noise sd per accelerometer axis SX,SY,SZ, normalised units, after averaging");
  input_file(cmd->add_option("--noise", o->noise, "take the sigmas from plumb noise -o NOISE.json instead of --sigma"));
  cmd->add_option("--mu", o->mu, "noise mean per axis MX,MY,MZ (default 0,0,0)");
  cmd->add_option("--samples", o->model.samples,
                  fmt::format("Monte Carlo draws per (inclination, toolface) point, 2 to {}", max_model_draws))
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--inc", o->inc, "inclinations FROM:TO:STEP, deg (or one value)")->capture_default_str();
  cmd->add_option("--tf-step", o->model.tf_step_deg, "toolface grid step, deg (0, step, ... < 360)")
      ->capture_default_str();
  cmd->add_option("--seed", o->model.seed, "Monte Carlo seed (same seed, same output, any thread count)")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--method", o->method, "mc (Monte Carlo), analytic, or both")->capture_default_str();
  cmd->add_option("--threads", o->model.threads,
                  fmt::format("worker threads, 0 to {}; 0 = all cores", max_model_threads))
      ->check(whole_number(max_model_threads))
      ->capture_default_str();
  cmd->add_option("--azi", o->model.azi_deg, "tool azimuth for sigma_azi, deg")->capture_default_str();
  cmd->add_option("--dip", o->model.dip_deg, "magnetic dip for sigma_azi, deg")->capture_default_str();
  cmd->add_option(
      "--mag-sigma", o->mag_sigma,
      "magnetometer noise SX,SY,SZ (normalised); default: the NOISE.json's magnetometer with --noise, else noise-free");
  cmd->add_flag("--json", o->json, "print the result as JSON on stdout");
  output_file(cmd->add_option("-o,--output", o->output, "also write the rows as CSV (- for stdout)"));
  cmd->footer(
      "sigma_tf is the RMS of the wrapped toolface deviation from its circular mean (the paper's SKO),\n"
      "circ_sd_tf is sqrt(-2 ln R); sigma_inc the sd of inclination; sigma_azi as sigma_tf for the azimuth\n"
      "with a noise-free magnetometer (unless --mag-sigma, or --noise of a record with one). Every value is the mean "
      "over the toolface grid.\n"
      "--method analytic: exact projected-normal toolface, first-order inclination and azimuth (docs/noise.md).");
  // --noise, when given, is the one input.
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->noise, [&] { run_model_command(*o, outputs); }); });
}

}  // namespace plumb::cli
