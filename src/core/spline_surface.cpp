// Spline surface over a NodeGrid; see core/spline_surface.hpp.
// Departure from a tensor-product spline: the grid is not rectangular (the
// toolface nodes differ between rows), so rows are splined in phi first and
// the across-row spline is rebuilt at every query phi from the rows' values.
#include "core/spline_surface.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numbers>
#include <span>

#include "core/frame_block_detail.hpp"

namespace plumb {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

SplineSurface::SplineSurface(const NodeGrid& grid, SplineOptions options)
    : limit_(options.limit), rows_(grid, options.below) {
  const std::size_t n_cols = rows_.column_count();
  su_.reserve(rows_.row_count() * n_cols);
  sv_.reserve(rows_.row_count() * n_cols);
  for (std::size_t i = 0; i < rows_.row_count(); ++i) {
    // The nodes come sorted by phi in [0, 2 pi): the splines keep that order.
    // The u spline is always Hyman-limited: it stays in the row's u-range.
    const PeriodicMakimaSpline value_spline(rows_.phi(i), rows_.v(i), kTwoPi, limit_);
    const PeriodicMakimaSpline u_spline(rows_.phi(i), rows_.u(i), kTwoPi, SlopeLimit::hyman);
    su_.insert(su_.end(), u_spline.slopes().begin(), u_spline.slopes().end());
    sv_.insert(sv_.end(), value_spline.slopes().begin(), value_spline.slopes().end());
  }
  if (rows_.row_count() <= detail::SplineSlabs::kMaxRows) slabs_ = build_slabs();
}

std::shared_ptr<const detail::SplineSlabs> SplineSurface::build_slabs() const {
  using S = detail::SplineSlabs;
  auto t = std::make_shared<S>();
  const std::size_t n_rows = rows_.row_count(), n_cols = rows_.column_count();
  t->rows = n_rows;
  t->lanes = (n_rows + S::kLanes - 1) / S::kLanes * S::kLanes;
  std::vector<double> breaks;
  for (std::size_t i = 0; i < n_rows; ++i) breaks.insert(breaks.end(), rows_.phi(i).begin(), rows_.phi(i).end());
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  const std::size_t n_slabs = breaks.size() + 1;
  if (n_slabs * S::kFields * t->lanes * sizeof(double) > S::kMaxBytes) return nullptr;  // frame by frame
  t->coef.resize(n_slabs * S::kFields * t->lanes);
  for (std::size_t g = 0; g < n_slabs; ++g) {
    double* c = t->coef.data() + g * S::kFields * t->lanes;
    for (std::size_t r = 0; r < t->lanes; ++r) {
      const std::size_t i = std::min(r, n_rows - 1);  // lanes past the last row repeat it (never read)
      const auto p = rows_.phi(i);
      // row i's piece in the slab: its last node at or below the slab's start (-1: none, below its first node)
      const std::ptrdiff_t k =
          g == 0 ? -1
                 : static_cast<std::ptrdiff_t>(std::upper_bound(p.begin(), p.end(), breaks[g - 1]) - p.begin()) - 1;
      const bool seam = k < 0 || static_cast<std::size_t>(k) == n_cols - 1;  // RowLocator::piece's rule
      const std::size_t k0 = seam ? n_cols - 1 : static_cast<std::size_t>(k);
      const std::size_t k1 = seam ? 0 : k0 + 1;
      const auto set = [&](S::Field f, double value) { c[f * t->lanes + r] = value; };
      set(S::off, k < 0 ? kTwoPi : 0.0);
      set(S::p0, p[k0]);
      set(S::inv_h, rows_.piece_inverse_length(i, k0));
      set(S::h, rows_.piece_length(i, k0));
      set(S::u0, rows_.u(i)[k0]);
      set(S::u1, rows_.u(i)[k1]);
      set(S::su0, su_[i * n_cols + k0]);
      set(S::su1, su_[i * n_cols + k1]);
      set(S::v0, rows_.v(i)[k0]);
      set(S::v1, rows_.v(i)[k1]);
      set(S::sv0, sv_[i * n_cols + k0]);
      set(S::sv1, sv_[i * n_cols + k1]);
    }
  }
  // the slab of phi is the number of breaks at or below it: a bucket holds a
  // lower bound of it (the breaks below its start less a margin), the
  // kernel steps forward from there
  std::size_t n_buckets = 256;
  while (n_buckets < 4 * n_slabs) n_buckets *= 2;
  t->buckets_per_rad = double(n_buckets) / kTwoPi;
  t->bucket.resize(n_buckets);
  for (std::size_t b = 0; b < n_buckets; ++b) {
    const double start = double(b) / t->buckets_per_rad - 1e-9;
    t->bucket[b] = static_cast<std::uint32_t>(std::lower_bound(breaks.begin(), breaks.end(), start) - breaks.begin());
  }
  breaks.push_back(std::numeric_limits<double>::infinity());
  t->breaks = std::move(breaks);
  return t;
}

void SplineSurface::evaluate_block(const double* theta_rad, const double* phi_rad, std::size_t n,
                                   Interpolated* out) const {
  if (slabs_) {
    detail::spline_block(rows_, *slabs_, limit_, theta_rad, phi_rad, n, out);
    return;
  }
  for (std::size_t q = 0; q < n; ++q) out[q] = evaluate(theta_rad[q], phi_rad[q]);
}

RowPoint SplineSurface::row_at(std::size_t i, double phi) const noexcept {
  const RowPiece c = rows_.piece(i, phi);
  const double* u = rows_.u(i).data();
  const double* v = rows_.v(i).data();
  const double* su = su_.data() + i * rows_.column_count();
  const double* sv = sv_.data() + i * rows_.column_count();
  // Hermite basis (plumb/core/hermite.hpp, hermite_piece), shared by u and v.
  const double t2 = c.t * c.t;
  const double t3 = t2 * c.t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
  const double h01 = 3.0 * t2 - 2.0 * t3;
  const double h10 = c.h * (t3 - 2.0 * t2 + c.t);
  const double h11 = c.h * (t3 - t2);
  return {u[c.k0] * h00 + u[c.k1] * h01 + (su[c.k0] * h10 + su[c.k1] * h11),
          v[c.k0] * h00 + v[c.k1] * h01 + (sv[c.k0] * h10 + sv[c.k1] * h11)};
}

// Inline: evaluate, below, is its one caller.
inline double SplineSurface::across_rows(std::size_t lo, double u, double phi, std::size_t known_row,
                                         RowPoint known) const noexcept {
  // The makima stencil of interval [k, k+1] is rows k-2..k+3 (hermite.hpp,
  // makima_slope_at): evaluate only those, clipped at the true ends.
  const std::size_t first = lo >= 2 ? lo - 2 : 0;
  const std::size_t last = std::min(rows_.row_count() - 1, lo + 3);
  const std::size_t m = last - first + 1;
  std::array<double, 6> uu{};
  std::array<double, 6> vv{};
  for (std::size_t r = 0; r < m; ++r) {
    const RowPoint pt = first + r == known_row ? known : row_at(first + r, phi);
    uu[r] = pt.u;
    vv[r] = pt.v;
  }
  const std::span<const double> xs(uu.data(), m);
  const std::span<const double> ys(vv.data(), m);
  const std::size_t k = lo - first;
  const PieceSlopes sl = makima_piece_slopes(xs, ys, k, limit_);
  return hermite_piece(uu[k], uu[k + 1], vv[k], vv[k + 1], sl.left, sl.right, u);
}

Interpolated SplineSurface::evaluate(double theta_rad, double phi_rad) const {
  return rows_.evaluate(
      RowLocator::query("SplineSurface::evaluate", theta_rad, phi_rad),
      [this](std::size_t i, double phi) { return row_at(i, phi); },
      [this](std::size_t lo, const GridQuery& q, std::size_t known_row, RowPoint known) {
        return across_rows(lo, q.u, q.phi_rad, known_row, known);
      });
}

}  // namespace plumb
