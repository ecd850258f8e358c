// A run of the noise model and its JSON document; see plumb/core/model_run.hpp.
#include "plumb/core/model_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string_view>

#include <plumb/core/error.hpp>

namespace plumb {

namespace {

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

using R = ModelRunRow;
const std::vector<ModelColumn> kPrimary{{"sigma_tf_deg", &R::sigma_tf_deg},
                                        {"sigma_inc_deg", &R::sigma_inc_deg},
                                        {"sigma_azi_deg", &R::sigma_azi_deg},
                                        {"circ_sd_tf_deg", &R::circ_sd_tf_deg}};
const std::vector<ModelColumn> kBoth{{"sigma_tf_analytic_deg", &R::sigma_tf_analytic_deg},
                                     {"circ_sd_tf_analytic_deg", &R::circ_sd_tf_analytic_deg},
                                     {"circ_sd_tf_closed_deg", &R::circ_sd_tf_closed_deg},
                                     {"sigma_tf_first_order_deg", &R::sigma_tf_first_order_deg},
                                     {"sigma_inc_first_order_deg", &R::sigma_inc_first_order_deg},
                                     {"sigma_azi_first_order_deg", &R::sigma_azi_first_order_deg}};
const std::vector<ModelColumn> kAnalytic{{"circ_sd_tf_closed_deg", &R::circ_sd_tf_closed_deg},
                                         {"sigma_tf_first_order_deg", &R::sigma_tf_first_order_deg}};

}  // namespace

const char* model_method_name(ModelMethod method) {
  switch (method) {
    case ModelMethod::monte_carlo:
      return "mc";
    case ModelMethod::analytic:
      return "analytic";
    case ModelMethod::both:
      return "both";
  }
  return "mc";
}

ModelMethod parse_model_method(const std::string& name) {
  for (ModelMethod m : {ModelMethod::monte_carlo, ModelMethod::analytic, ModelMethod::both})
    if (name == model_method_name(m)) return m;
  throw ParameterError("method", fmt::format("the noise model is mc, analytic or both, got '{}'", name));
}

std::vector<ModelColumn> model_columns(ModelMethod method) {
  std::vector<ModelColumn> c = kPrimary;
  const auto& more = method == ModelMethod::both       ? kBoth
                     : method == ModelMethod::analytic ? kAnalytic
                                                       : std::vector<ModelColumn>{};
  c.insert(c.end(), more.begin(), more.end());
  return c;
}

ModelRun run_model(const ModelOptions& options, ModelMethod method, const std::vector<double>& inc_deg) {
  validate(options);
  const std::size_t toolfaces = toolface_grid_rad(options).size();
  const double points = double(inc_deg.size()) * double(toolfaces);
  if (points > max_model_points)
    throw ParameterError("tf_step_deg", fmt::format("{} inclinations x {} toolfaces make {:.3g} points, more than the "
                                                    "{:.0e} a run may take (about an hour of one core)",
                                                    inc_deg.size(), toolfaces, points, max_model_points));
  if (method != ModelMethod::analytic && points * double(options.samples) > max_model_total_draws)
    throw ParameterError("samples",
                         fmt::format("{:.3g} points x {} draws make {:.3g} draws, more than the {:.0e} a "
                                     "run may take (about 5 hours of one core)",
                                     points, options.samples, points * double(options.samples), max_model_total_draws));
  std::vector<double> inc_rad;
  for (double d : inc_deg) inc_rad.push_back(deg_to_rad(d));
  const bool mc = method != ModelMethod::analytic, an = method != ModelMethod::monte_carlo;
  std::vector<ModelRow> mc_rows;
  std::vector<AnalyticRow> an_rows;
  if (mc) mc_rows = run_monte_carlo(options, inc_rad);
  if (an) an_rows = run_analytic(options, inc_rad);

  ModelRun run;
  run.method = method;
  run.options = options;
  double sum_inc_rad = 0;
  for (std::size_t i = 0; i < inc_deg.size(); ++i) {
    ModelRunRow row;
    row.inc_deg = inc_deg[i];
    // The primary columns: Monte Carlo when run, else the analytic model.
    double tf, csd, inc, azi;
    if (mc) {
      tf = mc_rows[i].sigma_tf_rad, csd = mc_rows[i].circ_sd_tf_rad, inc = mc_rows[i].sigma_inc_rad,
      azi = mc_rows[i].sigma_azi_rad;
    } else {
      tf = an_rows[i].sigma_tf_rad, csd = an_rows[i].circ_sd_tf_rad, inc = an_rows[i].sigma_inc_rad,
      azi = an_rows[i].sigma_azi_rad;
    }
    sum_inc_rad += inc;
    row.sigma_tf_deg = finite(rad_to_deg(tf));
    row.sigma_inc_deg = finite(rad_to_deg(inc));
    row.sigma_azi_deg = finite(rad_to_deg(azi));
    row.circ_sd_tf_deg = finite(rad_to_deg(csd));
    if (an) {
      const AnalyticRow& a = an_rows[i];
      row.circ_sd_tf_closed_deg = finite(rad_to_deg(a.circ_sd_tf_closed_rad));
      row.sigma_tf_first_order_deg = finite(rad_to_deg(a.sigma_tf_first_order_rad));
      if (mc) {
        row.sigma_tf_analytic_deg = finite(rad_to_deg(a.sigma_tf_rad));
        row.circ_sd_tf_analytic_deg = finite(rad_to_deg(a.circ_sd_tf_rad));
        row.sigma_inc_first_order_deg = finite(rad_to_deg(a.sigma_inc_rad));
        row.sigma_azi_first_order_deg = finite(rad_to_deg(a.sigma_azi_rad));
      }
    }
    run.rows.push_back(row);
  }
  run.mean_sigma_inc_deg = finite(rad_to_deg(sum_inc_rad / double(inc_deg.size())));
  return run;
}

}  // namespace plumb
