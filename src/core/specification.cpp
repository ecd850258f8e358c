// A tool's accuracy specification and its check; see plumb/core/specification.hpp.
#include "plumb/core/specification.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <plumb/core/error.hpp>

#include "core/ascii_text.hpp"

namespace plumb {

namespace {

[[noreturn]] void refuse(std::string_view item, const std::string& why) {
  throw ParameterError("spec", fmt::format("'{}': {} (an item is ANGLE=ACCURACY[@FROM:TO], ANGLE inc, tf or azi, "
                                           "degrees, e.g. tf=0.5@1: or inc=0.1)",
                                           item, why));
}

std::optional<double> degrees(std::string_view item, std::string_view text, const char* what) {
  text = ascii::trim_blanks(text);
  if (text.empty()) return std::nullopt;
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) refuse(item, fmt::format("{} '{}' is not a number", what, s));
  return v;
}

SpecItem parse_item(std::string_view item) {
  const std::size_t eq = item.find('=');
  if (eq == std::string_view::npos) refuse(item, "no '='");
  const std::string_view angle = ascii::trim_blanks(item.substr(0, eq));
  SpecItem out;
  if (angle == "inc")
    out.angle = SpecAngle::inclination;
  else if (angle == "tf")
    out.angle = SpecAngle::toolface;
  else if (angle == "azi")
    out.angle = SpecAngle::azimuth;
  else
    refuse(item, fmt::format("the angle '{}' is not inc, tf or azi", angle));
  std::string_view rest = item.substr(eq + 1);
  const std::size_t at = rest.find('@');
  const auto accuracy = degrees(item, rest.substr(0, at), "the accuracy");
  if (!accuracy || !(*accuracy > 0 && *accuracy <= 180)) refuse(item, "the accuracy must be in (0, 180] deg");
  out.accuracy_deg = *accuracy;
  if (at != std::string_view::npos) {
    const std::string_view range = rest.substr(at + 1);
    const std::size_t colon = range.find(':');
    if (colon == std::string_view::npos) refuse(item, "the range is FROM:TO (either may be left out)");
    const auto from = degrees(item, range.substr(0, colon), "FROM");
    out.to_deg = degrees(item, range.substr(colon + 1), "TO");
    out.from_deg = from.value_or(0.0);
    if (!(out.from_deg >= 0 && out.from_deg <= 180) ||
        (out.to_deg && !(*out.to_deg > out.from_deg && *out.to_deg <= 180)))
      refuse(item, "the inclination range must lie in [0, 180] deg, FROM below TO");
  }
  return out;
}

}  // namespace

std::vector<SpecItem> parse_spec(std::string_view text) {
  std::vector<SpecItem> out;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string_view item = ascii::trim_blanks(text.substr(start, end - start));
    if (!item.empty()) out.push_back(parse_item(item));
    start = end + 1;
  }
  if (out.empty()) throw ParameterError("spec", "no item: give ANGLE=ACCURACY[@FROM:TO], e.g. tf=0.5@1:");
  return out;
}

std::string spec_item_text(const SpecItem& s) {
  std::string range;
  if (s.from_deg == 0 && !s.to_deg)
    range = "at every inclination";
  else if (!s.to_deg)
    range = fmt::format("inclination {:g} deg and up", s.from_deg);
  else if (s.from_deg == 0)
    range = fmt::format("inclination below {:g} deg", *s.to_deg);
  else
    range = fmt::format("inclination {:g} to {:g} deg", s.from_deg, *s.to_deg);
  return fmt::format("{} within {:g} deg, {}", spec_angle_name(s.angle), s.accuracy_deg, range);
}

std::vector<SpecResult> check_spec(const Evaluation& ev, const std::vector<SpecItem>& items) {
  std::vector<SpecResult> out;
  for (const SpecItem& item : items) {
    SpecResult r;
    r.item = item;
    double sum = 0;
    for (const CheckResult& p : ev.positions) {
      if (p.set_inc_deg < item.from_deg || (item.to_deg && !(p.set_inc_deg < *item.to_deg))) continue;
      const MethodResult& m = p.first();
      const double e = std::abs(item.angle == SpecAngle::inclination ? m.dinc_corr_deg
                                : item.angle == SpecAngle::toolface  ? m.dtf_corr_deg
                                                                     : m.dazi_corr_deg);
      ++r.positions;
      sum += e;
      r.max_deg = std::max(r.max_deg, e);
    }
    if (r.positions) r.mean_deg = sum / double(r.positions);
    r.pass = r.positions > 0 && r.max_deg <= item.accuracy_deg;
    out.push_back(r);
  }
  return out;
}

const char* spec_angle_name(SpecAngle a) {
  switch (a) {
    case SpecAngle::inclination:
      return "inclination";
    case SpecAngle::toolface:
      return "toolface";
    case SpecAngle::azimuth:
      return "azimuth";
  }
  return "";
}

}  // namespace plumb
