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

namespace {

// The steps of build_table: each position's computed angles grouped by
// tilt, the tilts in order of inclination, the reference tilt, the checks
// of each tilt's rolls and the rows of eq. (5).

/// A stand position with its computed inclination and toolface.
struct Computed {
  const StandPosition* p;
  double inc_deg, tf_deg;
};

/// A tilt: its mean inclination and its positions in order of roll.
struct Tilt {
  long long tilt;
  double inc_deg;
  std::vector<Computed> at;
};

/// The positions by tilt; every position must be new and give a toolface
/// below 90 deg inclination.
std::map<long long, std::vector<Computed>> positions_by_tilt(const std::vector<StandPosition>& positions,
                                                             const std::string& file) {
  auto fail = [&](std::size_t line, const std::string& msg) -> void { throw DataError(file, line, msg); };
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
  return by_tilt;
}

/// The tilts with their mean inclination, in increasing inclination.
std::vector<Tilt> tilts_by_inclination(std::map<long long, std::vector<Computed>>& by_tilt) {
  std::vector<Tilt> tilts;
  for (auto& [t, v] : by_tilt) {
    double s = 0;
    for (const auto& c : v) s += c.inc_deg;
    std::sort(v.begin(), v.end(), [](const Computed& a, const Computed& b) { return a.p->roll < b.p->roll; });
    tilts.push_back({t, s / static_cast<double>(v.size()), v});
  }
  std::sort(tilts.begin(), tilts.end(), [](const Tilt& a, const Tilt& b) { return a.inc_deg < b.inc_deg; });
  return tilts;
}

/// The reference: the tilt nearest the reference inclination, which must be
/// near it, the highest and with enough rolls.
const Tilt& reference_tilt(const std::vector<Tilt>& tilts, const TableOptions& options, const std::string& file) {
  const auto ref_it = std::min_element(tilts.begin(), tilts.end(), [&](const Tilt& a, const Tilt& b) {
    return std::abs(std::log(a.inc_deg / options.reference_inc_deg)) <
           std::abs(std::log(b.inc_deg / options.reference_inc_deg));
  });
  const Tilt& ref = *ref_it;
  if (std::abs(std::log(ref.inc_deg / options.reference_inc_deg)) > std::log(1.5))
    throw DataError(file, ref.at.front().p->line,
                    fmt::format("no reference tilt: the tilt nearest {} deg is tilt {} at {:.3f} deg",
                                options.reference_inc_deg, ref.tilt, ref.inc_deg));
  if (&ref != &tilts.back())
    throw DataError(
        file, tilts.back().at.front().p->line,
        fmt::format(
            "tilt {} at {:.3f} deg lies above the reference tilt {} ({:.3f} deg); a table ends at its reference",
            tilts.back().tilt, tilts.back().inc_deg, ref.tilt, ref.inc_deg));
  if (ref.at.size() < options.min_rolls)
    throw DataError(file, ref.at.front().p->line,
                    fmt::format("the reference tilt {} has {} roll positions; at least {} are needed", ref.tilt,
                                ref.at.size(), options.min_rolls));
  return ref;
}

/// What the table says of itself: the sensor, the source, the reference
/// and the stand's mean |g|.
CalibrationTable table_made(const std::vector<StandPosition>& positions, const TableOptions& options,
                            const std::string& file, const Tilt& ref) {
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
  return table;
}

/// No two tilts at the same mean inclination.
void check_distinct_inclinations(const std::vector<Tilt>& tilts, const std::string& file) {
  for (std::size_t i = 0; i + 1 < tilts.size(); ++i)
    if (!(tilts[i].inc_deg < tilts[i + 1].inc_deg))
      throw DataError(file, tilts[i + 1].at.front().p->line,
                      fmt::format("tilts {} and {} have the same mean inclination {:.4f} deg", tilts[i].tilt,
                                  tilts[i + 1].tilt, tilts[i].inc_deg));
}

/// A tilt has the reference tilt's rolls, no more and no fewer, spread round
/// the circle (no toolface gap above 180 deg).
void check_rolls(const Tilt& t, const std::map<long long, double>& ref_tf, const Tilt& ref, const std::string& file) {
  std::set<long long> rolls;
  for (const auto& c : t.at) {
    rolls.insert(c.p->roll);
    if (!ref_tf.count(c.p->roll))
      throw DataError(file, c.p->line,
                      fmt::format("station '{}': roll {} at tilt {} is not a roll position of the reference tilt {}",
                                  c.p->station, c.p->roll, t.tilt, ref.tilt));
  }
  for (const auto& [roll, tf] : ref_tf)
    if (!rolls.count(roll))
      throw DataError(file, t.at.front().p->line,
                      fmt::format("tilt {} ({:.3f} deg) lacks roll {}, which the reference tilt {} has", t.tilt,
                                  t.inc_deg, roll, ref.tilt));
  // The same spread the node grid requires (largest_toolface_gap), named
  // here by station and line.
  std::vector<double> phi;
  for (const auto& c : t.at) phi.push_back(deg_to_rad(c.tf_deg));
  if (const ToolfaceGap g = largest_toolface_gap(phi); g.gap_rad > max_toolface_gap_rad) {
    const Computed& a = t.at[g.from];
    const Computed& b = t.at[g.to];
    throw DataError(
        file, a.p->line,
        fmt::format("tilt {} ({:.3f} deg): no roll position between station '{}' (toolface {:.2f} deg) and "
                    "station '{}' ({:.2f} deg), a gap of {:.2f} deg; the roll positions of a tilt must spread round "
                    "the circle (no gap above 180 deg), or the table cannot be interpolated",
                    t.tilt, t.inc_deg, a.p->station, a.tf_deg, b.p->station, b.tf_deg, rad_to_deg(g.gap_rad)));
  }
}

/// Eq. (5): the row of a tilt, each roll's dphi = wrap(phi_ref - phi), the
/// toolface read at the reference tilt minus the tilt's, and P_max, the
/// largest |dphi|.
TableRow eq5_row(const Tilt& t, const std::map<long long, double>& ref_tf) {
  TableRow row;
  row.tilt = t.tilt;
  row.inc_deg = t.inc_deg;
  for (const auto& c : t.at) {
    const double d = wrap_180(ref_tf.at(c.p->roll) - c.tf_deg);
    row.nodes.push_back({c.p->roll, c.p->station, c.inc_deg, c.tf_deg, d, c.p->samples});
    row.p_max_deg = std::max(row.p_max_deg, std::abs(d));
  }
  return row;
}

}  // namespace

CalibrationTable build_table(const std::vector<StandPosition>& positions, const TableOptions& options,
                             const std::string& file) {
  if (!(std::isfinite(options.reference_inc_deg) && options.reference_inc_deg > 0))
    throw ParameterError("reference_inc_deg", fmt::format("the reference inclination must be a finite number of "
                                                          "degrees > 0, got {}",
                                                          options.reference_inc_deg));
  auto by_tilt = positions_by_tilt(positions, file);
  const std::vector<Tilt> tilts = tilts_by_inclination(by_tilt);
  const Tilt& ref = reference_tilt(tilts, options, file);
  std::map<long long, double> ref_tf;
  for (const auto& c : ref.at) ref_tf[c.p->roll] = c.tf_deg;
  CalibrationTable table = table_made(positions, options, file, ref);
  check_distinct_inclinations(tilts, file);
  for (const auto& t : tilts) {
    check_rolls(t, ref_tf, ref, file);
    table.rows.push_back(eq5_row(t, ref_tf));
  }
  return table;
}

void apply_base(const BaseCalibration& base, std::vector<StandPosition>& positions) {
  for (auto& p : positions) p.g_mean = base.apply_gravity(p.g_mean);
}

}  // namespace plumb
