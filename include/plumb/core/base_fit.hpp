// plumb/core/base_fit.hpp - the base calibration's fit from shots in many
// directions (docs/base.md): the accelerometer's and magnetometer's model of
// plumb/core/base_calibration.hpp, from readings whose true direction is not
// known, using only what the physics gives: one |G|, one |B|, one dip for
// every shot, and one tool-axis direction for the shots of a group (the same
// direction at several rolls about the tool axis).
//
// The fit is the maximum-likelihood problem for equal, independent noise on
// the calibrated unit vectors: it minimizes
//     sum_i |C_G(u_G(g_i) - b_G)/|G| - R_i^T e_g|^2 + |C_M(u_M(m_i) - b_M)/|B| - R_i^T e_m(dip)|^2
// over the calibration, the dip and every shot's attitude R_i (tool to
// north-east-down): e_g = (0, 0, 1), e_m = (cos dip, 0, sin dip), and for a
// group R_i = Q_k Rz(rho_i) (one direction Q_k, one roll per shot). Its
// value is PocketTopo's delta: 100 sqrt(that sum / shots). Levenberg-
// Marquardt with the shots' attitudes eliminated by their Schur complement
// (Eigen), started from a per-triad ellipsoid fit and the groups' roll axes.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/base_calibration.hpp>

namespace plumb {

/// One calibration shot: a raw frame in the tool frame (after the axis
/// mapping), any units.
struct BaseShot {
  Vec3<double> gravity;
  Vec3<double> magnetic;
  /// Shots with the same non-empty group share one tool-axis direction; an
  /// empty group is a free shot (its |G|, |B| and dip only).
  std::string group;
  std::string name;      ///< how messages name it (the shot column, else its line)
  std::size_t line = 0;  ///< its line in the input, 0 when none
};

struct BaseFitOptions {
  /// The model; nullopt: chosen by leave-one-group-out cross-validation
  /// among base_models (linear with fewer than two groups).
  std::optional<BaseModel> model;
  /// A shot is named bad when its residual exceeds this many times the rms
  /// residual of the other shots.
  double bad_shot_factor = 3.0;
  /// The input's name, for messages (DataError's file).
  std::string source;
};

/// The standard uncertainties of a triad's parameters (same layout).
struct TriadUncertainty {
  Matrix3 matrix{};
  Triple offset{};
  Triple quadratic{};
  Triple cubic{};
  double magnitude = 0.0;
};

/// How well one shot fits.
struct ShotResidual {
  std::string name;
  std::string group;
  std::size_t line = 0;
  double gravity_deg = 0.0;   ///< |calibrated unit g - fitted g| as an angle
  double magnetic_deg = 0.0;  ///< the same for the magnetometer
  double total_deg = 0.0;     ///< sqrt of the sum of both squares
  bool bad = false;           ///< an outlier (BaseFitOptions::bad_shot_factor)
};

/// How well one group fits.
struct GroupQuality {
  std::string group;
  std::size_t shots = 0;
  double rms_deg = 0.0;        ///< rms of its shots' total_deg
  double roll_span_deg = 0.0;  ///< the largest gap-free arc its rolls cover (0-360)
  /// Leave-one-group-out: the rms angle between each of its shots' tool-axis
  /// direction and their mean, with the calibration fitted without it.
  std::optional<double> held_out_direction_deg;
};

/// A model's cross-validated score.
struct ModelScore {
  BaseModel model = BaseModel::linear;
  double delta = 0.0;                            ///< in-sample
  std::optional<double> held_out_direction_deg;  ///< leave-one-group-out, rms over groups' shots
};

struct BaseFitResult {
  BaseCalibration calibration;
  TriadUncertainty accelerometer_sd;
  TriadUncertainty magnetometer_sd;
  double dip_sd_rad = 0.0;
  /// PocketTopo's delta (100 x rms unit-vector residual, both triads).
  double delta = 0.0;
  /// Leave-one-group-out direction error of the chosen model (nullopt with
  /// fewer than two groups): the honest figure.
  std::optional<double> held_out_direction_deg;
  std::vector<ShotResidual> shots;
  std::vector<GroupQuality> groups;
  std::vector<ModelScore> models;     ///< the scores the model was chosen by (empty when given)
  bool model_chosen = false;          ///< true when cross-validation chose it
  std::vector<std::string> warnings;  ///< what the data cannot determine, said plainly
  int iterations = 0;
  std::size_t parameters = 0;  ///< calibration parameters fitted (with the dip)
};

/// Fits the base calibration. DataError (options.source, the shot's line when
/// one shot is to blame) when nothing can be determined: fewer than 12 shots,
/// a reading not finite or zero, no group of at least two shots whose rolls
/// turn, readings in one plane, shots that fit no calibration (a reversed
/// axis is named).
BaseFitResult fit_base(const std::vector<BaseShot>& shots, const BaseFitOptions& options);

/// The tool axis (z) of a calibrated frame in north-east-down coordinates
/// (magnetic north), unit; nullopt when g or m is zero or they are parallel.
std::optional<Vec3<double>> tool_axis_ned(const Vec3<double>& g_cal, const Vec3<double>& m_cal);

}  // namespace plumb
