#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/io/base_file.hpp>

#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace plumb {

namespace {

using ordered_json = nlohmann::ordered_json;
constexpr const char* kSchema = "plumb.base";
constexpr int kVersion = 1;
constexpr double rad_to_deg_v = 180.0 / 3.14159265358979323846;
/// The largest non-linear term a file may hold (a tenth of the reading at
/// full scale would already be a broken sensor).
constexpr double max_nonlinear = 0.5;

ordered_json vec_json(const Triple& v) { return ordered_json::array({v[0], v[1], v[2]}); }
ordered_json mat_json(const Matrix3& m) {
  ordered_json j = ordered_json::array();
  for (const auto& row : m) j.push_back(vec_json(row));
  return j;
}

double determinant(const Matrix3& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

double max_abs(const Triple& v) { return std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])}); }

ordered_json triad_json(const TriadCalibration& t, const TriadUncertainty& sd) {
  ordered_json j;
  j["matrix"] = mat_json(t.matrix);
  j["matrix_sd"] = mat_json(sd.matrix);
  j["offset"] = vec_json(t.offset);
  j["offset_sd"] = vec_json(sd.offset);
  j["quadratic"] = vec_json(t.quadratic);
  j["quadratic_sd"] = vec_json(sd.quadratic);
  j["cubic"] = vec_json(t.cubic);
  j["cubic_sd"] = vec_json(sd.cubic);
  j["scale"] = t.scale;
  j["magnitude"] = t.magnitude;
  j["magnitude_sd"] = sd.magnitude;
  return j;
}

ordered_json optional_json(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

Matrix3 mat_from(const detail::JsonField& f) {
  f.array_size(3, 3);
  Matrix3 m{};
  for (std::size_t r = 0; r < 3; ++r) m[r] = f[r].triple();
  return m;
}

TriadCalibration triad_from(const detail::JsonField& f, BaseModel model, bool magnetic) {
  TriadCalibration t;
  t.matrix = mat_from(f["matrix"]);
  const double det = determinant(t.matrix);
  if (!(std::abs(det - 1.0) <= 1e-9))
    f["matrix"].fail(fmt::format("its determinant is {:.12g}: a base calibration's matrix has determinant 1", det));
  t.offset = f["offset"].triple();
  t.quadratic = f["quadratic"].triple();
  t.cubic = f["cubic"].triple();
  t.scale = f["scale"].number();
  t.magnitude = f["magnitude"].number();
  if (!(t.scale > 0.0)) f["scale"].fail("must be positive");
  if (!(t.magnitude > 0.0)) f["magnitude"].fail("must be positive");
  if (!base_model_has_quadratic(model, magnetic) && max_abs(t.quadratic) != 0.0)
    f["quadratic"].fail(fmt::format("the {} model has no quadratic term here", base_model_name(model)));
  if (!base_model_has_cubic(model, magnetic) && max_abs(t.cubic) != 0.0)
    f["cubic"].fail(fmt::format("the {} model has no cubic term here", base_model_name(model)));
  if (!(max_abs(t.quadratic) <= max_nonlinear)) f["quadratic"].fail(fmt::format("a term beyond {}", max_nonlinear));
  if (!(max_abs(t.cubic) <= max_nonlinear)) f["cubic"].fail(fmt::format("a term beyond {}", max_nonlinear));
  return t;
}

}  // namespace

void write_base_json(std::ostream& out, const BaseFitResult& fit, const BaseFileInfo& info) {
  const auto& cal = fit.calibration;
  ordered_json j;
  j["schema"] = kSchema;
  j["version"] = kVersion;
  j["source"] = info.source;
  j["source_sha256"] = info.source_sha256;
  j["axes"] = info.axes;
  j["model"] = std::string(base_model_name(cal.model));
  j["model_chosen_by"] = fit.model_chosen ? "leave-one-group-out cross-validation" : "given or default";
  j["roll_zero"] = "the accelerometer matrix's x-y block is symmetric";
  j["accelerometer"] = triad_json(cal.accelerometer, fit.accelerometer_sd);
  j["magnetometer"] = triad_json(cal.magnetometer, fit.magnetometer_sd);
  j["dip_deg"] = cal.dip_rad * rad_to_deg_v;
  j["dip_sd_deg"] = fit.dip_sd_rad * rad_to_deg_v;
  ordered_json q;
  q["delta"] = fit.delta;
  q["held_out_direction_deg"] = optional_json(fit.held_out_direction_deg);
  q["iterations"] = fit.iterations;
  q["parameters"] = fit.parameters;
  q["shots"] = ordered_json::array();
  for (const auto& s : fit.shots)
    q["shots"].push_back({{"shot", s.name},
                          {"group", s.group},
                          {"line", s.line},
                          {"gravity_deg", s.gravity_deg},
                          {"magnetic_deg", s.magnetic_deg},
                          {"total_deg", s.total_deg},
                          {"bad", s.bad}});
  q["groups"] = ordered_json::array();
  for (const auto& g : fit.groups)
    q["groups"].push_back({{"group", g.group},
                           {"shots", g.shots},
                           {"rms_deg", g.rms_deg},
                           {"roll_span_deg", g.roll_span_deg},
                           {"held_out_direction_deg", optional_json(g.held_out_direction_deg)}});
  q["models"] = ordered_json::array();
  for (const auto& m : fit.models)
    q["models"].push_back({{"model", std::string(base_model_name(m.model))},
                           {"delta", m.delta},
                           {"held_out_direction_deg", optional_json(m.held_out_direction_deg)}});
  q["bad_shots"] = ordered_json::array();
  for (const auto& s : fit.shots)
    if (s.bad) q["bad_shots"].push_back(s.name);
  q["dropped"] = info.dropped;
  q["warnings"] = fit.warnings;
  j["quality"] = q;
  out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

void write_base_file(const std::string& path, const BaseFitResult& fit, const BaseFileInfo& info,
                     OutputScope& outputs) {
  std::ostringstream text;
  write_base_json(text, fit, info);
  AtomicOutput out(path, outputs);
  out.stream() << text.str();
  out.commit();
}

BaseFile base_from_json(const std::string& text, const std::string& file) {
  const auto doc = detail::parse_json(text, file);
  const detail::JsonField root(doc, file);
  if (root["schema"].text() != kSchema) root["schema"].fail(fmt::format("not '{}': this is not a BASE.json", kSchema));
  if (root["version"].integer() != kVersion)
    root["version"].fail(
        fmt::format("version {} is not one this plumb reads ({})", root["version"].integer(), kVersion));
  BaseFile b;
  b.file = file;
  b.sha256 = sha256_hex(text);
  b.info.source = root["source"].text();
  b.info.source_sha256 = root["source_sha256"].text();
  b.info.axes = root["axes"].text();
  const auto model_text = root["model"].text();
  const auto model = parse_base_model(model_text);
  if (!model)
    root["model"].fail(fmt::format("'{}' is not a base model (linear, quadratic-g, quadratic, cubic)", model_text));
  b.calibration.model = *model;
  b.calibration.accelerometer = triad_from(root["accelerometer"], *model, false);
  b.calibration.magnetometer = triad_from(root["magnetometer"], *model, true);
  b.calibration.dip_rad = root["dip_deg"].number_in(-90, 90, "a magnetic dip") / rad_to_deg_v;
  return b;
}

BaseFile read_base_file(const std::string& path) {
  const std::string text = read_whole(path);
  return base_from_json(text, path);
}

}  // namespace plumb
