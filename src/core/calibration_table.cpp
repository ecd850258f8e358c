#include "plumb/core/calibration_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <plumb/core/error.hpp>
#include <plumb/core/node_grid.hpp>
#include <plumb/core/version.hpp>

namespace plumb {

CalibrationTable build_table(const std::vector<StandPosition>& positions, const TableOptions& options,
                             const std::string& file) {
  auto fail = [&](std::size_t line, const std::string& msg) -> void { throw DataError(file, line, msg); };
  if (!(std::isfinite(options.reference_inc_deg) && options.reference_inc_deg > 0))
    throw ParameterError("reference_inc_deg", fmt::format("the reference inclination must be a finite number of "
                                                          "degrees > 0, got {}",
                                                          options.reference_inc_deg));

  // Group by tilt; every position must give a toolface.
  struct Computed {
    const StandPosition* p;
    double inc_deg, tf_deg;
  };
  std::map<long long, std::vector<Computed>> by_tilt;
  std::set<std::pair<long long, long long>> seen;
  for (const auto& p : positions) {
    if (!seen.insert({p.tilt, p.roll}).second)
      fail(p.line, fmt::format("station '{}' repeats position tilt {} roll {}", p.station, p.tilt, p.roll));
    const auto g = normalized(p.g_mean);
    if (!g) fail(p.line, fmt::format("station '{}': mean gravity reading has zero length", p.station));
    const auto tf = toolface_rad(*g);
    if (!tf) fail(p.line, fmt::format("station '{}': the reading is exactly vertical, it has no toolface", p.station));
    const double inc_deg = rad_to_deg(inclination_rad(*g));
    // A table's nodes lie in (0, 90) deg (the node grid refuses others).
    if (!(inc_deg < 90.0))
      fail(p.line, fmt::format("station '{}': the mean reading is at {:.4f} deg inclination; a stand position must be "
                               "below 90 deg",
                               p.station, inc_deg));
    by_tilt[p.tilt].push_back({&p, inc_deg, rad_to_deg(*tf)});
  }
  if (by_tilt.size() < 2)
    fail(0, fmt::format("the stand file has {} tilt(s); a table needs the reference tilt and at least one below it",
                        by_tilt.size()));

  // Mean inclination per tilt; the reference is the tilt nearest the reference inclination.
  struct Tilt {
    long long tilt;
    double inc_deg;
    std::vector<Computed> at;
  };
  std::vector<Tilt> tilts;
  for (auto& [t, v] : by_tilt) {
    double s = 0;
    for (const auto& c : v) s += c.inc_deg;
    std::sort(v.begin(), v.end(), [](const Computed& a, const Computed& b) { return a.p->roll < b.p->roll; });
    tilts.push_back({t, s / static_cast<double>(v.size()), v});
  }
  std::sort(tilts.begin(), tilts.end(), [](const Tilt& a, const Tilt& b) { return a.inc_deg < b.inc_deg; });
  const auto ref_it = std::min_element(tilts.begin(), tilts.end(), [&](const Tilt& a, const Tilt& b) {
    return std::abs(std::log(a.inc_deg / options.reference_inc_deg)) <
           std::abs(std::log(b.inc_deg / options.reference_inc_deg));
  });
  const Tilt& ref = *ref_it;
  if (std::abs(std::log(ref.inc_deg / options.reference_inc_deg)) > std::log(1.5))
    fail(ref.at.front().p->line, fmt::format("no reference tilt: the tilt nearest {} deg is tilt {} at {:.3f} deg",
                                             options.reference_inc_deg, ref.tilt, ref.inc_deg));
  if (&ref != &tilts.back())
    fail(tilts.back().at.front().p->line,
         fmt::format(
             "tilt {} at {:.3f} deg lies above the reference tilt {} ({:.3f} deg); a table ends at its reference",
             tilts.back().tilt, tilts.back().inc_deg, ref.tilt, ref.inc_deg));
  if (ref.at.size() < options.min_rolls)
    fail(ref.at.front().p->line, fmt::format("the reference tilt {} has {} roll positions; at least {} are needed",
                                             ref.tilt, ref.at.size(), options.min_rolls));
  std::map<long long, double> ref_tf;
  for (const auto& c : ref.at) ref_tf[c.p->roll] = c.tf_deg;

  CalibrationTable table;
  table.sensor_id = options.sensor_id;
  table.source_file = file;
  table.average = options.average;
  table.reference_tilt = ref.tilt;
  table.reference_inc_deg = ref.inc_deg;
  table.created_by = fmt::format("plumb {}", version_string);
  double g_sum = 0;
  for (const auto& p : positions) g_sum += norm(p.g_mean);
  table.stand_g_total = g_sum / static_cast<double>(positions.size());
  for (std::size_t i = 0; i + 1 < tilts.size(); ++i)
    if (!(tilts[i].inc_deg < tilts[i + 1].inc_deg))
      fail(tilts[i + 1].at.front().p->line, fmt::format("tilts {} and {} have the same mean inclination {:.4f} deg",
                                                        tilts[i].tilt, tilts[i + 1].tilt, tilts[i].inc_deg));
  for (const auto& t : tilts) {
    std::set<long long> rolls;
    for (const auto& c : t.at) {
      rolls.insert(c.p->roll);
      if (!ref_tf.count(c.p->roll))
        fail(c.p->line, fmt::format("station '{}': roll {} at tilt {} is not a roll position of the reference tilt {}",
                                    c.p->station, c.p->roll, t.tilt, ref.tilt));
    }
    for (const auto& [roll, tf] : ref_tf)
      if (!rolls.count(roll))
        fail(t.at.front().p->line, fmt::format("tilt {} ({:.3f} deg) lacks roll {}, which the reference tilt {} has",
                                               t.tilt, t.inc_deg, roll, ref.tilt));
    // The same spread the node grid requires (largest_toolface_gap), named
    // here by station and line.
    std::vector<double> phi;
    for (const auto& c : t.at) phi.push_back(deg_to_rad(c.tf_deg));
    if (const ToolfaceGap g = largest_toolface_gap(phi); g.gap_rad > max_toolface_gap_rad) {
      const Computed& a = t.at[g.from];
      const Computed& b = t.at[g.to];
      fail(a.p->line,
           fmt::format("tilt {} ({:.3f} deg): no roll position between station '{}' (toolface {:.2f} deg) and "
                       "station '{}' ({:.2f} deg), a gap of {:.2f} deg; the roll positions of a tilt must spread round "
                       "the circle (no gap above 180 deg), or the table cannot be interpolated",
                       t.tilt, t.inc_deg, a.p->station, a.tf_deg, b.p->station, b.tf_deg, rad_to_deg(g.gap_rad)));
    }
    TableRow row;
    row.tilt = t.tilt;
    row.inc_deg = t.inc_deg;
    for (const auto& c : t.at) {
      const double d = wrap_180(ref_tf[c.p->roll] - c.tf_deg);
      row.nodes.push_back({c.p->roll, c.p->station, c.inc_deg, c.tf_deg, d, c.p->samples});
      row.p_max_deg = std::max(row.p_max_deg, std::abs(d));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace plumb
