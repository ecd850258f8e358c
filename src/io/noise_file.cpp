// The noise characterization's files; see plumb/io/noise_file.hpp.
#include "plumb/io/noise_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>

#include "core/median.hpp"
#include "core/triad_overflow.hpp"
#include "io/input_file.hpp"
#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace plumb {

namespace {
// A tool at rest reads one magnitude, up to its noise (an sd of at most 1 of
// it, noise_sd_problem): a reading over 100 times the record's median
// magnitude, or under 1/100 of it, is a spike, a dropout or a change of
// units, not noise. Refused at its line: kept, it would set the record's
// mean magnitude and make every sd meaningless.
void check_steady_magnitude(const csv::Reader& reader, const std::array<std::vector<double>, 3>& v,
                            const std::vector<std::size_t>& lines, const char* sensor, const char* columns) {
  constexpr double kFactor = 100;
  const std::size_t n = v[0].size();
  std::vector<double> m(n);
  for (std::size_t k = 0; k < n; ++k) m[k] = std::hypot(v[0][k], v[1][k], v[2][k]);
  std::vector<double> sorted = m;
  const double median = plumb::median(sorted);
  for (std::size_t k = 0; k < n; ++k)
    if (!(m[k] <= kFactor * median && m[k] >= median / kFactor))
      reader.fail(lines[k], fmt::format("{} reading {} has magnitude {:.6g}, {:.3g} times the record's median "
                                        "magnitude {:.6g}: a tool at rest reads one magnitude up to its noise (a "
                                        "spike, a dropout or a change of units?)",
                                        sensor, columns, m[k], m[k] / median, median));
}
}  // namespace

StationaryRecord read_stationary_csv(std::istream& in, const std::string& name) {
  csv::Reader reader(in, name);
  StationaryRecord r;
  r.source = name;
  const std::array<std::size_t, 3> gc{reader.require("gx"), reader.require("gy"), reader.require("gz")};
  const std::array<std::optional<std::size_t>, 3> bc{reader.find("bx"), reader.find("by"), reader.find("bz")};
  const int nb = int(bc[0].has_value()) + int(bc[1].has_value()) + int(bc[2].has_value());
  if (nb != 0 && nb != 3) reader.fail(reader.header_line(), "bx, by, bz must be given all three or none");
  if (nb == 3) r.b.emplace();
  const auto tc = reader.find("t");
  std::vector<double> t;
  std::vector<std::size_t> lines;
  csv::Row row;
  while (reader.next(row)) {
    lines.push_back(row.line);
    Vec3<double> G{};
    for (int a = 0; a < 3; ++a) r.g[a].push_back(reader.number(row, gc[a]));
    G = {r.g[0].back(), r.g[1].back(), r.g[2].back()};
    if (!(norm(G) > 0)) reader.fail(row.line, "gravity reading gx,gy,gz has zero length");
    if (detail::magnitude_overflows(G.x, G.y, G.z))
      reader.fail(row.line, detail::magnitude_overflow_message("gravity", "gx", "gy", "gz"));
    if (r.b) {
      for (int a = 0; a < 3; ++a) (*r.b)[a].push_back(reader.number(row, *bc[a]));
      if (detail::magnitude_overflows((*r.b)[0].back(), (*r.b)[1].back(), (*r.b)[2].back()))
        reader.fail(row.line, detail::magnitude_overflow_message("magnetometer", "bx", "by", "bz"));
    }
    if (tc) {
      const double tv = reader.number(row, *tc);
      if (!t.empty() && !(tv > t.back()))
        reader.fail(row.line, "column 't': " + csv::format_number(tv) + " does not increase");
      t.push_back(tv);
    }
  }
  if (r.g[0].empty()) reader.fail(reader.header_line(), "header only: the file has no data rows");
  check_steady_magnitude(reader, r.g, lines, "gravity", "gx,gy,gz");
  if (r.b) check_steady_magnitude(reader, *r.b, lines, "magnetometer", "bx,by,bz");
  if (t.size() >= 2) {
    std::vector<double> dt(t.size() - 1);
    for (std::size_t k = 0; k + 1 < t.size(); ++k) dt[k] = t[k + 1] - t[k];
    r.period_s = median(dt);
  }
  return r;
}

// ------------------------------------------------------------------ JSON
// NOISE.json, schema plumb.noise version 1: the writer and the reader.

