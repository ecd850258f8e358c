// plumb limits TABLE.json (--sigma SX,SY,SZ | --noise NOISE.json) --inc-accuracy DEG
//   [--mu MX,MY,MZ] [--json] [-o TABLE_WITH_LIMITS.json]
// Dead-zone bound (eq. 7) and applicability bound (eq. 9); docs/method.md.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include <plumb/core/error.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/noise_file.hpp>
#include <plumb/io/table_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {
struct LimitsOptions {
  std::string table, sigma, noise, mu = "0,0,0", output, stand;
  double inc_accuracy_deg = 0;
  bool json = false, accept_edited_table = false;
};

void print_json(const CalibrationTable& table, const MethodLimits& l) {
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j{{"inc_lim_deg", l.inc_lim_deg},
                   {"inc_min_deg", opt(l.inc_min_deg)},
                   {"inc_upper_deg", opt(l.inc_upper_deg)},
                   {"sigma_inc_deg", l.sigma_inc_deg},
                   {"inc_accuracy_deg", l.inc_accuracy_deg},
                   {"sigma_xyz", l.sigma_xyz},
                   {"note", l.inc_min_note}};
  if (!table.accepted_edit.empty()) j["accepted_edit"] = table.accepted_edit;
  if (l.model)
    j["model"] = {{"inc_min_deg", opt(l.model->inc_min_deg)},
                  {"inc_extrap_deg", opt(l.model->inc_extrap_deg)},
                  {"residual_ratio_max", l.model->residual_ratio_max},
                  {"note", l.model->note}};
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

// The residual-error model's limits (docs/model.md).
void print_model_limits(const ModelLimits& m) {
  std::cout << fmt::format("  model: P_max = 4 sigma_tf with the model's correction (eq. 9) at theta_min = {}\n",
                           m.inc_min_deg ? fmt::format("{:.4f} deg", *m.inc_min_deg) : std::string("none"));
  std::cout << fmt::format(
      "  model: extrapolation below the lowest row holds down to {}\n",
      m.inc_extrap_deg ? fmt::format("{:.4f} deg", *m.inc_extrap_deg) : std::string("the bottom of the search"));
  std::cout << fmt::format("  model: largest residual after the model = {:.2f} x 4 sigma_tf\n", m.residual_ratio_max);
  std::cout << "  model: " << m.note << "\n";
}

void print_text(const CalibrationTable& table, const MethodLimits& l) {
  if (!table.accepted_edit.empty()) std::cout << "warning: " << one_line(table.accepted_edit) << "\n";
  std::cout << "verdict by inclination:\n";
  for (const InclinationVerdict& v : limit_verdicts(l, table.reference_inc_deg))
    std::cout << fmt::format("  {:<20} {}: {}\n", verdict_range_text(v), verdict_label(v.verdict), v.meaning);
  std::cout << "how (docs/method.md, the paper's eq. 7-9):\n";
  std::cout << fmt::format("  dead zone: theta_lim = |{}| + 2 x {:.5f} = {:.4f} deg (eq. 7)\n", l.inc_accuracy_deg,
                           l.sigma_inc_deg, l.inc_lim_deg);
  if (l.inc_min_deg)
    std::cout << fmt::format("  P_max = 4 sigma_tf at theta_min = {:.4f} deg (eq. 9){}\n", *l.inc_min_deg,
                             *l.inc_min_deg < l.inc_lim_deg ? ", inside the dead zone" : "");
  else
    std::cout << "  no theta_min (eq. 9)\n";
  if (l.inc_upper_deg)
    std::cout << fmt::format("  P_max < 4 sigma_tf again above {:.4f} deg (eq. 8)\n", *l.inc_upper_deg);
  std::cout << "  " << l.inc_min_note << "\n";
  if (l.model) print_model_limits(*l.model);
}

void run_limits(const LimitsOptions& o, OutputScope& outputs) {
  refuse_json_beside_stdout_output(o.json, o.output);
  if (o.sigma.empty() == o.noise.empty()) throw UsageError("give exactly one of --sigma and --noise");
  CalibrationTable table = load_table(o.table, o.accept_edited_table);
  if (!o.stand.empty())
    naming_input_on_bad_alloc(o.stand, [&] { check_table_source(table, o.table, o.stand, read_whole(o.stand)); });
  Vec3<double> sigma{}, mu = parse_triple("--mu", o.mu);
  if (!o.sigma.empty()) {
    sigma = parse_triple("--sigma", o.sigma);
  } else {
    sigma = read_noise_json(o.noise).sigma;  // the noise mean of a stationary record is 0 by construction
  }
  const MethodLimits l = noise_limits(table, sigma, mu, o.inc_accuracy_deg);
  if (!o.output.empty()) {
    table.limits = l;
    write_table_file(o.output, table, outputs);
    if (o.output == "-") return;  // the table is all that standard output carries
  }
  if (o.json)
    print_json(table, l);
  else
    print_text(table, l);
}
}  // namespace

void add_limits(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<LimitsOptions>();
  auto* cmd = app.add_subcommand("limits", "Dead zone (eq. 7) and applicability (eq. 9) of the correction");
  updated_input_file(cmd->add_option("table", o->table, "table JSON (-o may name it: the limits stored in it)"))
      ->required();
  cmd->add_option("--sigma", o->sigma, "noise sd per axis SX,SY,SZ, normalised units, after averaging");
  input_file(cmd->add_option("--noise", o->noise, "noise figures from plumb noise -o NOISE.json"));
  cmd->add_option("--mu", o->mu, "noise mean per axis (with --sigma)")->capture_default_str();
  cmd->add_option("--inc-accuracy", o->inc_accuracy_deg,
                  "permitted absolute inclination error of the tool (its spec sheet), deg")
      ->required();
  output_file(cmd->add_option("-o,--output", o->output, "write the table with the limits stored in it"));
  cmd->add_flag("--json", o->json, "print {\"inc_lim_deg\",\"inc_min_deg\",...} as JSON");
  input_file(cmd->add_option(
      "--stand", o->stand,
      "the stand CSV the table was built from: refused unless its SHA-256 is the table's source_sha256"));
  add_accept_edited_table(*cmd, o->accept_edited_table);
  // The input read last (the table, then --stand, then --noise) is the one worked on.
  cmd->callback([o, &outputs] {
    const std::string& last = !o->noise.empty() ? o->noise : !o->stand.empty() ? o->stand : o->table;
    naming_input_on_bad_alloc(last, [&] { run_limits(*o, outputs); });
  });
}

}  // namespace plumb::cli
