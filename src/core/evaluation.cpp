// Validation on check positions; see plumb/core/evaluation.hpp.
#include "plumb/core/evaluation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/core/noise_model.hpp>
#include <plumb/core/uncertainty.hpp>

namespace plumb {

namespace {

double mean_abs_normal_factor() { return std::sqrt(2.0 / std::numbers::pi); }

}  // namespace

AveragedSigma sigma_for_average(const TriadNoise& triad, std::size_t n, const std::string& file) {
  if (n == 0) throw ParameterError("n", "the number of raw samples averaged must be at least 1, got 0");
  std::vector<SweepPoint> sweep = triad.sweep;
  if (sweep.empty()) throw DataError(file, 0, "the noise record has no averaging sweep");
  std::sort(sweep.begin(), sweep.end(), [](const auto& a, const auto& b) { return a.average < b.average; });
  const auto vec = [](const std::array<double, 3>& s) { return Vec3<double>{s[0], s[1], s[2]}; };
  const auto white = [&](const SweepPoint& p) {
    const double f = std::sqrt(static_cast<double>(p.average) / static_cast<double>(n));
    return AveragedSigma{Vec3<double>{p.sigma[0] * f, p.sigma[1] * f, p.sigma[2] * f},
                         fmt::format("white-noise extrapolation from N = {}", p.average)};
  };
  if (n < sweep.front().average) return white(sweep.front());
  if (n > sweep.back().average) return white(sweep.back());
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    if (sweep[k].average == n) return {vec(sweep[k].sigma), "sweep"};
    if (sweep[k].average > n) {
      const SweepPoint &a = sweep[k - 1], &b = sweep[k];
      const double t = std::log(double(n) / double(a.average)) / std::log(double(b.average) / double(a.average));
      std::array<double, 3> s{};
      for (int i = 0; i < 3; ++i)
        s[i] = std::exp(std::log(a.sigma[i]) + t * (std::log(b.sigma[i]) - std::log(a.sigma[i])));
      return {vec(s), fmt::format("interpolated in the sweep between N = {} and {}", a.average, b.average)};
    }
  }
  return white(sweep.back());  // not reached
}

namespace {

/// The sigma of each position's mean reading, and a note on how it was found.
struct PositionSigma {
  std::vector<Vec3<double>> accel;
  std::vector<std::optional<Vec3<double>>> mag;
  std::vector<std::size_t> samples;
  std::string note;
};

/// The sigma given for every position's mean reading.
PositionSigma given_sigmas(const std::vector<CheckPosition>& checks, const CheckNoiseModel& noise) {
  PositionSigma out;
  out.accel.assign(checks.size(), *noise.sigma);
  out.mag.assign(checks.size(), noise.mag_sigma);
  out.samples.assign(checks.size(), 0);
  out.note = fmt::format("sigma given for the check positions' mean readings: {:.4g}, {:.4g}, {:.4g}{}", noise.sigma->x,
                         noise.sigma->y, noise.sigma->z, noise.mag_sigma ? "" : "; magnetometer noise-free");
  return out;
}

/// Raw samples averaged into each row of the check file, and how that was found.
struct RowSamples {
  std::size_t n = 0;
  std::string how;
};

RowSamples row_samples_of(const std::vector<CheckPosition>& checks, const CheckNoiseModel& noise,
                          const NoiseReport& rec) {
  if (noise.row_samples) {
    if (*noise.row_samples == 0) throw ParameterError("row_samples", "raw samples per row must be at least 1, got 0");
    return {*noise.row_samples, "given"};
  }
  if (!checks.empty() && checks.front().row_step_s && *checks.front().row_step_s > 0) {
    const double step = *checks.front().row_step_s;
    return {std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(step / rec.period_s))),
            fmt::format("row step {:.6g} s / record period {:.6g} s", step, rec.period_s)};
  }
  return {rec.average, fmt::format("assumed frames of the record's N = {} (no t column)", rec.average)};
}

