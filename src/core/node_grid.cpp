#include "plumb/core/node_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <plumb/core/angles.hpp>
#include <plumb/core/error.hpp>

namespace plumb {

namespace {
[[noreturn]] void fail(const std::string& message) { throw DataError("", 0, message); }
}  // namespace

ToolfaceGap largest_toolface_gap(std::span<const double> phi_rad) {
  std::vector<std::pair<double, std::size_t>> phis;
  phis.reserve(phi_rad.size());
  for (std::size_t j = 0; j < phi_rad.size(); ++j) phis.emplace_back(wrap_2pi(phi_rad[j]), j);
  std::sort(phis.begin(), phis.end());
  // The wrap: from the largest phi round to the smallest.
  ToolfaceGap g{phis.front().first + 2 * std::numbers::pi - phis.back().first, phis.back().second, phis.front().second};
  for (std::size_t k = 0; k + 1 < phis.size(); ++k)
    if (phis[k + 1].first - phis[k].first > g.gap_rad)
      g = {phis[k + 1].first - phis[k].first, phis[k].second, phis[k + 1].second};
  return g;
}

NodeGrid::NodeGrid(std::vector<std::vector<GridNode>> rows) {
  constexpr double kPi = std::numbers::pi;
  if (rows.size() < 2) fail(fmt::format("node grid: {} row(s); at least 2 are needed", rows.size()));
  const std::size_t cols = rows.front().size();
  if (cols < 3) fail(fmt::format("node grid: row 0 has {} node(s); at least 3 are needed", cols));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != cols)
      fail(fmt::format("node grid: row {} has {} nodes, row 0 has {}; every row needs the same positions", i,
                       rows[i].size(), cols));
    for (std::size_t j = 0; j < cols; ++j) {
      const GridNode& n = rows[i][j];
      if (!(std::isfinite(n.theta_rad) && n.theta_rad > 0.0 && n.theta_rad < kPi / 2))
        fail(fmt::format("node grid: row {} node {}: theta_rad = {} is not in (0, pi/2)", i, j, n.theta_rad));
      if (!std::isfinite(n.phi_rad))
        fail(fmt::format("node grid: row {} node {}: phi_rad = {} is not finite", i, j, n.phi_rad));
      if (!std::isfinite(n.value))
        fail(fmt::format("node grid: row {} node {}: value = {} is not finite", i, j, n.value));
    }
    // phi distinct modulo 2 pi: sort the reduced values and compare neighbours.
    std::vector<std::pair<double, std::size_t>> phis;
    phis.reserve(cols);
    for (std::size_t j = 0; j < cols; ++j) phis.emplace_back(wrap_2pi(rows[i][j].phi_rad), j);
    std::sort(phis.begin(), phis.end());
    for (std::size_t k = 0; k + 1 < cols; ++k)
      if (!(phis[k + 1].first > phis[k].first))
        fail(fmt::format("node grid: row {}: nodes {} and {} have the same toolface {} deg (mod 360)", i,
                         phis[k].second, phis[k + 1].second, rad_to_deg(phis[k].first)));
    if (!(phis.front().first + 2 * kPi > phis.back().first))
      fail(fmt::format("node grid: row {}: nodes {} and {} have the same toolface mod 360", i, phis.front().second,
                       phis.back().second));
    std::vector<double> row_phi;
    for (const GridNode& n : rows[i]) row_phi.push_back(n.phi_rad);
    if (const ToolfaceGap g = largest_toolface_gap(row_phi); g.gap_rad > max_toolface_gap_rad)
      fail(
          fmt::format("node grid: row {}: no node between node {} ({:.2f} deg) and node {} ({:.2f} deg), a toolface "
                      "gap of {:.2f} deg; a row's nodes must spread round the circle (no gap above 180 deg)",
                      i, g.from, rad_to_deg(wrap_2pi(rows[i][g.from].phi_rad)), g.to,
                      rad_to_deg(wrap_2pi(rows[i][g.to].phi_rad)), rad_to_deg(g.gap_rad)));
  }
  // Rows ordered by inclination, ranges disjoint.
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    auto by_theta = [](const GridNode& a, const GridNode& b) { return a.theta_rad < b.theta_rad; };
    const auto lo = std::minmax_element(rows[i].begin(), rows[i].end(), by_theta);
    const auto hi = std::minmax_element(rows[i + 1].begin(), rows[i + 1].end(), by_theta);
    if (!(lo.second->theta_rad < hi.first->theta_rad))
      fail(
          fmt::format("node grid: rows {} and {} are not ordered by inclination with disjoint ranges: row {} spans "
                      "{}..{} deg, row {} spans {}..{} deg",
                      i, i + 1, i, rad_to_deg(lo.first->theta_rad), rad_to_deg(lo.second->theta_rad), i + 1,
                      rad_to_deg(hi.first->theta_rad), rad_to_deg(hi.second->theta_rad)));
  }
  rows_ = rows.size();
  cols_ = cols;
  nodes_.reserve(rows_ * cols_);
  for (auto& r : rows) nodes_.insert(nodes_.end(), r.begin(), r.end());
}

std::span<const GridNode> NodeGrid::row(std::size_t i) const {
  if (i >= rows_) throw std::out_of_range(fmt::format("NodeGrid::row({}): only {} rows", i, rows_));
  return std::span<const GridNode>(nodes_).subspan(i * cols_, cols_);
}

}  // namespace plumb
