#include "station_columns.hpp"

#include "plumb/csv.hpp"

namespace plumb::cli {

void write_preamble(std::ostream& out, const csv::Reader& reader, const AxisMap& axes) {
  for (const auto& c : reader.leading_comments()) out << '#' << (c.empty() ? "" : " ") << c << '\n';
  if (!axes.is_identity()) out << "# --axes " << axes.to_string() << '\n';
}

std::string degrees_field(const std::optional<double>& rad) {
  return rad ? csv::format_number(rad_to_deg(*rad)) : std::string();
}

void append_station_fields(std::vector<std::string>& fields, const StationAngles<double>& s) {
  fields.push_back(csv::format_number(rad_to_deg(s.inc_rad)));
  fields.push_back(degrees_field(s.tf_rad));
  fields.push_back(degrees_field(s.azi_rad));
  fields.push_back(csv::format_number(s.g_total));
  fields.push_back(s.b_total ? csv::format_number(*s.b_total) : std::string());
  fields.push_back(degrees_field(s.dip_rad));
}

std::string station_flag_words(unsigned flags) {
  std::string out;
  auto add = [&](const char* word) {
    if (!out.empty()) out += '|';
    out += word;
  };
  if (flags & unsigned(StationFlag::vertical)) add("vertical");
  if (flags & unsigned(StationFlag::no_magnetic)) add("no_magnetic");
  return out.empty() ? "ok" : out;
}

}  // namespace plumb::cli
