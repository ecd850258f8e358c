#include <fmt/format.h>

#include <memory>
#include <set>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/shots_file.hpp>

namespace plumb {

namespace {

// A group or shot text as written; a LAS number keeps its text too.
std::string field_text(const csv::Row& row, std::size_t col) {
  std::string t = row.fields[col];
  const auto a = t.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = t.find_last_not_of(" \t\r");
  return t.substr(a, b - a + 1);
}

std::vector<BaseShot> read_rows(RowSource& rows, const AxisMap& axes) {
  std::array<std::size_t, 6> col{};
  std::array<double, 6> factor{};
  for (std::size_t k = 0; k < 6; ++k) {
    col[k] = rows.require(axes.channel[k].column);
    factor[k] = axes.channel[k].sign * rows.unit_factor(col[k]);
  }
  const auto group_col = rows.find("group");
  const auto shot_col = rows.find("shot");
  std::vector<BaseShot> shots;
  std::set<std::string> names;
  csv::Row row;
  while (rows.next(row)) {
    BaseShot s;
    s.line = row.line;
    double v[6];
    for (std::size_t k = 0; k < 6; ++k) {
      if (rows.is_null(row, col[k]))
        rows.fail(row.line, fmt::format("column '{}' ({}) has no value: a shot needs all six channels",
                                        rows.header()[col[k]], AxisMap::names[k]));
      v[k] = factor[k] * rows.number(row, col[k]);
    }
    s.gravity = {v[0], v[1], v[2]};
    s.magnetic = {v[3], v[4], v[5]};
    if (group_col && !rows.is_null(row, *group_col)) s.group = field_text(row, *group_col);
    s.name = shot_col ? field_text(row, *shot_col) : std::to_string(shots.size() + 1);
    if (s.name.empty()) rows.fail(row.line, "column 'shot' is empty: every shot needs a name there");
    if (!names.insert(s.name).second) rows.fail(row.line, fmt::format("shot '{}' appears twice", s.name));
    shots.push_back(std::move(s));
  }
  if (shots.empty()) rows.fail(rows.header_line(), "no shots");
  return shots;
}

}  // namespace

std::vector<BaseShot> read_base_shots(const std::string& text, const std::string& file, const AxisMap& axes,
                                      std::optional<LogFormat> format) {
  if (!format) format = log_format_of_name(file);
  if (!format) format = log_format_of_text(text);
  if (*format == LogFormat::las) {
    LasRows rows(std::make_unique<std::istringstream>(text), file);
    const AxisMap resolved = resolve_las_curves(rows, axes);
    rows.set_triads(resolved);
    return read_rows(rows, resolved);
  }
  std::istringstream in(text);
  csv::Reader rows(in, file);
  return read_rows(rows, axes);
}

}  // namespace plumb
