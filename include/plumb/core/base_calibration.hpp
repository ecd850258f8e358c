// plumb/core/base_calibration.hpp - the base calibration of the two triads: the
// model that turns a raw accelerometer or magnetometer reading into a
// calibrated one (docs/base.md). Its fit from shots in many directions is
// plumb/core/base_fit.hpp; its file, plumb/io/base_file.hpp.
//
// Per triad, in the tool frame (after --axes):
//     u     = v + q o v o v / s + c o v o v o v / s^2      (o: per axis; s: the triad's scale)
//     v_cal = C (u - b)
// C a 3x3 matrix, b an offset (12 parameters per triad), q and c the optional
// per-axis quadratic and cubic terms of the model's kind (zero for linear).
// C is scaled so that det C = 1: v_cal keeps the input unit, and |v_cal| is
// the triad's field magnitude (|G| or |B|, fitted). The roll zero about the
// tool axis, which no shot can observe, is fixed by the convention that the
// accelerometer's C has a symmetric x-y block (C_xy = C_yx).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/angles.hpp>

namespace plumb {

/// Which non-linear terms a triad's model has.
enum class BaseModel {
  linear,           ///< C and b only (12 + 12 parameters)
  quadratic_g,      ///< + a per-axis quadratic term of the accelerometer (3): Heeb's non-linear term
  quadratic,        ///< + a per-axis quadratic term of both triads (6)
  cubic,            ///< + a per-axis cubic term of both triads (6)
  quadratic_cubic,  ///< + both, for both triads (12): a strong quadratic sensor nonlinearity, whose inverse has a cubic
                    ///< term
};

/// "linear", "quadratic-g", "quadratic", "cubic", "quadratic-cubic".
std::string_view base_model_name(BaseModel model);
/// The inverse of base_model_name; nullopt for any other text.
std::optional<BaseModel> parse_base_model(std::string_view name);
/// Every model, simplest first (the order cross-validation tries them in).
inline constexpr std::array<BaseModel, 5> base_models{BaseModel::linear, BaseModel::quadratic_g, BaseModel::quadratic,
                                                      BaseModel::cubic, BaseModel::quadratic_cubic};
/// Whether the model has a quadratic (or cubic) term for the accelerometer
/// (magnetic false) or the magnetometer (true).
bool base_model_has_quadratic(BaseModel model, bool magnetic);
bool base_model_has_cubic(BaseModel model, bool magnetic);

/// Three numbers per axis x, y, z; a 3 x 3 matrix by rows.
using Triple = std::array<double, 3>;
using Matrix3 = std::array<Triple, 3>;
inline constexpr Matrix3 identity_matrix3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

/// One triad's calibration.
struct TriadCalibration {
  Matrix3 matrix = identity_matrix3;  ///< C, det C = 1
  Triple offset{};                    ///< b, input units
  Triple quadratic{};                 ///< q, dimensionless
  Triple cubic{};                     ///< c, dimensionless
  double scale = 1.0;                 ///< s: the raw readings' typical magnitude, input units
  double magnitude = 1.0;             ///< the fitted |G| or |B| (input units): |v_cal| of a perfect shot

  /// v_cal = C (u(v) - b).
  Vec3<double> apply(const Vec3<double>& v) const;
  bool operator==(const TriadCalibration&) const = default;
};

/// The base calibration of a tool: both triads, the field they were fitted
/// in, and what the fit measured.
struct BaseCalibration {
  BaseModel model = BaseModel::linear;
  TriadCalibration accelerometer;
  TriadCalibration magnetometer;
  double dip_rad = 0.0;  ///< the magnetic dip of the calibration site (positive down)

  /// The calibrated readings of one raw frame (either may be absent).
  Vec3<double> apply_gravity(const Vec3<double>& g) const { return accelerometer.apply(g); }
  Vec3<double> apply_magnetic(const Vec3<double>& b) const { return magnetometer.apply(b); }
  bool operator==(const BaseCalibration&) const = default;
};

struct TriadBlock;  // plumb/core/frame_block.hpp

/// Calibrates a block of raw frames in place: each accelerometer reading by
/// the accelerometer's model, each magnetometer reading (when the block has
/// them) by the magnetometer's.
void apply_base_block(const BaseCalibration& base, TriadBlock& block);

}  // namespace plumb
