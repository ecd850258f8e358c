// plumb noise IN.csv [--average N] [--period S] [--json] [-o NOISE.json]
// Noise of the primary converters from a stationary record (paper eq. 4;
// docs/noise.md). NOISE.json is written by plumb/core/noise.hpp.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <plumb/core/error.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/noise_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {
struct NoiseCliOptions {
  std::string input, output, base;
  std::size_t average = paper::samples_per_frame;
  std::optional<double> period_s;
  bool json = false;
};

void print_triad(std::ostream& out, const char* title, const TriadNoise& t, const NoiseReport& r) {
  out << fmt::format("{} (normalised by the record's mean magnitude {:.7g}; frames of {} samples, n = {}):\n", title,
                     t.magnitude_mean, r.average, r.frames);
  out << fmt::format("  {:<4} {:>13} {:>11} {:>25} {:>8} {:>8} {:>10}\n", "axis", "mean", "sigma", "sigma 95% interval",
                     "A*^2", "p", "normal 5%");
  for (const auto& a : t.axes)
    out << fmt::format("  {:<4} {:>13.7g} {:>11.4e} [{:>10.4e}, {:>10.4e}] {:>8.3f} {:>8.3f} {:>10}\n", a.name, a.mean,
                       a.sigma, a.sigma_lo95, a.sigma_hi95, a.ad.a2_star, a.ad.p_value,
                       a.ad.normal_at_5pct ? "yes" : "rejected");
  out << fmt::format("  spread of sigma: max/min - 1 = {:.1f}%, within +-{:.1f}% of the mean\n", t.spread_ratio * 100,
                     t.spread_pct);
  out << "  correlation of the frames:\n";
  for (int a = 0; a < 3; ++a)
    out << fmt::format("    {:<4} {:>7.3f} {:>7.3f} {:>7.3f}\n", t.axes[a].name, t.correlation[a][0],
                       t.correlation[a][1], t.correlation[a][2]);
  out << "  sigma after averaging N (white noise would fall as 1/sqrt(N)):\n";
  out << fmt::format("    {:>7} {:>8} {:>11} {:>11} {:>11}\n", "N", "frames", t.axes[0].name, t.axes[1].name,
                     t.axes[2].name);
  for (const auto& p : t.sweep)
    out << fmt::format("    {:>7} {:>8} {:>11.4e} {:>11.4e} {:>11.4e}\n", p.average, p.frames, p.sigma[0], p.sigma[1],
                       p.sigma[2]);
  out << fmt::format("  overlapping Allan deviation (tau0 = {:.6g} s, {}):\n", r.period_s, r.period_from);
  out << fmt::format("    {:>10} {:>9} {:>11} {:>11} {:>11}\n", "tau_s", "terms", t.axes[0].name, t.axes[1].name,
                     t.axes[2].name);
  for (std::size_t k = 0; k < t.axes[0].allan.size(); ++k)
    out << fmt::format("    {:>10.4g} {:>9} {:>11.4e} {:>11.4e} {:>11.4e}\n", t.axes[0].allan[k].tau_s,
                       t.axes[0].allan[k].terms, t.axes[0].allan[k].adev, t.axes[1].allan[k].adev,
                       t.axes[2].allan[k].adev);
  for (const auto& a : t.axes) {
    const AllanFloor& f = a.floor;
    if (f.low_frequency)
      out << fmt::format(
          "  {}: the Allan deviation falls as 1/sqrt(tau) up to tau = {:.4g} s (N = {:.0f} samples) and lies above "
          "that line from {:.4g} s on: low-frequency noise; averaging longer helps less. Lowest {:.3e} at {:.4g} s.\n",
          a.name, *f.white_until_s, *f.white_until_s / r.period_s, *f.departs_at_s, f.min_adev, f.min_tau_s);
    else
      out << fmt::format(
          "  {}: the Allan deviation falls as 1/sqrt(tau) over the whole record (to {:.4g} s): no low-frequency floor "
          "seen; a longer record may show one.\n",
          a.name, a.allan.empty() ? 0.0 : a.allan.back().tau_s);
  }
}

void run_noise(const NoiseCliOptions& o, OutputScope& outputs) {
  refuse_json_beside_stdout_output(o.json, o.output);
  Input in(o.input);
  StationaryRecord rec = read_stationary_csv(in.stream(), in.name());
  // noise reads gx..bz as they stand: a base calibration fitted under another mapping does not apply
  if (!o.base.empty()) apply_base(load_base(o.base, AxisMap{}).calibration, rec);
  NoiseOptions no;
  no.average = o.average;
  no.period_s = o.period_s;
  const NoiseReport r = analyze_noise(rec, no);
  if (!o.output.empty()) write_noise_file(o.output, r, outputs);
  if (o.json) {
    write_noise_json(std::cout, r);
    return;
  }
  if (o.output == "-") return;
  std::cout << fmt::format("{}: {} samples, period {:.6g} s ({}), {:.4g} s long\n", one_line(r.source), r.samples,
                           r.period_s, r.period_from, double(r.samples) * r.period_s);
  print_triad(std::cout, "accelerometer", r.accel, r);
  if (r.mag) print_triad(std::cout, "magnetometer", *r.mag, r);
}
}  // namespace

void add_noise(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<NoiseCliOptions>();
  auto* cmd =
      app.add_subcommand("noise", "Noise of the sensors from a stationary record: sigma, normality, Allan deviation");
  input_file(
      cmd->add_option("input", o->input, "stationary samples CSV (gx,gy,gz; bx,by,bz and t optional); - for stdin"))
      ->required();
  // analyze_noise checks --average >= 1 and --period (ParameterError).
  cmd->add_option("--average", o->average, "N samples per frame for the statistics")
      ->check(whole_number())
      ->capture_default_str();
  add_base_option(*cmd, o->base);
  cmd->add_option("--period", o->period_s,
                  fmt::format("sample period, s (default: from the t column, else {})", paper::sample_period_s));
  cmd->add_flag("--json", o->json, "print NOISE.json on stdout instead of the text report");
  output_file(cmd->add_option("-o,--output", o->output,
                              "write NOISE.json (schema plumb.noise, version 1) for model and limits"));
  cmd->footer(
      "Each triad is divided by the record's mean magnitude (normalised units, as in the paper's eq. 4).\n"
      "sigma is the sd of frames of N samples; A*^2 is Anderson-Darling with estimated mean and variance\n"
      "(Stephens 1974), 'normal 5%' its decision against 0.752. The Allan deviation is overlapping, at\n"
      "tau = 2^k tau0; the report says where it stops falling as 1/sqrt(tau) (docs/noise.md).");
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->input, [&] { run_noise(*o, outputs); }); });
}

}  // namespace plumb::cli