/// The sigma of each position's mean reading from the noise record's sweep.
PositionSigma record_sigmas(const std::vector<CheckPosition>& checks, const CheckNoiseModel& noise,
                            const std::string& file) {
  PositionSigma out;
  const NoiseReport& rec = *noise.record;
  // (not a structured binding: the lambda below takes row_how, and Clang
  // 14 captures no structured binding)
  const RowSamples samples = row_samples_of(checks, noise, rec);
  const std::size_t row_samples = samples.n;
  const std::string& row_how = samples.how;
  // A position's mean of n raw samples whose sd falls outside the noise sd's
  // range (or n beyond 64 bits): the option's error when --row-samples set
  // row_samples, else the check file's (its rows' time step).
  const auto refuse_row_samples = [&](const std::string& what) {
    if (noise.row_samples) throw ParameterError("row_samples", what);
    throw DataError(file, 0, what + " (" + row_how + ")");
  };
  std::map<std::size_t, std::pair<AveragedSigma, std::optional<AveragedSigma>>> cache;
  for (const auto& c : checks) {
    const std::size_t rows = std::max<std::size_t>(1, c.rows);
    if (row_samples > SIZE_MAX / rows)
      refuse_row_samples(
          fmt::format("{} raw samples per check row x {} rows of a position is beyond 64 bits", row_samples, rows));
    const std::size_t n = rows * row_samples;
    auto it = cache.find(n);
    if (it == cache.end()) {
      std::optional<AveragedSigma> m;
      if (rec.mag) m = sigma_for_average(*rec.mag, n, file);
      it = cache.emplace(n, std::make_pair(sigma_for_average(rec.accel, n, file), m)).first;
      for (const AveragedSigma* s : {&it->second.first, it->second.second ? &*it->second.second : nullptr})
        if (s)
          for (double v : {s->sigma.x, s->sigma.y, s->sigma.z})
            if (const std::string problem = noise_sd_problem(v); !problem.empty())
              refuse_row_samples(
                  fmt::format("{} raw samples per check row x {} rows make the sd of a position's "
                              "mean {:.3g}: the noise sd {}",
                              row_samples, rows, v, problem));
    }
    out.accel.push_back(it->second.first.sigma);
    out.mag.push_back(it->second.second ? std::optional<Vec3<double>>(it->second.second->sigma) : std::nullopt);
    out.samples.push_back(n);
  }
  std::string per_n;
  for (const auto& [n, s] : cache)
    per_n += fmt::format("{}N = {} ({} rows x {}): sigma {:.4g}, {:.4g}, {:.4g} ({})", per_n.empty() ? "" : "; ", n,
                         n / row_samples, row_samples, s.first.sigma.x, s.first.sigma.y, s.first.sigma.z, s.first.how);
  out.note = fmt::format("noise record {}: raw samples per check row {} ({}); {}{}", rec.source, row_samples, row_how,
                         per_n, rec.mag ? "" : "; magnetometer noise-free (the record has none)");
  return out;
}

PositionSigma position_sigmas(const std::vector<CheckPosition>& checks, const CheckNoiseModel& noise,
                              const std::string& file) {
  if (noise.sigma.has_value() == noise.record.has_value())
    throw ParameterError("noise", "give exactly one of a sigma and a noise record for the noise limit");
  return noise.sigma ? given_sigmas(checks, noise) : record_sigmas(checks, noise, file);
}

ErrorStats stats_of(const std::vector<double>& abs_values) {
  ErrorStats s;
  for (double v : abs_values) {
    s.mean += v;
    s.max = std::max(s.max, v);
  }
  if (!abs_values.empty()) s.mean /= static_cast<double>(abs_values.size());
  return s;
}

/// Below this a limit is the rounding of a noise-free reading, deg: no ratio to it.
constexpr double kRoundingLimitDeg = 1e-9;

std::optional<double> ratio(double corrected_mean, const std::optional<double>& limit) {
  if (!limit || !(*limit > kRoundingLimitDeg)) return std::nullopt;
  return corrected_mean / *limit;
}

}  // namespace

