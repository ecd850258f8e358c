#include "io/base_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace plumb::detail {

namespace {

/// The largest non-linear term a file may hold (a fifth of the reading at
/// full scale would already be a broken sensor), the largest offset and the
/// magnitude's range, in units of the triad's scale, and the largest matrix
/// entry: beyond them no reading calibrated by the file would be a reading.
constexpr double max_nonlinear = 0.2;
constexpr double max_offset_scales = 10.0;
constexpr double max_matrix_entry = 10.0;

double determinant(const Matrix3& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

double max_abs(const Triple& v) { return std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])}); }

Matrix3 mat_from(const JsonField& f) {
  f.array_size(3, 3);
  Matrix3 m{};
  for (std::size_t r = 0; r < 3; ++r) m[r] = f[r].triple();
  return m;
}

TriadCalibration triad_from(const JsonField& f, BaseModel model, bool magnetic) {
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
  if (!(t.scale > 0.0) || !(t.scale < 1e300)) f["scale"].fail("must be positive and finite");
  if (!(t.magnitude > 0.1 * t.scale && t.magnitude < 10.0 * t.scale))
    f["magnitude"].fail(fmt::format("{} is not within a factor 10 of the scale {}", t.magnitude, t.scale));
  for (const auto& row : t.matrix)
    if (!(max_abs(row) <= max_matrix_entry)) f["matrix"].fail(fmt::format("an entry beyond {}", max_matrix_entry));
  if (!(max_abs(t.offset) <= max_offset_scales * t.scale))
    f["offset"].fail(fmt::format("an offset beyond {} times the scale {}", max_offset_scales, t.scale));
  if (!base_model_has_quadratic(model, magnetic) && max_abs(t.quadratic) != 0.0)
    f["quadratic"].fail(fmt::format("the {} model has no quadratic term here", base_model_name(model)));
  if (!base_model_has_cubic(model, magnetic) && max_abs(t.cubic) != 0.0)
    f["cubic"].fail(fmt::format("the {} model has no cubic term here", base_model_name(model)));
  if (!(max_abs(t.quadratic) <= max_nonlinear)) f["quadratic"].fail(fmt::format("a term beyond {}", max_nonlinear));
  if (!(max_abs(t.cubic) <= max_nonlinear)) f["cubic"].fail(fmt::format("a term beyond {}", max_nonlinear));
  return t;
}

}  // namespace

BaseCalibration base_calibration_from_json(const JsonField& f) {
  const auto model_text = f["model"].text();
  const auto model = parse_base_model(model_text);
  if (!model)
    f["model"].fail(
        fmt::format("'{}' is not a base model (linear, quadratic-g, quadratic, cubic, quadratic-cubic)", model_text));
  BaseCalibration c;
  c.model = *model;
  c.accelerometer = triad_from(f["accelerometer"], *model, false);
  c.magnetometer = triad_from(f["magnetometer"], *model, true);
  c.dip_rad = f["dip_deg"].number_in(-90, 90, "a magnetic dip") / base_rad_to_deg;
  return c;
}

}  // namespace plumb::detail
