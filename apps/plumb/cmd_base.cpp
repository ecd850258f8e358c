// plumb base SHOTS.csv|.las -o BASE.json [--axes MAP] [--model auto|linear|...]
//   [--drop SHOT,...] [--input-format csv|las] [--json]
// The base calibration of both triads from shots in many directions
// (docs/base.md): the fit, its uncertainties and its quality (PocketTopo's
// delta, the leave-one-group-out direction error, the bad shots).
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <set>

#include <plumb/core/base_fit.hpp>
#include <plumb/core/error.hpp>
#include <plumb/io/base_file.hpp>
#include <plumb/io/shots_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {

constexpr double rad_to_deg_v = 180.0 / 3.14159265358979323846;

struct BaseOptions {
  std::string input, output, axes, model = "auto", drop, input_format;
  bool json = false;
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = text.find(',', start);
    const auto item = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (item.empty()) throw UsageError("--drop: an empty shot name (give SHOT,SHOT,...)");
    out.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::string fixed_or_none(const std::optional<double>& v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string("-");
}

void print_text(const BaseOptions& o, const BaseFitResult& r, std::size_t dropped) {
  const auto& c = r.calibration;
  std::cout << fmt::format("base calibration {}: {} shots ({} dropped), {} group{}, model {} ({})\n",
                           one_line(o.output), r.shots.size(), dropped, r.groups.size(),
                           r.groups.size() == 1 ? "" : "s", base_model_name(c.model),
                           r.model_chosen ? "chosen by leave-one-group-out cross-validation" : "as given or default");
  if (!r.models.empty()) {
    std::cout << "  model            delta    held-out direction error, deg\n";
    for (const auto& m : r.models)
      std::cout << fmt::format("  {:<15}  {:>6.4f}  {:>8}\n", base_model_name(m.model), m.delta,
                               fixed_or_none(m.held_out_direction_deg, 4));
  }
  std::cout << fmt::format("delta (PocketTopo's figure): {:.4f}\n", r.delta);
  std::cout << fmt::format("held-out direction error (leave one group out, rms): {}\n",
                           r.held_out_direction_deg
                               ? fmt::format("{:.4f} deg", *r.held_out_direction_deg)
                               : std::string("none (it needs two groups the others can do without)"));
  std::cout << fmt::format("|G| = {:.6g} +- {:.2g}, |B| = {:.6g} +- {:.2g} (input units), dip {:.4f} +- {:.4f} deg\n",
                           c.accelerometer.magnitude, r.accelerometer_sd.magnitude, c.magnetometer.magnitude,
                           r.magnetometer_sd.magnitude, c.dip_rad * rad_to_deg_v, r.dip_sd_rad * rad_to_deg_v);
  std::cout << "  group   shots  rms_deg  roll span deg  held-out deg\n";
  for (const auto& g : r.groups)
    std::cout << fmt::format("  {:<6}  {:>5}  {:>7.3f}  {:>13.1f}  {:>12}\n", one_line(g.group), g.shots, g.rms_deg,
                             g.roll_span_deg, fixed_or_none(g.held_out_direction_deg, 3));
  std::size_t bad = 0;
  for (const auto& s : r.shots) bad += s.bad;
  std::cout << fmt::format("bad shots: {}\n", bad == 0 ? std::string("none") : "");
  for (const auto& s : r.shots)
    if (s.bad)
      std::cout << fmt::format("  shot {} (group {}, line {}): {:.3f} deg\n", one_line(s.name),
                               s.group.empty() ? "-" : one_line(s.group), s.line, s.total_deg);
}

void run_base(const BaseOptions& o, OutputScope& outputs) {
  refuse_json_beside_stdout_output(o.json, o.output);
  BaseFitOptions fit;
  if (o.model != "auto") {
    fit.model = parse_base_model(o.model);
    if (!fit.model)
      throw UsageError(fmt::format(
          "--model: '{}' is not one of auto, linear, quadratic-g, quadratic, cubic, quadratic-cubic", o.model));
  }
  std::optional<LogFormat> format;
  if (!o.input_format.empty()) format = parse_log_format(o.input_format);
  const AxisMap axes = AxisMap::parse(o.axes);
  const std::string bytes = read_whole(o.input, SIZE_MAX, max_line_bytes);
  auto shots = read_base_shots(bytes, o.input, axes, format);
  BaseFileInfo info;
  info.source = o.input;
  info.source_sha256 = sha256_hex(bytes);
  info.axes = axes.to_string();
  if (!o.drop.empty()) {
    const auto names = split_names(o.drop);
    std::set<std::string> wanted(names.begin(), names.end());
    if (wanted.size() != names.size()) throw UsageError("--drop: a shot named twice");
    std::vector<BaseShot> kept;
    for (auto& s : shots)
      if (wanted.erase(s.name))
        info.dropped.push_back(s.name);
      else
        kept.push_back(std::move(s));
    if (!wanted.empty())
      throw DataError(
          o.input, 0,
          fmt::format("--drop: no shot named '{}' (the shot column, else the row number)", one_line(*wanted.begin())));
    shots = std::move(kept);
  }
  fit.source = o.input;
  const BaseFitResult r = fit_base(shots, fit);
  write_base_file(o.output, r, info, outputs);
  for (const auto& w : r.warnings) defer_message("plumb: warning: " + one_line(w));
  if (o.output == "-") return;
  if (o.json) {
    std::ostringstream text;
    write_base_json(text, r, info);
    std::cout << text.str();
  } else {
    print_text(o, r, info.dropped.size());
  }
}

}  // namespace

void add_base(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<BaseOptions>();
  auto* cmd = app.add_subcommand(
      "base", "Fit the base calibration of both triads from shots in many directions (docs/base.md)");
  input_file(cmd->add_option("shots", o->input,
                             "shots CSV or LAS: gx,gy,gz,bx,by,bz (any units), optional group and shot columns; - for "
                             "stdin"))
      ->required();
  output_file(cmd->add_option("-o,--output", o->output, "BASE.json to write"))->required();
  add_axes(*cmd, o->axes);
  cmd->add_option("--model", o->model,
                  "auto (chosen by leave-one-group-out cross-validation), linear, quadratic-g, quadratic, cubic or "
                  "quadratic-cubic")
      ->capture_default_str();
  cmd->add_option("--drop", o->drop,
                  "shots to leave out, by name: SHOT,SHOT,... (the shot column, else the row number)");
  cmd->add_option("--input-format", o->input_format, "csv or las (default: by the extension, else the content)");
  cmd->add_flag("--json", o->json, "print BASE.json's content instead of the summary");
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->input, [&] { run_base(*o, outputs); }); });
}

}  // namespace plumb::cli
