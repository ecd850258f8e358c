#include <plumb/core/base_calibration.hpp>
#include <plumb/core/frame_block.hpp>

namespace plumb {

namespace {
struct ModelName {
  BaseModel model;
  std::string_view name;
};
constexpr std::array<ModelName, 5> model_names{{{BaseModel::linear, "linear"},
                                                {BaseModel::quadratic_g, "quadratic-g"},
                                                {BaseModel::quadratic, "quadratic"},
                                                {BaseModel::cubic, "cubic"},
                                                {BaseModel::quadratic_cubic, "quadratic-cubic"}}};
}  // namespace

std::string_view base_model_name(BaseModel model) {
  for (const auto& m : model_names)
    if (m.model == model) return m.name;
  return "linear";
}

std::optional<BaseModel> parse_base_model(std::string_view name) {
  for (const auto& m : model_names)
    if (m.name == name) return m.model;
  return std::nullopt;
}

bool base_model_has_quadratic(BaseModel model, bool magnetic) {
  return model == BaseModel::quadratic || model == BaseModel::quadratic_cubic ||
         (model == BaseModel::quadratic_g && !magnetic);
}

bool base_model_has_cubic(BaseModel model, bool /*magnetic*/) {
  return model == BaseModel::cubic || model == BaseModel::quadratic_cubic;
}

Vec3<double> TriadCalibration::apply(const Vec3<double>& v) const {
  const Triple in{v.x, v.y, v.z};
  Triple d{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double w = in[k] / scale;
    d[k] = in[k] + scale * w * w * (quadratic[k] + cubic[k] * w) - offset[k];
  }
  Triple out{};
  for (std::size_t r = 0; r < 3; ++r) out[r] = matrix[r][0] * d[0] + matrix[r][1] * d[1] + matrix[r][2] * d[2];
  return {out[0], out[1], out[2]};
}

void apply_base_block(const BaseCalibration& base, TriadBlock& block) {
  for (std::size_t i = 0; i < block.size(); ++i) {
    const auto g = base.accelerometer.apply({block.gx[i], block.gy[i], block.gz[i]});
    block.gx[i] = g.x;
    block.gy[i] = g.y;
    block.gz[i] = g.z;
    if (!block.has_magnetic()) continue;
    const auto b = base.magnetometer.apply({block.bx[i], block.by[i], block.bz[i]});
    block.bx[i] = b.x;
    block.by[i] = b.y;
    block.bz[i] = b.z;
  }
}

}  // namespace plumb
