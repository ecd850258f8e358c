// The median; see core/median.hpp.
#include "core/median.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace plumb {

double median(std::span<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  return values[mid];
}

}  // namespace plumb
