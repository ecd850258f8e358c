// The stand file's reader; see plumb/io/stand_file.hpp.
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/stand_file.hpp>

namespace plumb {

std::vector<StandPosition> read_stand_positions(std::istream& in, const std::string& file, std::size_t average,
                                                const AxisMap& axes) {
  csv::Reader reader(in, file);
  const auto means = read_station_means(reader, axes, false, average, {"tilt", "roll"});
  const std::size_t c_tilt = reader.require("tilt"), c_roll = reader.require("roll");
  std::vector<StandPosition> positions;
  for (const auto& m : means) {
    csv::Row first;  // the station's first row, for integer parsing with its line
    first.line = m.line;
    first.fields.assign(reader.header().size(), std::string());
    first.fields[c_tilt] = m.constants[0];
    first.fields[c_roll] = m.constants[1];
    positions.push_back(
        {m.station, reader.integer(first, c_tilt), reader.integer(first, c_roll), m.G, m.samples, m.line});
  }
  return positions;
}

}  // namespace plumb
