// src/core/median.hpp - the median every part of plumb takes (of a row
// step, of a record's magnitudes): one definition, one std::nth_element.
#pragma once

#include <span>

namespace plumb {

/// The upper median of `values`: the element at index n / 2 of them sorted
/// (n their count), found by std::nth_element, which reorders `values`. For
/// odd n the middle value; for even n the upper of the two middle values,
/// never their mean. Empty: NaN (there is no median). The values must not
/// hold a NaN (nth_element needs an order).
double median(std::span<double> values);

}  // namespace plumb
