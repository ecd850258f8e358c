// The core shared by the table interpolators; see core/row_locator.hpp.
#include "core/row_locator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/extrapolate_below.hpp"

namespace plumb {

RowLocator::RowLocator(const NodeGrid& grid, Extrapolation below)
    : rows_(grid.row_count()), cols_(grid.column_count()), below_(below) {
  phi_.resize(rows_ * cols_);
  u_.resize(rows_ * cols_);
  v_.resize(rows_ * cols_);
  position_.resize(rows_ * cols_);
  std::vector<std::size_t> order(cols_);
  for (std::size_t i = 0; i < rows_; ++i) {
    const auto row = grid.row(i);
    for (std::size_t j = 0; j < cols_; ++j) order[j] = j;
    // NodeGrid guarantees the reduced toolfaces of a row are distinct.
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return wrap_2pi(row[a].phi_rad) < wrap_2pi(row[b].phi_rad); });
    for (std::size_t k = 0; k < cols_; ++k) {
      const GridNode& nd = row[order[k]];
      phi_[i * cols_ + k] = wrap_2pi(nd.phi_rad);
      u_[i * cols_ + k] = std::log(nd.theta_rad);
      v_[i * cols_ + k] = nd.value;
      position_[i * cols_ + k] = order[k];
    }
    const auto range = std::minmax_element(u_.begin() + static_cast<std::ptrdiff_t>(i * cols_),
                                           u_.begin() + static_cast<std::ptrdiff_t>((i + 1) * cols_));
    u_min_.push_back(*range.first);
    u_max_.push_back(*range.second);
  }
  // A lower bound of the last node at or below any toolface of the bucket:
  // the nodes below the bucket's start less a margin far above the
  // rounding of phi * kBucketsPerRad (piece() steps forward from it).
  phi_pad_.reserve(rows_ * (cols_ + 1));
  for (std::size_t i = 0; i < rows_; ++i) {
    phi_pad_.insert(phi_pad_.end(), phi(i).begin(), phi(i).end());
    phi_pad_.push_back(std::numeric_limits<double>::infinity());
  }
  h_.resize(rows_ * cols_);
  inv_h_.resize(rows_ * cols_);
  for (std::size_t i = 0; i < rows_; ++i) {
    const auto p = phi(i);
    for (std::size_t k = 0; k < cols_; ++k) {
      const double h = k + 1 < cols_ ? p[k + 1] - p[k] : p[0] + 2.0 * std::numbers::pi - p[k];
      h_[i * cols_ + k] = h;
      inv_h_[i * cols_ + k] = 1.0 / h;
    }
  }
  bucket_.resize(rows_ * kBuckets);
  for (std::size_t i = 0; i < rows_; ++i) {
    const auto p = phi(i);
    for (std::size_t b = 0; b < kBuckets; ++b) {
      const double start = double(b) / kBucketsPerRad - 1e-9;
      bucket_[i * kBuckets + b] =
          static_cast<std::ptrdiff_t>(std::upper_bound(p.begin(), p.end(), start) - p.begin()) - 1;
    }
  }
}

void RowLocator::refuse(const char* who, const char* name, double value, const char* what) {
  throw std::domain_error(fmt::format("{}: {} = {} is not {}", who, name, value, what));
}

Interpolated RowLocator::extrapolate(const GridQuery& q, RowPoint p0, RowPoint p1) const noexcept {
  return {detail::extrapolate_below(below_, q.theta_rad, q.u, p0.u, p0.v, p1.u, p1.v), Region::below};
}

}  // namespace plumb