namespace {
using detail::JsonField;
using nlohmann::ordered_json;

constexpr const char* kSchema = "plumb.noise";
constexpr int kVersion = 1;
constexpr const char* kNormalization = "record mean magnitude";

ordered_json triad_json(const TriadNoise& t) {
  ordered_json j;
  j["magnitude_mean"] = t.magnitude_mean;
  ordered_json axes = ordered_json::array();
  for (const auto& a : t.axes) {
    ordered_json aj;
    aj["name"] = a.name;
    aj["mean"] = a.mean;
    aj["sigma"] = a.sigma;
    aj["sigma_ci95"] = {a.sigma_lo95, a.sigma_hi95};
    aj["anderson_darling"] = {{"a2", a.ad.a2},
                              {"a2_star", a.ad.a2_star},
                              {"critical_5pct", a.ad.critical_5pct},
                              {"p_value", a.ad.p_value},
                              {"normal_at_5pct", a.ad.normal_at_5pct}};
    ordered_json al = ordered_json::array();
    for (const auto& p : a.allan) al.push_back({{"tau_s", p.tau_s}, {"m", p.m}, {"adev", p.adev}, {"terms", p.terms}});
    aj["allan"] = al;
    ordered_json fl;
    fl["low_frequency"] = a.floor.low_frequency;
    fl["white_until_s"] = a.floor.white_until_s ? ordered_json(*a.floor.white_until_s) : ordered_json(nullptr);
    fl["departs_at_s"] = a.floor.departs_at_s ? ordered_json(*a.floor.departs_at_s) : ordered_json(nullptr);
    fl["min_adev"] = a.floor.min_adev;
    fl["min_tau_s"] = a.floor.min_tau_s;
    aj["allan_floor"] = fl;
    axes.push_back(aj);
  }
  j["axes"] = axes;
  j["sigma"] = {t.axes[0].sigma, t.axes[1].sigma, t.axes[2].sigma};
  j["mean"] = {t.axes[0].mean, t.axes[1].mean, t.axes[2].mean};
  j["correlation"] = t.correlation;
  j["spread"] = {{"max_over_min_minus_1", t.spread_ratio}, {"max_dev_from_mean_pct", t.spread_pct}};
  ordered_json sw = ordered_json::array();
  for (const auto& p : t.sweep) sw.push_back({{"average", p.average}, {"frames", p.frames}, {"sigma", p.sigma}});
  j["sweep"] = sw;
  return j;
}
}  // namespace

void write_noise_json(std::ostream& out, const NoiseReport& r) {
  ordered_json j;
  j["schema"] = kSchema;
  j["version"] = kVersion;
  j["source"] = r.source;
  j["samples"] = r.samples;
  j["period_s"] = r.period_s;
  j["period_from"] = r.period_from;
  j["normalization"] = kNormalization;
  j["average"] = r.average;
  j["frames"] = r.frames;
  j["accelerometer"] = triad_json(r.accel);
  if (r.mag) j["magnetometer"] = triad_json(*r.mag);
  out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

void write_noise_file(const std::string& path, const NoiseReport& report) {
  std::ostringstream text;
  write_noise_json(text, report);
  AtomicOutput out(path);
  out.stream() << text.str();
  out.commit();
}

void write_noise_file(const std::string& path, const NoiseReport& report, OutputScope& outputs) {
  std::ostringstream text;
  write_noise_json(text, report);
  AtomicOutput out(path, outputs);
  out.stream() << text.str();
  out.commit();
}

namespace {

AxisNoise axis_from_json(const JsonField& f) {
  AxisNoise a;
  a.name = f["name"].text();
  a.mean = f["mean"].number();
  a.sigma = f["sigma"].number();
  const auto ci = f["sigma_ci95"];
  ci.array_size(2, 2);
  a.sigma_lo95 = ci[std::size_t{0}].number();
  a.sigma_hi95 = ci[1].number();
  const auto ad = f["anderson_darling"];
  a.ad.a2 = ad["a2"].number();
  a.ad.a2_star = ad["a2_star"].number();
  a.ad.critical_5pct = ad["critical_5pct"].number();
  a.ad.p_value = ad["p_value"].number();
  a.ad.normal_at_5pct = ad["normal_at_5pct"].boolean();
  const auto allan = f["allan"];
  const std::size_t n = allan.array_size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = allan[k];
    a.allan.push_back({p["tau_s"].number(), p["m"].count(), p["adev"].number(), p["terms"].count()});
  }
  const auto fl = f["allan_floor"];
  a.floor.low_frequency = fl["low_frequency"].boolean();
  a.floor.white_until_s = fl["white_until_s"].number_or_null();
  a.floor.departs_at_s = fl["departs_at_s"].number_or_null();
  a.floor.min_adev = fl["min_adev"].number();
  a.floor.min_tau_s = fl["min_tau_s"].number();
  return a;
}

// The triad's `sigma` and `mean` repeat its axes' values: they must agree.
void check_repeat(const JsonField& f, const std::array<double, 3>& v, const TriadNoise& t, double AxisNoise::*field,
                  const char* name) {
  for (std::size_t a = 0; a < 3; ++a)
    if (v[a] != t.axes[a].*field)
      f[a].fail(fmt::format("{} differs from axes[{}].{} {}", v[a], a, name, t.axes[a].*field));
}

TriadNoise triad_from_json(const JsonField& f) {
  TriadNoise t;
  t.magnitude_mean = f["magnitude_mean"].number();
  const auto axes = f["axes"];
  axes.array_size(3, 3);
  for (std::size_t a = 0; a < 3; ++a) t.axes[a] = axis_from_json(axes[a]);
  check_repeat(f["sigma"], f["sigma"].triple(), t, &AxisNoise::sigma, "sigma");
  check_repeat(f["mean"], f["mean"].triple(), t, &AxisNoise::mean, "mean");
  const auto corr = f["correlation"];
  corr.array_size(3, 3);
  for (std::size_t a = 0; a < 3; ++a) t.correlation[a] = corr[a].triple();
  const auto spread = f["spread"];
  t.spread_ratio = spread["max_over_min_minus_1"].number();
  t.spread_pct = spread["max_dev_from_mean_pct"].number();
  // The sweep: N = 1 first and N increasing (plumb noise writes N = 1, 2, 5,
  // ...), each sigma in the noise sd's range as the axes' are.
  const auto sweep = f["sweep"];
  const std::size_t n = sweep.array_size(1);
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = sweep[k];
    SweepPoint point{p["average"].count(), p["frames"].count(), p["sigma"].triple()};
    if (point.frames < min_noise_frames)
      p["frames"].fail(
          fmt::format("a sweep point is the sd of at least {} frames, got {}", min_noise_frames, point.frames));
    if (k == 0 && point.average != 1)
      p["average"].fail(fmt::format("the sweep starts at N = 1, got {}", point.average));
    if (k > 0 && !(point.average > t.sweep.back().average))
      p["average"].fail(
          fmt::format("N = {} after N = {}: the sweep's N increase", point.average, t.sweep.back().average));
    for (std::size_t a = 0; a < 3; ++a)
      if (const std::string problem = noise_sd_problem(point.sigma[a]); !problem.empty())
        p["sigma"][a].fail("the noise sd " + problem);
    t.sweep.push_back(point);
  }
  // The axes' sds in the range plumb model and limits take: a bad one is this
  // file's error, not an option's.
  for (std::size_t a = 0; a < 3; ++a)
    if (const std::string problem = noise_sd_problem(t.axes[a].sigma); !problem.empty())
      axes[a]["sigma"].fail("the noise sd " + problem);
  return t;
}

}  // namespace

