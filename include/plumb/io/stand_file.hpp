// plumb/io/stand_file.hpp - the stand file: the calibration stand's readings
// averaged into positions, read for plumb calibrate, plumb report and
// plumb limits (docs/formats.md, "Stand file").
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include <plumb/core/axes.hpp>
#include <plumb/core/calibration_table.hpp>

namespace plumb {

/// Reads a stand file (a samples CSV with station, tilt, roll; docs/formats.md, "Stand file")
/// into averaged positions, in order of first appearance. A station's rows
/// must share one tilt and roll; with `average` > 0 a position is the mean of
/// its first `average` rows and a station with fewer rows is refused.
std::vector<StandPosition> read_stand_positions(std::istream& in, const std::string& file, std::size_t average,
                                                const AxisMap& axes = {});

}  // namespace plumb
