// plumb evaluate TABLE.json CHECK.csv [--method ...] [--json] [-o POSITIONS.csv]
// Per inclination band: n, mean and max |dphi| and |dalpha| against the set
// values, raw and corrected, and their ratio (paper Figs. 6-7;
// docs/method.md, "7. Validation").
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "plumb/csv.hpp"
#include "plumb/evaluation.hpp"

namespace plumb::cli {

namespace {
struct EvaluateOptions {
  std::string table, input, method = "spline", axes, extrapolate = "inverse_sine", positions;
  bool json = false;
};

void run_evaluate(const EvaluateOptions& o) {
  const CorrectorOptions copt{parse_method(o.method), parse_extrapolation(o.extrapolate), std::nullopt};
  const AxisMap axes = AxisMap::parse(o.axes);
  const Corrector corrector(load_table(o.table), copt, o.table);
  csv::Input in(o.input);
  const auto checks = read_check_positions(in.stream(), in.name(), axes);
  const Evaluation ev = evaluate_checks(checks, corrector, in.name());

  if (!o.positions.empty()) {
    csv::AtomicOutput out(o.positions);
    csv::write_row(out.stream(),
                   {"station", "inc_deg", "set_inc", "set_tf", "set_azi", "tf_deg", "tf_corr_deg", "azi_deg",
                    "azi_corr_deg", "dtf_raw_deg", "dtf_corr_deg", "dazi_raw_deg", "dazi_corr_deg", "flags"});
    for (const auto& r : ev.positions) {
      std::vector<std::string> f{r.station};
      for (double v : {r.inc_deg, r.set_inc_deg, r.set_tf_deg, r.set_azi_deg, r.tf_deg, r.tf_corr_deg, r.azi_deg,
                       r.azi_corr_deg, r.dtf_raw_deg, r.dtf_corr_deg, r.dazi_raw_deg, r.dazi_corr_deg})
        f.push_back(csv::format_number(v));
      f.push_back(correction_flag_words(r.flags));
      csv::write_row(out.stream(), f);
    }
    out.commit();
  }
  if (o.json) {
    nlohmann::json bands = nlohmann::json::array();
    for (const auto& b : ev.bands)
      bands.push_back({{"band", b.band},
                       {"n", b.n},
                       {"inc_mean_deg", b.inc_mean_deg},
                       {"tf_raw_mean_deg", b.tf_raw_mean},
                       {"tf_raw_max_deg", b.tf_raw_max},
                       {"tf_corr_mean_deg", b.tf_corr_mean},
                       {"tf_corr_max_deg", b.tf_corr_max},
                       {"tf_ratio", b.tf_ratio},
                       {"azi_raw_mean_deg", b.azi_raw_mean},
                       {"azi_raw_max_deg", b.azi_raw_max},
                       {"azi_corr_mean_deg", b.azi_corr_mean},
                       {"azi_corr_max_deg", b.azi_corr_max},
                       {"azi_ratio", b.azi_ratio}});
    std::cout << nlohmann::json{{"table", o.table}, {"check", o.input}, {"method", o.method}, {"bands", bands}}.dump(2)
              << "\n";
    return;
  }
  std::cout << fmt::format("evaluate {} on {} ({}): |error| against the set values, deg\n", o.table, o.input, o.method);
  std::cout << "  band              n   inc_deg | tf raw mean/max   corr mean/max   ratio | azi raw mean/max  corr "
               "mean/max   ratio\n";
  for (const auto& b : ev.bands)
    std::cout << fmt::format(
        "  {:<14} {:>4} {:>9.3f} | {:>7.3f} {:>7.3f}  {:>7.3f} {:>7.3f}  {:>6.2f} | {:>7.3f} {:>7.3f}  {:>7.3f} "
        "{:>7.3f}  {:>6.2f}\n",
        b.band, b.n, b.inc_mean_deg, b.tf_raw_mean, b.tf_raw_max, b.tf_corr_mean, b.tf_corr_max, b.tf_ratio,
        b.azi_raw_mean, b.azi_raw_max, b.azi_corr_mean, b.azi_corr_max, b.azi_ratio);
}
}  // namespace

void add_evaluate(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  auto* cmd = app.add_subcommand("evaluate", "Raw vs corrected toolface and azimuth errors on check positions");
  cmd->add_option("table", o->table, "table JSON")->required();
  cmd->add_option("check", o->input, "check CSV: station,gx..bz,set_inc,set_tf,set_azi[,tilt]; - for stdin")
      ->required();
  cmd->add_option("--method", o->method, "spline, triangulation or linear")->capture_default_str();
  cmd->add_option("--extrapolate", o->extrapolate, "rule below the lowest row: inverse_sine, linear_log, hold")
      ->capture_default_str();
  cmd->add_option("--axes", o->axes, "axis mapping, e.g. gx=-Ay,gy=Ax,gz=Az");
  cmd->add_option("-o,--positions", o->positions, "also write every position's errors to this CSV");
  cmd->add_flag("--json", o->json, "print the bands as JSON");
  cmd->callback([o] { run_evaluate(*o); });
}

}  // namespace plumb::cli
