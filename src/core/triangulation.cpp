// Triangulation of a NodeGrid in (phi, u = ln theta); see
// core/triangulation.hpp. Departure from the paper: the paper's "plane
// through the three nearest nodes" is replaced by the plane of the enclosing
// triangle of a fixed triangulation (continuous; the nearest-three rule is not).
#include "core/triangulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <numbers>

#include <plumb/core/error.hpp>

namespace plumb {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Twice the signed area of (a, b, c) in the (phi, u) plane; > 0 counter-clockwise.
template <class P>
double orient(const P& a, const P& b, double c_phi, double c_u) noexcept {
  return (b.phi - a.phi) * (c_u - a.u) - (b.u - a.u) * (c_phi - a.phi);
}

}  // namespace

Triangulation::Triangulation(const NodeGrid& grid, TriangulationOptions options)
    : rows_(grid, options.below), rung_count_(2 * grid.column_count() + 1) {
  const std::size_t n_rows = rows_.row_count();
  const std::size_t n_cols = rows_.column_count();

  // Node idx of row i in the unrolled plane: idx may be < 0 or >= J; the
  // node is (idx mod J) with phi shifted by 2 pi floor(idx / J).
  const std::ptrdiff_t jj = static_cast<std::ptrdiff_t>(n_cols);
  auto base_of = [&](std::ptrdiff_t idx) { return static_cast<std::size_t>(((idx % jj) + jj) % jj); };
  auto vertex = [&](std::size_t i, std::ptrdiff_t idx) {
    const std::size_t b = base_of(idx);
    const double wraps = static_cast<double>((idx - static_cast<std::ptrdiff_t>(b)) / jj);
    return Vertex{rows_.phi(i)[b] + wraps * kTwoPi, rows_.u(i)[b], rows_.v(i)[b]};
  };

  lower_.reserve((n_rows - 1) * rung_count_);
  upper_.reserve((n_rows - 1) * rung_count_);
  for (std::size_t s = 0; s + 1 < n_rows; ++s) {
    const std::size_t a_row = s;
    const std::size_t b_row = s + 1;
    // First rung: lower node 0 and the last upper node with a smaller phi
    // (index -1, i.e. the last node shifted by -2 pi, if there is none).
    const double phi_a0 = rows_.phi(a_row)[0];
    std::ptrdiff_t m0 = -1;
    for (std::ptrdiff_t m = 0; m < jj; ++m)
      if (rows_.phi(b_row)[static_cast<std::size_t>(m)] < phi_a0) m0 = m;
    std::ptrdiff_t ka = 0;
    std::ptrdiff_t mb = m0;
    lower_.push_back(vertex(a_row, ka));
    upper_.push_back(vertex(b_row, mb));
    while (ka < jj || mb < m0 + jj) {
      bool advance_lower;
      if (ka == jj)
        advance_lower = false;
      else if (mb == m0 + jj)
        advance_lower = true;
      else
        advance_lower = vertex(a_row, ka + 1).phi <= vertex(b_row, mb + 1).phi;  // ties: lower row
      const Vertex l0 = vertex(a_row, ka);
      const Vertex u0 = vertex(b_row, mb);
      if (advance_lower)
        ++ka;
      else
        ++mb;
      const Vertex l1 = vertex(a_row, ka);
      const Vertex u1 = vertex(b_row, mb);
      // Counter-clockwise triangle: (l0, l1, u0) or (l0, u1, u0).
      const double area = advance_lower ? orient(l0, l1, u0.phi, u0.u) : orient(l0, u1, u0.phi, u0.u);
      if (!(area > 0.0)) {
        const std::size_t third_row = advance_lower ? a_row : b_row;
        const std::size_t third = rows_.position(third_row, base_of(advance_lower ? ka : mb));
        throw DataError(
            "", 0,
            fmt::format("triangulation: rows {} and {}: the triangle of row {} node {}, row {} node {} and "
                        "row {} node {} is folded or degenerate (toolface shifts between the rows too large, "
                        "or inclination varies too much along a row)",
                        a_row, b_row, a_row, rows_.position(a_row, base_of(advance_lower ? ka - 1 : ka)), b_row,
                        rows_.position(b_row, base_of(advance_lower ? mb : mb - 1)), third_row, third));
      }
      lower_.push_back(l1);
      upper_.push_back(u1);
    }
  }
  // Per strip: buckets over the rungs' unrolled phi range, each with the last
  // rung whose two vertices lie before the bucket's start (less a margin far
  // above rounding); in_strip walks forward from it. The vertices' phi do
  // not decrease along the rungs, so neither does the larger of the two.
  buckets_.resize(n_rows - 1);
  rung_start_.assign((n_rows - 1) * kStripBuckets, 0);
  for (std::size_t s = 0; s + 1 < n_rows; ++s) {
    const Vertex* low = lower_.data() + s * rung_count_;
    const Vertex* up = upper_.data() + s * rung_count_;
    const double phi0 = std::min(low[0].phi, up[0].phi);
    const double phi1 = std::max(low[rung_count_ - 1].phi, up[rung_count_ - 1].phi);
    buckets_[s] = {phi0, double(kStripBuckets) / (phi1 - phi0)};
    for (std::size_t b = 0; b < kStripBuckets; ++b) {
      const double start = phi0 + double(b) / buckets_[s].per_rad - 1e-9;
      std::size_t a = 0;
      for (std::size_t t = 0; t + 1 < rung_count_ - 1; ++t)
        if (std::max(low[t].phi, up[t].phi) < start) a = t;
      rung_start_[s * kStripBuckets + b] = a;
    }
  }
}

