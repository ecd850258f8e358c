// plumb/core/node_grid.hpp - the node set shared by the two table interpolators
// (docs/interpolation.md; the table itself: docs/method.md, paper eq. 5):
// rows of nodes at computed (theta, phi) with a value, and what a query of
// the interpolators returns (the region rules: core/row_locator.hpp).
//
// A calibration table has rows i = 0..R-1 (one per stand inclination, about
// 0.25, 0.5, 1, 2, 4, 8, 16 deg; the last row is the reference, whose values
// are 0) and in every row the same J roll positions j = 0..J-1. Node (i, j)
// sits at the COMPUTED inclination theta_ij and toolface phi_ij; phi_ij is a
// measured toolface, so it differs from row to row. The set is structured
// (rows x positions) but not rectangular in (theta, phi).
//
// Coordinates used by the interpolators: u = ln(theta_rad) (the theta nodes
// are roughly geometric) and phi in radians, periodic with period 2 pi.
// Values are in whatever unit the caller stores (a calibration table stores
// dphi in degrees); the interpolators never convert them.
#pragma once

#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

namespace plumb {

/// One table node: computed inclination and toolface, and the tabulated value.
struct GridNode {
  double theta_rad;  ///< computed inclination, in (0, pi/2) rad
  double phi_rad;    ///< computed toolface, any finite value (reduced mod 2 pi)
  double value;      ///< tabulated value (a calibration table: dphi in deg)
};

/// Where a query fell relative to the rows of the table.
enum class Region {
  inside,  ///< between the lowest and the highest row: interpolated
  below,   ///< below the lowest row (theta < ~0.25 deg): extrapolated by an Extrapolation rule
  above,   ///< above the highest row: the highest row's value at that phi, held
           ///< (0 for a calibration table, whose top row is the reference)
};

/// Result of an interpolator query.
struct Interpolated {
  double value;   ///< in the unit of GridNode::value
  Region region;  ///< which case applied
};

/// How a query below the lowest row (u < u_0(phi)) is answered. All rules use
/// the two lowest rows evaluated at the query's phi, (theta_0, v_0) and
/// (theta_1, v_1), each along its row (polyline for the triangulation, row
/// spline for the spline surface); all are continuous with the interior at the
/// lowest row. See docs/interpolation.md.
enum class Extrapolation {
  hold,          ///< v = v_0: the lowest row's value at that phi
  linear_log,    ///< v linear in u = ln(theta) through the two lowest rows
  inverse_sine,  ///< v = a + c / sin(theta) through the two lowest rows exactly:
                 ///< the form of the toolface error of a residual transverse
                 ///< accelerometer bias b, dphi ~ b cos(phi - phi_b) / sin(theta)
};

/// The widest toolface gap a row's nodes may leave: pi (180 deg). A wider gap
/// is a stand whose roll positions do not go round the circle (a roll step of
/// 0 or 1 deg): every interpolator bridges it from the two nodes at its ends,
/// the spline over most of the circle, and the triangulation folds there.
/// The paper's stand leaves 30 deg (12 rolls), three nodes at least 120 deg.
inline constexpr double max_toolface_gap_rad = std::numbers::pi;

/// The widest gap between neighbouring toolfaces (reduced mod 2 pi) of a row:
/// `gap_rad` in (0, 2 pi], from position `from` counter-clockwise to the next
/// position `to` (indices into `phi_rad`, which needs >= 2 entries, all finite).
struct ToolfaceGap {
  double gap_rad;
  std::size_t from, to;
};
ToolfaceGap largest_toolface_gap(std::span<const double> phi_rad);

/// Rows of nodes, validated on construction. Row i, position j is node(i, j)
/// in the order given (position j = the stand's roll position j); the
/// interpolators' shared core (core/row_locator.hpp) sorts each row by phi.
///
/// Validation (throws plumb::DataError with file "" and line 0, message naming
/// the row i and position j, 0-based; a caller that knows the file rethrows
/// `DataError(path, 0, e.message())`):
///  * R >= 2 rows, every row has the same J >= 3 nodes;
///  * every theta_rad, phi_rad, value finite; 0 < theta_rad < pi/2;
///  * within a row, phi distinct modulo 2 pi;
///  * within a row, the nodes spread round the circle: no gap between
///    neighbouring phi (mod 2 pi, the wrap included) exceeds
///    max_toolface_gap_rad (largest_toolface_gap);
///  * rows ordered by inclination with ranges that do not overlap:
///    max_j theta_ij < min_j theta_(i+1)j. This is stronger than "mean theta
///    increasing" and is what makes both interpolators well defined: the row
///    polylines (triangulation) and the Hyman-limited row splines u_i(phi)
///    (spline surface), which stay inside their row's u-range, never cross.
class NodeGrid {
 public:
  /// rows[i][j] = node of row i, roll position j.
  explicit NodeGrid(std::vector<std::vector<GridNode>> rows);

  std::size_t row_count() const noexcept { return rows_; }     ///< R >= 2
  std::size_t column_count() const noexcept { return cols_; }  ///< J >= 3
  const GridNode& node(std::size_t i, std::size_t j) const { return nodes_.at(i * cols_ + j); }
  std::span<const GridNode> row(std::size_t i) const;

 private:
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::vector<GridNode> nodes_;  // row-major, rows_ * cols_
};

}  // namespace plumb
