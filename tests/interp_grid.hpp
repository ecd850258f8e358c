// Test fixture for the table interpolators: node grids shaped like a
// calibration stand's (rows at about the paper's 0.25..16 deg, 12 roll positions, the
// computed toolface shifted most at the lowest row; docs/method.md, "The
// table") with values from a closed form.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include <plumb/core/node_grid.hpp>
#include <plumb/core/paper.hpp>

namespace plumb::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kDeg = std::numbers::pi / 180.0;

struct StandShape {
  std::vector<double> inc_deg = std::vector<double>(paper::stand_incs_deg.begin(), paper::stand_incs_deg.end());
  std::size_t positions = paper::stand_rolls;  // roll positions, every 360 / positions deg
  double roll_offset_deg = 3.0;                // position 0 sits here (near the seam on purpose)
  double inc_jitter = 0.03;                    // relative spread of theta within a row (0: constant)
  double shift_deg_at_lowest = 8.0;            // toolface shift of the lowest row, ~ 1 / sin(theta) above it
  double phi_jitter_deg = 1.0;                 // random extra toolface scatter
  unsigned seed = 5;
};

/// Nodes at the shape's computed (theta, phi), value f(theta_rad, phi_rad) with
/// phi_rad the node's toolface reduced to [0, 2 pi).
inline NodeGrid make_grid(const StandShape& s, const std::function<double(double, double)>& f) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::vector<GridNode>> rows;
  const double sin_lowest = std::sin(s.inc_deg.front() * kDeg);
  for (double inc : s.inc_deg) {
    std::vector<GridNode> row;
    const double shift = s.shift_deg_at_lowest * sin_lowest / std::sin(inc * kDeg);
    for (std::size_t j = 0; j < s.positions; ++j) {
      const double roll_deg = s.roll_offset_deg + 360.0 * static_cast<double>(j) / static_cast<double>(s.positions);
      double phi_deg = roll_deg + shift * std::cos((roll_deg + 40.0) * kDeg) + s.phi_jitter_deg * unit(rng);
      phi_deg = std::fmod(phi_deg + 720.0, 360.0);
      const double theta = inc * kDeg * (1.0 + s.inc_jitter * unit(rng));
      const double phi = phi_deg * kDeg;
      row.push_back({theta, phi, f(theta, phi)});
    }
    rows.push_back(std::move(row));
  }
  return NodeGrid(std::move(rows));
}

/// Smallest and largest theta of a row.
inline std::pair<double, double> row_theta_range(const NodeGrid& g, std::size_t i) {
  double lo = 10.0, hi = 0.0;
  for (const GridNode& n : g.row(i)) {
    lo = std::min(lo, n.theta_rad);
    hi = std::max(hi, n.theta_rad);
  }
  return {lo, hi};
}

/// Queries with theta between the lowest row's largest and the top row's
/// smallest theta are inside the table whatever their phi.
struct InsideSampler {
  double lo, hi;
  explicit InsideSampler(const NodeGrid& g)
      : lo(row_theta_range(g, 0).second), hi(row_theta_range(g, g.row_count() - 1).first) {}
  double theta(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> uu(std::log(lo), std::log(hi));
    return std::exp(uu(rng));
  }
};

/// Smooth data varying in both theta and phi, of the size of a table's dphi.
inline double wiggly(double theta, double phi) {
  return 2.0 * std::cos(phi - 0.3) / (1.0 + 50.0 * theta) + 0.5 * std::sin(2.0 * phi);
}

/// Data linear in u = ln(theta).
inline double linear_in_u(double theta, double /*phi*/) { return 0.7 - 1.3 * std::log(theta); }

}  // namespace plumb::test