RowPoint Triangulation::row_at(std::size_t i, double phi) const noexcept { return rows_.polyline(i, phi); }

// Inline: evaluate, below, is its one caller.
inline double Triangulation::in_strip(std::size_t lo, double u, double phi) const noexcept {
  const Vertex* low = lower_.data() + lo * rung_count_;
  const Vertex* up = upper_.data() + lo * rung_count_;
  // side(t) <= 0: the query is right of (or on) rung t, i.e. at larger phi.
  auto side = [&](std::size_t t, double q_phi) { return orient(low[t], up[t], q_phi, u); };
  // Place the query in the strip's unrolled turn [rung 0, rung 2J): the
  // rungs at the seam are slanted, so phi in [0, 2 pi) may lie left of rung 0
  // (take the next turn) or right of rung 2J (take the previous one).
  const std::size_t closing = rung_count_ - 1;
  double q_phi = phi;
  if (side(0, q_phi) > 0.0)
    q_phi += kTwoPi;
  else if (side(closing, q_phi) <= 0.0)
    q_phi -= kTwoPi;
  // The rung a with side(a) <= 0 < side(a + 1): from the strip's bucket
  // table (a rung wholly left of the bucket's start, so side <= 0 for any
  // query of the bucket inside the strip), then forward.
  const StripBuckets& sb = buckets_[lo];
  double pos = (q_phi - sb.phi0) * sb.per_rad;
  pos = pos > 0.0 ? pos : 0.0;
  const std::size_t bucket = std::min(static_cast<std::size_t>(pos), kStripBuckets - 1);
  std::size_t a = rung_start_[lo * kStripBuckets + bucket];
  while (a + 1 < closing && side(a + 1, q_phi) <= 0.0) ++a;
  // Triangle between rungs a and a + 1 (counter-clockwise p0, p1, p2).
  const Vertex& p0 = low[a];
  const bool lower_advanced = low[a + 1].phi != low[a].phi;
  const Vertex& p1 = lower_advanced ? low[a + 1] : up[a + 1];
  const Vertex& p2 = up[a];
  const double area = orient(p0, p1, p2.phi, p2.u);
  const double w0 = orient(p1, p2, q_phi, u) / area;
  const double w1 = orient(p2, p0, q_phi, u) / area;
  const double w2 = orient(p0, p1, q_phi, u) / area;
  return w0 * p0.v + w1 * p1.v + w2 * p2.v;
}

Interpolated Triangulation::evaluate(double theta_rad, double phi_rad) const {
  return rows_.evaluate(
      RowLocator::query("Triangulation::evaluate", theta_rad, phi_rad),
      [this](std::size_t i, double phi) { return row_at(i, phi); },
      [this](std::size_t lo, const GridQuery& q, std::size_t, RowPoint) { return in_strip(lo, q.u, q.phi_rad); });
}

}  // namespace plumb