Evaluation evaluate_checks(const std::vector<CheckPosition>& checks, const Corrector& corrector,
                           const std::string& file, const std::optional<CheckNoiseModel>& noise) {
  return evaluate_checks(checks, {NamedCorrector{method_name(corrector.options().method), &corrector}}, file, noise);
}

MethodEvaluation evaluate_methods(const CalibrationTable& table, const std::vector<InterpolationMethod>& which,
                                  const std::vector<CheckPosition>& checks, const MethodEvaluationOptions& options) {
  MethodEvaluation out;
  std::vector<Corrector> correctors;
  correctors.reserve(which.size());
  for (std::size_t k = 0; k < which.size(); ++k) {
    try {
      correctors.emplace_back(table, CorrectorOptions{which[k], options.below, std::nullopt}, options.table_file);
    } catch (const DataError& e) {
      if (k == 0 || !options.skip_unbuildable) throw;
      out.not_built.push_back({method_name(which[k]), e.message()});
    }
  }
  std::vector<NamedCorrector> named;
  for (const Corrector& c : correctors) named.push_back({method_name(c.options().method), &c});
  out.evaluation = evaluate_checks(checks, named, options.check_file, options.noise);
  return out;
}

namespace {

// The steps of evaluate_checks: each position corrected by every method,
// its noise limits, the bands and their statistics.

/// One method's correction of a check position, or the DataError of a
/// reading without direction, toolface or azimuth.
CorrectedReading checked_correction(const Corrector& corrector, const CheckPosition& c, const std::string& file) {
  auto corr = corrector.correct_reading(c.G, c.B);
  if (!corr)
    throw DataError(file, c.line, fmt::format("check station '{}': gravity reading has no direction", c.station));
  const StationAngles<double>& s = corr->angles;
  if (!s.tf_rad)
    throw DataError(file, c.line, fmt::format("check station '{}' has no toolface (vertical reading)", c.station));
  if (!s.azi_rad)
    throw DataError(file, c.line,
                    fmt::format("check station '{}' has no azimuth (no magnetic field reading, or no horizontal "
                                "part of it)",
                                c.station));
  return *corr;
}

/// A position's raw angles (those of the first method's correction: the
/// same reading) against its set values.
void set_raw_angles(CheckResult& r, const CheckPosition& c, const StationAngles<double>& s) {
  r.station = c.station;
  r.inc_deg = rad_to_deg(s.inc_rad);
  r.set_inc_deg = c.set_inc_deg;
  r.set_tf_deg = c.set_tf_deg;
  r.set_azi_deg = c.set_azi_deg;
  r.tf_deg = rad_to_deg(*s.tf_rad);
  r.azi_deg = rad_to_deg(*s.azi_rad);
  r.dinc_raw_deg = r.inc_deg - c.set_inc_deg;
  r.dtf_raw_deg = wrap_180(r.tf_deg - c.set_tf_deg);
  r.dazi_raw_deg = wrap_180(r.azi_deg - c.set_azi_deg);
}

/// One method's corrected angles against the set values.
MethodResult method_result(const CorrectedReading& corr, const CheckPosition& c, double raw_azi_deg) {
  MethodResult m;
  m.inc_corr_deg = rad_to_deg(corr.inc_corr_rad);
  m.dinc_corr_deg = m.inc_corr_deg - c.set_inc_deg;
  m.tf_corr_deg = rad_to_deg(*corr.tf_corr_rad);
  // Eq. (3) may lose the azimuth at the corrected toolface alone (the field's
  // horizontal part vanishes there): the raw azimuth then stands.
  m.azi_corr_deg = corr.azi_corr_rad ? rad_to_deg(*corr.azi_corr_rad) : raw_azi_deg;
  m.dtf_corr_deg = wrap_180(m.tf_corr_deg - c.set_tf_deg);
  m.dazi_corr_deg = wrap_180(m.azi_corr_deg - c.set_azi_deg);
  m.flags = corr.flags;
  return m;
}

/// A position corrected by every corrector, in their order; with `noise`
/// (the position's mean reading's) each correction's total standard
/// uncertainty too (plumb/core/uncertainty.hpp).
CheckResult correct_position(const CheckPosition& c, const std::vector<NamedCorrector>& correctors,
                             const std::string& file, const std::optional<ReadingNoise>& noise) {
  CheckResult r;
  for (std::size_t mi = 0; mi < correctors.size(); ++mi) {
    const CorrectedReading corr = checked_correction(*correctors[mi].corrector, c, file);
    if (mi == 0) set_raw_angles(r, c, corr.angles);
    MethodResult m = method_result(corr, c, r.azi_deg);
    if (noise)
      if (const auto u = corrected_uncertainty(*correctors[mi].corrector, corr, c.G, c.B, *noise)) {
        m.inc_corr_sd_deg = rad_to_deg(u->inc.total_rad);
        if (u->tf) m.tf_corr_sd_deg = rad_to_deg(u->tf->total_rad);
        if (u->azi) m.azi_corr_sd_deg = rad_to_deg(u->azi->total_rad);
      }
    r.methods.push_back(m);
  }
  return r;
}

/// The noise limit from the clean reading: noisy minus noise-free angles.
void add_clean_limit(CheckResult& r, const CheckPosition& c, const std::string& file) {
  const auto s = station_angles(*c.G_clean, std::optional<Vec3<double>>(*c.B_clean));
  if (!s || !s->tf_rad || !s->azi_rad)
    throw DataError(file, c.line,
                    fmt::format("check station '{}': the clean reading has no toolface or azimuth", c.station));
  r.dinc_clean_deg = r.inc_deg - rad_to_deg(s->inc_rad);
  r.dtf_clean_deg = wrap_180(r.tf_deg - rad_to_deg(*s->tf_rad));
  r.dazi_clean_deg = wrap_180(r.azi_deg - rad_to_deg(*s->azi_rad));
}

/// The noise limit from the model, at the position's measured (noise-free
/// estimate) inclination, toolface, azimuth and dip; position `ci` of `sig`.
void add_model_limit(CheckResult& r, const CheckPosition& c, const PositionSigma& sig, std::size_t ci,
                     const CheckNoiseModel& noise) {
  const auto g = normalized(c.G);
  const auto s = station_angles(c.G, std::optional<Vec3<double>>(c.B));
  const Vec3<double>& sa = sig.accel[ci];
  // Toolface = atan2(x, y): u = y (sd sy), v = x (sd sx).
  const AngleSpread tf = projected_normal_spread(g->y, g->x, sa.y, sa.x);
  r.tf_limit_model_deg = rad_to_deg(tf.mean_abs_rad);
  r.inc_limit_model_deg = rad_to_deg(first_order_sigma_inc_rad(sa, s->inc_rad, *s->tf_rad)) * mean_abs_normal_factor();
  ModelOptions mo;
  mo.sigma = sa;
  mo.mag_sigma = sig.mag[ci];
  mo.samples = noise.mc_samples;
  mo.seed = noise.seed;
  mo.threads = 1;
  mo.azi_deg = rad_to_deg(*s->azi_rad);
  mo.dip_deg = rad_to_deg(*s->dip_rad);
  const ModelRow row = monte_carlo_point(mo, s->inc_rad, *s->tf_rad, ci);
  r.azi_limit_model_deg = rad_to_deg(row.sigma_azi_rad) * mean_abs_normal_factor();
  r.samples = sig.samples[ci];
}

/// A band's name ("tilt N", or empty for an inclination range) and its positions.
using BandGroup = std::pair<std::string, std::vector<std::size_t>>;

/// The bands: by `tilt` when every position has one, else a new band where
/// the inclination falls below the band's first by more than 25 %; each
/// band's positions and the bands in descending inclination.
std::vector<BandGroup> band_groups(const std::vector<CheckResult>& positions,
                                   const std::vector<std::optional<long long>>& tilt_of) {
  std::vector<std::size_t> order(positions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return positions[a].inc_deg > positions[b].inc_deg; });
  std::vector<BandGroup> groups;
  const bool by_tilt =
      !positions.empty() && std::all_of(tilt_of.begin(), tilt_of.end(), [](auto& t) { return t.has_value(); });
  if (by_tilt) {
    std::map<long long, std::vector<std::size_t>> m;
    for (std::size_t i : order) m[*tilt_of[i]].push_back(i);
    for (auto& [t, v] : m) groups.push_back({fmt::format("tilt {}", t), v});
    std::sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) {
      return positions[a.second.front()].inc_deg > positions[b.second.front()].inc_deg;
    });
  } else {
    for (std::size_t i : order) {
      if (groups.empty() || positions[groups.back().second.front()].inc_deg > 1.25 * positions[i].inc_deg)
        groups.push_back({"", {}});
      groups.back().second.push_back(i);
    }
  }
  return groups;
}

