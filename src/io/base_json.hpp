// Internal: a base calibration as JSON, the one form BASE.json
// (io/base_file.cpp) and the calibration table that records one
// (io/table_file.cpp) both write and read: {"model", "accelerometer",
// "magnetometer", "dip_deg"}, each triad {"matrix", "offset", "quadratic",
// "cubic", "scale", "magnitude"} (docs/formats.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include <plumb/core/base_calibration.hpp>

#include "io/json_reader.hpp"

namespace plumb::detail {

inline constexpr double base_rad_to_deg = 57.295779513082320876798154814105;

template <class Json>
Json triple_json(const Triple& v) {
  return Json::array({v[0], v[1], v[2]});
}

template <class Json>
Json matrix_json(const Matrix3& m) {
  Json j = Json::array();
  for (const auto& row : m) j.push_back(triple_json<Json>(row));
  return j;
}

template <class Json>
Json triad_calibration_json(const TriadCalibration& t) {
  Json j;
  j["matrix"] = matrix_json<Json>(t.matrix);
  j["offset"] = triple_json<Json>(t.offset);
  j["quadratic"] = triple_json<Json>(t.quadratic);
  j["cubic"] = triple_json<Json>(t.cubic);
  j["scale"] = t.scale;
  j["magnitude"] = t.magnitude;
  return j;
}

/// The calibration's members, added to `j` (an object).
template <class Json>
void add_base_calibration_json(Json& j, const BaseCalibration& c) {
  j["model"] = std::string(base_model_name(c.model));
  j["accelerometer"] = triad_calibration_json<Json>(c.accelerometer);
  j["magnetometer"] = triad_calibration_json<Json>(c.magnetometer);
  j["dip_deg"] = c.dip_rad * base_rad_to_deg;
}

/// Reads what add_base_calibration_json wrote (other members of `f` are not
/// looked at): every key required, numbers finite, det(matrix) = 1 (to
/// 1e-9), scale and magnitude > 0, the non-linear terms zero where the model
/// has none and at most 0.2 in size, every matrix entry at most 10, the offset at
/// most 10 scales, the magnitude within a factor 10 of the scale, the dip in
/// [-90, 90].
BaseCalibration base_calibration_from_json(const JsonField& f);

}  // namespace plumb::detail