NoiseReport noise_from_json(const std::string& text, const std::string& file) {
  const nlohmann::json doc = detail::parse_json(text, file);
  const JsonField root(doc, file);
  if (!doc.is_object()) root.fail("not a NOISE.json document: the document is not a JSON object");
  const std::string schema = root["schema"].text();
  if (schema != kSchema) root["schema"].fail(fmt::format("expected \"{}\", got \"{}\"", kSchema, schema));
  const long long version = root["version"].integer();
  if (version != kVersion)
    root["version"].fail(fmt::format("this plumb reads version {}, the file is version {}", kVersion, version));
  NoiseReport r;
  r.source = root["source"].text();
  r.samples = root["samples"].count();
  r.period_s = root["period_s"].number();
  if (const std::string problem = sample_period_problem(r.period_s); !problem.empty())
    root["period_s"].fail("the sample period " + problem);
  r.period_from = root["period_from"].text();
  if (r.period_from != "t column" && r.period_from != "option" && r.period_from != "default")
    root["period_from"].fail(
        fmt::format("expected \"t column\", \"option\" or \"default\", got \"{}\"", r.period_from));
  if (const std::string n = root["normalization"].text(); n != kNormalization)
    root["normalization"].fail(fmt::format("expected \"{}\", got \"{}\"", kNormalization, n));
  r.average = root["average"].count();
  if (r.average < 1) root["average"].fail("the samples per frame must be at least 1, got 0");
  r.frames = root["frames"].count();
  r.accel = triad_from_json(root["accelerometer"]);
  if (const auto mag = root.find("magnetometer")) r.mag = triad_from_json(*mag);
  return r;
}

NoiseReport read_noise_file(const std::string& path) {
  return naming_input_on_bad_alloc(path, [&] { return noise_from_json(read_whole(path), path); });
}

NoiseSummary parse_noise_json(std::istream& in, const std::string& name) {
  return naming_input_on_bad_alloc(name, [&] { return noise_summary(noise_from_json(read_whole(in, name), name)); });
}

NoiseSummary read_noise_json(const std::string& path) { return noise_summary(read_noise_file(path)); }

}  // namespace plumb
