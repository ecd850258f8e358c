// The check file's reader; see plumb/io/check_file.hpp.
#include "plumb/io/check_file.hpp"

#include <fmt/format.h>

#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "io/input_file.hpp"

namespace plumb {

namespace {

std::vector<CheckPosition> check_positions(std::istream& in, const std::string& file, const AxisMap& axes) {
  // Two passes over the text: the station means, then the row step from `t`
  // (which the station means do not keep).
  const std::string text = read_whole(in, file, SIZE_MAX, max_line_bytes);
  std::istringstream body(text);
  csv::Reader reader(body, file);
  const bool has_tilt = reader.find("tilt").has_value();
  std::vector<std::string> constants{"set_inc", "set_tf", "set_azi"};
  if (has_tilt) constants.push_back("tilt");
  // The clean reading: the axis map's columns with "_clean", all six or none.
  std::array<std::string, 6> clean_cols;
  std::size_t n_clean = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    clean_cols[k] = axes.channel[k].column + "_clean";
    if (reader.find(clean_cols[k])) ++n_clean;
  }
  if (n_clean != 0 && n_clean != 6) {
    std::string missing;
    for (const auto& c : clean_cols)
      if (!reader.find(c)) missing += (missing.empty() ? "" : ", ") + c;
    reader.fail(reader.header_line(), fmt::format("the clean reading needs all six columns {}..{}; missing: {}",
                                                  clean_cols[0], clean_cols[5], missing));
  }
  const std::size_t first_clean = constants.size();
  if (n_clean == 6) constants.insert(constants.end(), clean_cols.begin(), clean_cols.end());
  const auto means = read_station_means(reader, axes, true, 0, constants);
  std::istringstream again(text);
  csv::Reader rows(again, file);
  const std::optional<double> step = median_station_step(rows);
  std::vector<CheckPosition> out;
  for (const auto& m : means) {
    csv::Row first;
    first.line = m.line;
    first.fields.assign(reader.header().size(), std::string());
    auto value = [&](std::size_t i) {
      const std::size_t c = *reader.find(constants[i]);
      first.fields[c] = m.constants[i];
      return reader.number(first, c);
    };
    CheckPosition p;
    p.station = m.station;
    p.line = m.line;
    p.G = m.G;
    p.B = *m.B;
    p.set_inc_deg = value(0);
    p.set_tf_deg = value(1);
    p.set_azi_deg = value(2);
    p.rows = m.samples;
    p.row_step_s = step;
    if (has_tilt) {
      const std::size_t c = *reader.find("tilt");
      first.fields[c] = m.constants[3];
      p.tilt = reader.integer(first, c);
    }
    if (n_clean == 6) {
      std::array<double, 6> v{};
      for (std::size_t k = 0; k < 6; ++k) v[k] = axes.channel[k].sign * value(first_clean + k);
      p.G_clean = Vec3<double>{v[0], v[1], v[2]};
      p.B_clean = Vec3<double>{v[3], v[4], v[5]};
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::vector<CheckPosition> read_check_positions(std::istream& in, const std::string& file, const AxisMap& axes) {
  return naming_input_on_bad_alloc(file, [&] { return check_positions(in, file, axes); });
}

}  // namespace plumb
