// plumb/io/check_file.hpp - the check file: averaged check positions with
// their set values, read for plumb evaluate and plumb report
// (docs/formats.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <plumb/core/axes.hpp>
#include <plumb/core/evaluation.hpp>

namespace plumb {

/// Reads a check file: station, gx..bz, set_inc, set_tf, set_azi required;
/// `tilt` optional (it then defines the bands); `t` optional (the row step);
/// the clean reading optional: the six columns named as the axis map's
/// columns with "_clean" appended (gx_clean..bz_clean by default), all or
/// none, each holding one value throughout a station (DataError otherwise).
std::vector<CheckPosition> read_check_positions(std::istream& in, const std::string& file, const AxisMap& axes = {});

}  // namespace plumb
