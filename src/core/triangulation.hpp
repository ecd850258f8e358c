// src/core/triangulation.hpp - piecewise-linear interpolation of a NodeGrid on a
// triangulation of the node grid in (phi, u = ln theta), phi periodic: the
// first of the paper's two interpolation methods (docs/interpolation.md).
//
// The paper (its interpolation paragraph, before Fig. 5) takes "the plane
// through the three nearest table nodes". The nearest-three set jumps as the query
// moves, so the value would be discontinuous; we read it as the plane through
// the three nodes of a fixed triangle that encloses the query:
//  * Row i is the closed polyline through its nodes sorted by phi, in the
//    (phi, u) plane, periodic in phi. The strip between rows i and i+1 is cut
//    into triangles by "zipping" the two sorted periodic node sequences: from
//    a rung (edge lower node - upper node) advance along whichever row's next
//    node has the smaller phi (ties: the lower row), which adds one triangle.
//    A strip of two rows of J nodes has 2 J triangles. The rule uses only the
//    order of the phi values, so it does not depend on how phi and u are
//    scaled against each other (a "shorter diagonal" rule would).
//  * A query (theta, phi) finds its strip and region with the core shared
//    with the spline surface (core/row_locator.hpp), the row curves being
//    the polylines; inside, orientation tests against the strip's rungs
//    (binary search) find its triangle, and the value is the barycentric
//    interpolation of the triangle's three node values in the unrolled
//    (phi, u) plane.
// The surface is continuous everywhere, across phi = 0/2 pi and across rows;
// it reproduces the node values exactly and reproduces every function
// a + b u + c phi exactly in each triangle that does not span the seam
// phi = 0/2 pi (there phi itself jumps by 2 pi; a periodic surface cannot be
// linear in phi across it). Accuracy on smooth data: O(h^2) in the node
// spacing (h ~ 30 deg in phi, ln 2 in u for the stand's rows).
//
// Construction allocates; evaluate() does not (a few small loops over fixed
// arrays, no heap, no recursion), so the algorithm ports to the firmware's C
// with float.
#pragma once

#include <cstddef>
#include <vector>

#include <plumb/core/node_grid.hpp>

#include "core/row_locator.hpp"

namespace plumb {

struct TriangulationOptions {
  /// Rule below the lowest row. Default: the 1 / sin(theta) model of a
  /// residual accelerometer bias (see docs/interpolation.md).
  Extrapolation below = Extrapolation::inverse_sine;
};

class Triangulation {
 public:
  /// Builds the triangulation. Throws plumb::DataError (file "", line 0) if a
  /// strip cannot be triangulated without a folded or degenerate triangle
  /// (rows whose nodes are shifted in phi so much, or whose inclination varies
  /// so much along the row, that a rung leaves its strip); the message names
  /// the two rows and the nodes.
  explicit Triangulation(const NodeGrid& grid, TriangulationOptions options = {});

  /// Value at inclination theta_rad (finite, > 0) and toolface phi_rad (any
  /// finite value, reduced mod 2 pi). Region::inside between the lowest and
  /// highest row polylines (on them included), Region::below under the lowest
  /// one (options.below applies), Region::above over the highest one (the top
  /// polyline's value, held). Throws std::domain_error for a non-finite phi or
  /// a theta that is not finite and > 0 (a vertical reading has no toolface:
  /// the caller flags it before asking). No heap allocation.
  Interpolated evaluate(double theta_rad, double phi_rad) const;

  std::size_t row_count() const noexcept { return rows_.row_count(); }
  /// Number of triangles, (R - 1) * 2 J.
  std::size_t triangle_count() const noexcept { return (rows_.row_count() - 1) * (rung_count_ - 1); }

 private:
  struct Vertex {
    double phi, u, v;  // unrolled phi (rad), ln(theta), value
  };
  RowPoint row_at(std::size_t i, double phi) const noexcept;  // polyline, phi in [0, 2 pi)
  // Barycentric value in strip lo (rows lo, lo + 1) at (phi in [0, 2 pi), u).
  double in_strip(std::size_t lo, double u, double phi) const noexcept;

  RowLocator rows_;                    // rows sorted by phi, the below rule
  std::size_t rung_count_ = 0;         // rungs per strip: 2 J + 1 (the last = the first shifted by 2 pi)
  std::vector<Vertex> lower_, upper_;  // (rows - 1) * rung_count_: rung t of strip i
  // in_strip's first guess: per strip, kStripBuckets equal buckets of
  // unrolled phi from phi0, each with a rung left of every query in it.
  struct StripBuckets {
    double phi0, per_rad;
  };
  static constexpr std::size_t kStripBuckets = 64;
  std::vector<StripBuckets> buckets_;    // rows - 1
  std::vector<std::size_t> rung_start_;  // (rows - 1) * kStripBuckets
};

}  // namespace plumb
