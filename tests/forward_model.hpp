// tests/forward_model.hpp - independent truth for the angle kernel: a tool
// oriented by rotation matrices (Eigen), reading gravity and the geomagnetic
// field in its own frame. Nothing here uses the kernel's formulas.
//
// Earth frame NED (x north, y east, z down). The tool's body-to-earth rotation
// is R = Rz(azimuth) * Ry(inclination) * Rz(roll): the tool axis (body z) then
// points down-hole at the given inclination and azimuth, and `roll` turns the
// tool about its own axis. A reading is the earth vector in body axes, R^T v.
// With this R the paper's toolface eq. (1) equals roll - 90 deg (worked out by
// hand in docs/conventions.md), so the forward model is set by the toolface.
// The simulator (src/sim/simulate.cpp) builds its truth with the same rotation;
// tests/test_simulate.cpp holds it to a tool frame built from the angles'
// definitions instead, without any rotation.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace plumb::test {

inline double rad(double deg) { return deg * std::numbers::pi / 180.0; }

struct Orientation {
  double inc_deg, tf_deg, azi_deg;
};

inline Eigen::Matrix3d body_to_earth(const Orientation& o) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const double roll = rad(o.tf_deg + 90.0);
  return (AngleAxisd(rad(o.azi_deg), Vector3d::UnitZ()) * AngleAxisd(rad(o.inc_deg), Vector3d::UnitY()) *
          AngleAxisd(roll, Vector3d::UnitZ()))
      .toRotationMatrix();
}

/// Accelerometer reading (positive along gravity) of magnitude g_total.
inline Eigen::Vector3d gravity_reading(const Orientation& o, double g_total = 1.0) {
  return body_to_earth(o).transpose() * Eigen::Vector3d(0, 0, g_total);
}

/// Magnetometer reading of a field of magnitude b_total and dip (deg, down).
inline Eigen::Vector3d magnetic_reading(const Orientation& o, double dip_deg, double b_total = 1.0) {
  const Eigen::Vector3d b_ned(b_total * std::cos(rad(dip_deg)), 0.0, b_total * std::sin(rad(dip_deg)));
  return body_to_earth(o).transpose() * b_ned;
}

}  // namespace plumb::test