/// A band's raw errors, inclination and noise limits (no method yet);
/// `with_model`: the positions have the model's limit.
BandStats raw_band(const std::vector<CheckResult>& positions, const BandGroup& group, bool has_clean, bool with_model) {
  const auto& [name, idx] = group;
  BandStats b;
  b.n = idx.size();
  double lo = 1e300, hi = 0;
  std::vector<double> inc_raw, tf_raw, azi_raw, inc_clean, tf_clean, azi_clean, inc_model, tf_model, azi_model;
  for (std::size_t i : idx) {
    const auto& r = positions[i];
    b.inc_mean_deg += r.inc_deg;
    lo = std::min(lo, r.inc_deg);
    hi = std::max(hi, r.inc_deg);
    inc_raw.push_back(std::abs(r.dinc_raw_deg));
    tf_raw.push_back(std::abs(r.dtf_raw_deg));
    azi_raw.push_back(std::abs(r.dazi_raw_deg));
    if (r.dtf_clean_deg) {
      inc_clean.push_back(std::abs(*r.dinc_clean_deg));
      tf_clean.push_back(std::abs(*r.dtf_clean_deg));
      azi_clean.push_back(std::abs(*r.dazi_clean_deg));
    }
    if (r.tf_limit_model_deg) {
      inc_model.push_back(*r.inc_limit_model_deg);
      tf_model.push_back(*r.tf_limit_model_deg);
      azi_model.push_back(*r.azi_limit_model_deg);
    }
  }
  b.inc_mean_deg /= static_cast<double>(b.n);
  const ErrorStats ir = stats_of(inc_raw), tr = stats_of(tf_raw), ar = stats_of(azi_raw);
  b.inc_raw_mean = ir.mean;
  b.inc_raw_max = ir.max;
  b.tf_raw_mean = tr.mean;
  b.tf_raw_max = tr.max;
  b.azi_raw_mean = ar.mean;
  b.azi_raw_max = ar.max;
  if (has_clean) {
    b.inc_limit_clean = stats_of(inc_clean);
    b.inc_limit_mean = b.inc_limit_clean->mean;
    b.tf_limit_clean = stats_of(tf_clean);
    b.azi_limit_clean = stats_of(azi_clean);
    b.tf_limit_mean = b.tf_limit_clean->mean;
    b.azi_limit_mean = b.azi_limit_clean->mean;
  }
  if (with_model) {
    b.inc_limit_model_mean = stats_of(inc_model).mean;
    b.tf_limit_model_mean = stats_of(tf_model).mean;
    b.azi_limit_model_mean = stats_of(azi_model).mean;
    if (!has_clean) {
      b.inc_limit_mean = b.inc_limit_model_mean;
      b.tf_limit_mean = b.tf_limit_model_mean;
      b.azi_limit_mean = b.azi_limit_model_mean;
    }
  }
  b.band = name.empty() ? fmt::format("{:.3g}-{:.3g} deg", lo, hi) : name;
  return b;
}

