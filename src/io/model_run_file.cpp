// The model run's JSON document; see plumb/io/model_run_file.hpp.
#include "plumb/io/model_run_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>

#include "io/input_file.hpp"
#include "io/json_reader.hpp"

namespace plumb {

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

ModelRun read_model_file(const std::string& path) {
  return naming_input_on_bad_alloc(path, [&] { return model_run_from_json(read_whole(path), path); });
}

}  // namespace plumb
