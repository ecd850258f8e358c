// A run of the noise model and its JSON document; see plumb/model_run.hpp.
#include "plumb/model_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>

#include "json_reader.hpp"
#include "plumb/csv.hpp"
#include "plumb/error.hpp"
#include "plumb/input_file.hpp"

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

// ------------------------------------------------------------------ JSON

namespace {
using nlohmann::ordered_json;

ordered_json value(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }
ordered_json triple(const Vec3<double>& v) { return {v.x, v.y, v.z}; }
Vec3<double> vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
}  // namespace

std::string model_run_to_json(const ModelRun& run) {
  const auto columns = model_columns(run.method);
  ordered_json rows = ordered_json::array();
  for (const ModelRunRow& row : run.rows) {
    ordered_json r;
    r["inc_deg"] = row.inc_deg;
    for (const ModelColumn& c : columns) r[c.name] = value(row.*c.value);
    rows.push_back(r);
  }
  const ModelOptions& m = run.options;
  ordered_json j;
  j["rows"] = rows;
  j["mean_sigma_inc_deg"] = value(run.mean_sigma_inc_deg);
  j["method"] = model_method_name(run.method);
  j["samples"] = m.samples;
  j["seed"] = m.seed;
  j["tf_step_deg"] = m.tf_step_deg;
  j["sigma"] = triple(m.sigma);
  j["mu"] = triple(m.mu);
  j["azi_deg"] = m.azi_deg;
  j["dip_deg"] = m.dip_deg;
  if (m.mag_sigma) j["mag_sigma"] = triple(*m.mag_sigma);
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

ModelRun model_run_from_json(const std::string& text, const std::string& file) {
  const nlohmann::json doc = detail::parse_json(text, file);
  const detail::JsonField root(doc, file);
  if (!doc.is_object()) root.fail("not a plumb model document: the document is not a JSON object");
  ModelRun run;
  const auto method = root["method"];
  const std::string name = method.text();
  try {
    run.method = parse_model_method(name);
  } catch (const ParameterError&) {
    method.fail(fmt::format("expected \"mc\", \"analytic\" or \"both\", got \"{}\"", name));
  }
  const auto columns = model_columns(run.method);
  // Every column is a spread, >= 0. The RMS of a wrapped toolface (or
  // azimuth) deviation is at most 180 deg, and so is the sd of an
  // inclination; the circular sd sqrt(-2 ln R) and first order (the
  // analytic method's azimuth) grow without bound towards inclination 0.
  const auto upper_deg = [&](std::string_view key) {
    const bool wrapped = key == "sigma_tf_deg" || key == "sigma_tf_analytic_deg" || key == "sigma_inc_deg" ||
                         key == "sigma_inc_first_order_deg" ||
                         (key == "sigma_azi_deg" && run.method != ModelMethod::analytic);
    return wrapped ? 180.0 : std::numeric_limits<double>::infinity();
  };
  const auto rows = root["rows"];
  const std::size_t n = rows.array_size(1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = rows[i];
    ModelRunRow row;
    row.inc_deg = r["inc_deg"].number_in(0, 180, "an inclination in degrees");
    for (const ModelColumn& c : columns)
      row.*c.value = r[c.name].number_in_or_null(0, upper_deg(c.name), "a spread of angles in degrees");
    run.rows.push_back(row);
  }
  run.mean_sigma_inc_deg = root["mean_sigma_inc_deg"].number_in_or_null(0, 180, "a spread of angles in degrees");
  ModelOptions& m = run.options;
  m.samples = root["samples"].count();
  m.seed = root["seed"].count();
  m.tf_step_deg = root["tf_step_deg"].number();
  m.sigma = vec3(root["sigma"].triple());
  m.mu = vec3(root["mu"].triple());
  m.azi_deg = root["azi_deg"].number();
  m.dip_deg = root["dip_deg"].number();
  if (const auto mag = root.find("mag_sigma")) m.mag_sigma = vec3(mag->triple());
  try {
    validate(m);  // the ranges `plumb model` holds its options to; each names its key
  } catch (const ParameterError& e) {
    root[e.parameter().c_str()].fail(e.what());
  }
  return run;
}

ModelRun read_model_file(const std::string& path) { return model_run_from_json(read_whole(path), path); }

}  // namespace plumb