/// Method `mi` (named `method`) in band `b` of the positions `idx`.
MethodBand method_band(const std::vector<CheckResult>& positions, const std::vector<std::size_t>& idx, std::size_t mi,
                       const std::string& method, const BandStats& b) {
  std::vector<double> inc, tf, azi;
  for (std::size_t i : idx) {
    inc.push_back(std::abs(positions[i].methods[mi].dinc_corr_deg));
    tf.push_back(std::abs(positions[i].methods[mi].dtf_corr_deg));
    azi.push_back(std::abs(positions[i].methods[mi].dazi_corr_deg));
  }
  MethodBand mb;
  mb.method = method;
  mb.inc = stats_of(inc);
  mb.tf = stats_of(tf);
  mb.azi = stats_of(azi);
  mb.inc_ratio = mb.inc.mean > 0 ? b.inc_raw_mean / mb.inc.mean : 0;
  mb.tf_ratio = mb.tf.mean > 0 ? b.tf_raw_mean / mb.tf.mean : 0;
  mb.azi_ratio = mb.azi.mean > 0 ? b.azi_raw_mean / mb.azi.mean : 0;
  mb.inc_to_limit = ratio(mb.inc.mean, b.inc_limit_mean);
  mb.tf_to_limit = ratio(mb.tf.mean, b.tf_limit_mean);
  mb.azi_to_limit = ratio(mb.azi.mean, b.azi_limit_mean);
  // The uncertainties' coverage, where every position of the band has one.
  for (const EvaluatedAngle& a : evaluated_angles) {
    std::size_t within = 0, with_sd = 0;
    for (std::size_t i : idx) {
      const MethodResult& m = positions[i].methods[mi];
      if (!(m.*a.corr_sd_deg)) continue;
      ++with_sd;
      within += std::abs(m.*a.d_corr_deg) <= *(m.*a.corr_sd_deg);
    }
    if (with_sd == idx.size() && with_sd > 0)
      mb.*a.sd_coverage = static_cast<double>(within) / static_cast<double>(with_sd);
  }
  return mb;
}

}  // namespace

