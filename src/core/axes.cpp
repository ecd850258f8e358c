#include "plumb/core/axes.hpp"

#include <fmt/format.h>

#include <plumb/core/error.hpp>

#include "core/ascii_text.hpp"

namespace plumb {

namespace {
constexpr auto trim = ascii::trim_blanks;
}  // namespace

AxisMap AxisMap::parse(std::string_view spec) {
  AxisMap map;
  std::array<bool, 6> seen{};
  while (!spec.empty()) {
    const auto comma = spec.find(',');
    const auto item = trim(spec.substr(0, comma));
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos)
      throw ParameterError("axes", fmt::format("axis mapping: '{}' is not of the form CHANNEL=[+|-]COLUMN", item));
    const auto target = trim(item.substr(0, eq));
    auto source = trim(item.substr(eq + 1));
    std::size_t k = 0;
    while (k < names.size() && names[k] != target) ++k;
    if (k == names.size())
      throw ParameterError(
          "axes", fmt::format("axis mapping: unknown channel '{}' (expected gx, gy, gz, bx, by or bz)", target));
    if (seen[k]) throw ParameterError("axes", fmt::format("axis mapping: channel '{}' is given twice", target));
    seen[k] = true;
    int sign = 1;
    if (!source.empty() && (source.front() == '-' || source.front() == '+')) {
      sign = source.front() == '-' ? -1 : 1;
      source.remove_prefix(1);
    }
    source = trim(source);
    if (source.empty()) throw ParameterError("axes", fmt::format("axis mapping: channel '{}' has no column", target));
    map.channel[k] = {std::string(source), sign};
    map.given[k] = true;
  }
  for (int t = 0; t < 2; ++t) {
    const auto& c = map.channel;
    const int o = 3 * t;
    if (c[o].column == c[o + 1].column || c[o].column == c[o + 2].column || c[o + 1].column == c[o + 2].column)
      throw ParameterError("axes", fmt::format("axis mapping: the {} triad must read three different columns",
                                               t == 0 ? "gravity" : "magnetic"));
  }
  return map;
}

std::string AxisMap::to_string() const {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k) out += ',';
    out += fmt::format("{}={}{}", names[k], channel[k].sign < 0 ? "-" : "", channel[k].column);
  }
  return out;
}

bool AxisMap::is_identity() const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (channel[k].column != names[k] || channel[k].sign != 1) return false;
  return true;
}

}  // namespace plumb
