// plumb/io/stand_file.hpp - the stand file: the calibration stand's readings
// averaged into positions, read for plumb calibrate, plumb report and
// plumb limits (docs/formats.md, "Stand file").
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/axes.hpp>
#include <plumb/core/calibration_table.hpp>

namespace plumb {

/// Reads a stand file (a samples CSV with station, tilt, roll; docs/formats.md, "Stand file")
/// into averaged positions, in order of first appearance. A station's rows
/// must share one tilt and roll; with `average` > 0 a position is the mean of
/// its first `average` rows and a station with fewer rows is refused.
std::vector<StandPosition> read_stand_positions(std::istream& in, const std::string& file, std::size_t average,
                                                const AxisMap& axes = {});

/// A stand position with the rows it is the mean of.
struct StandStation {
  StandPosition position;                  ///< the mean of all the station's rows
  std::vector<Vec3<double>> readings;      ///< each row's gravity reading, tool frame, in file order
  std::vector<std::size_t> reading_lines;  ///< the line of each reading
};

/// A stand file row by row, for plumb report's toolface spreads.
struct StandRows {
  std::vector<StandStation> stations;  ///< in order of first appearance
  std::optional<double> row_step_s;    ///< median time step between rows of a station (`t`; median_station_step)
};

/// Reads a stand file as read_stand_positions does with `average` 0 (every
/// row; the same checks and errors), keeping each station's readings.
StandRows read_stand_rows(std::istream& in, const std::string& file, const AxisMap& axes = {});

}  // namespace plumb