Evaluation evaluate_checks(const std::vector<CheckPosition>& checks, const std::vector<NamedCorrector>& correctors,
                           const std::string& file, const std::optional<CheckNoiseModel>& noise) {
  if (correctors.empty() ||
      std::any_of(correctors.begin(), correctors.end(), [](const NamedCorrector& c) { return c.corrector == nullptr; }))
    throw ParameterError("correctors", "the evaluation needs at least one corrector, and no empty one");
  Evaluation ev;
  for (const auto& c : correctors) ev.methods.push_back(c.method);
  ev.has_clean = !checks.empty() && std::all_of(checks.begin(), checks.end(), [](const CheckPosition& c) {
    return c.G_clean.has_value() && c.B_clean.has_value();
  });
  std::optional<PositionSigma> sig;
  if (noise) {
    sig = position_sigmas(checks, *noise, file);
    ev.noise_model_note = sig->note;
  }
  std::vector<std::optional<long long>> tilt_of;
  for (std::size_t ci = 0; ci < checks.size(); ++ci) {
    const CheckPosition& c = checks[ci];
    CheckResult r =
        correct_position(c, correctors, file,
                         sig ? std::optional<ReadingNoise>(ReadingNoise{sig->accel[ci], sig->mag[ci]}) : std::nullopt);
    if (ev.has_clean) add_clean_limit(r, c, file);
    if (sig) add_model_limit(r, c, *sig, ci, *noise);
    ev.positions.push_back(std::move(r));
    tilt_of.push_back(c.tilt);
  }
  for (const BandGroup& group : band_groups(ev.positions, tilt_of)) {
    BandStats b = raw_band(ev.positions, group, ev.has_clean, sig.has_value());
    for (std::size_t mi = 0; mi < correctors.size(); ++mi)
      b.methods.push_back(method_band(ev.positions, group.second, mi, ev.methods[mi], b));
    ev.bands.push_back(std::move(b));
  }
  return ev;
}

void apply_base(const BaseCalibration& base, std::vector<CheckPosition>& positions) {
  for (auto& c : positions) {
    c.G = base.apply_gravity(c.G);
    c.B = base.apply_magnetic(c.B);
    if (c.G_clean) c.G_clean = base.apply_gravity(*c.G_clean);
    if (c.B_clean) c.B_clean = base.apply_magnetic(*c.B_clean);
  }
}

}  // namespace plumb
