#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/io/base_file.hpp>

#include "io/base_json.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace plumb {

namespace {

using ordered_json = nlohmann::ordered_json;
constexpr const char* kSchema = "plumb.base";
constexpr int kVersion = 1;

ordered_json optional_json(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

/// A triad's calibration with the standard uncertainty of each parameter.
ordered_json triad_json(const TriadCalibration& t, const TriadUncertainty& sd) {
  ordered_json j = detail::triad_calibration_json<ordered_json>(t);
  j["matrix_sd"] = detail::matrix_json<ordered_json>(sd.matrix);
  j["offset_sd"] = detail::triple_json<ordered_json>(sd.offset);
  j["quadratic_sd"] = detail::triple_json<ordered_json>(sd.quadratic);
  j["cubic_sd"] = detail::triple_json<ordered_json>(sd.cubic);
  j["magnitude_sd"] = sd.magnitude;
  return j;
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
  j["dip_deg"] = cal.dip_rad * detail::base_rad_to_deg;
  j["dip_sd_deg"] = fit.dip_sd_rad * detail::base_rad_to_deg;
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
  b.calibration = detail::base_calibration_from_json(root);
  return b;
}

BaseFile read_base_file(const std::string& path) {
  const std::string text = read_whole(path);
  return base_from_json(text, path);
}

}  // namespace plumb
