// The stand file's reader; see plumb/io/stand_file.hpp.
#include "plumb/io/stand_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "io/input_file.hpp"

namespace plumb {

namespace {

/// The stations of a stand file, their tilt and roll parsed at their first line.
std::vector<StandStation> read_stations(std::istream& in, const std::string& file, std::size_t average,
                                        const AxisMap& axes, bool keep_readings) {
  csv::Reader reader(in, file);
  auto means = read_station_means(reader, axes, false, average, {"tilt", "roll"}, keep_readings);
  const std::size_t c_tilt = reader.require("tilt"), c_roll = reader.require("roll");
  // tilt and roll are the position's indices in the stand's sequences, not its angles.
  const auto index = [&](const csv::Row& row, std::size_t col, const char* what) {
    if (const auto v = csv::parse_number(row.fields[col]); v && *v != std::floor(*v))
      reader.fail(row.line, fmt::format("column '{}': '{}' is not an integer: {} is the position's index in the "
                                        "stand's {} sequence (0, 1, 2, ...), not its angle in degrees",
                                        reader.header()[col], row.fields[col], reader.header()[col], what));
    return reader.integer(row, col);
  };
  std::vector<StandStation> stations;
  for (auto& m : means) {
    csv::Row first;  // the station's first row, for integer parsing with its line
    first.line = m.line;
    first.fields.assign(reader.header().size(), std::string());
    first.fields[c_tilt] = m.constants[0];
    first.fields[c_roll] = m.constants[1];
    stations.push_back(
        {{m.station, index(first, c_tilt, "tilt"), index(first, c_roll, "roll"), m.G, m.samples, m.line},
         std::move(m.readings),
         std::move(m.reading_lines)});
  }
  return stations;
}

}  // namespace

std::vector<StandPosition> read_stand_positions(std::istream& in, const std::string& file, std::size_t average,
                                                const AxisMap& axes) {
  std::vector<StandPosition> positions;
  for (auto& s : read_stations(in, file, average, axes, false)) positions.push_back(std::move(s.position));
  return positions;
}

StandRows read_stand_rows(std::istream& in, const std::string& file, const AxisMap& axes) {
  // Two passes over the text: the stations, then the row step from `t`
  // (which the station means do not keep).
  const std::string text = read_whole(in, file, SIZE_MAX, max_line_bytes);
  StandRows out;
  {
    std::istringstream body(text);
    out.stations = read_stations(body, file, 0, axes, true);
  }
  std::istringstream body(text);
  csv::Reader reader(body, file);
  out.row_step_s = median_station_step(reader);
  return out;
}

}  // namespace plumb
