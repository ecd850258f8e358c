// Stationary-record noise statistics; see plumb/core/noise.hpp and docs/noise.md.
#include "plumb/core/noise.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/statistics/anderson_darling.hpp>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <plumb/core/error.hpp>
#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>

namespace plumb {

namespace {

constexpr std::size_t min_frames = min_noise_frames;
constexpr double floor_excess = 0.25;  ///< departure from the white line counted as a floor

double mean_of(std::span<const double> v) {
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}

double sd_of(std::span<const double> v, double mean) {
  double s = 0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / double(v.size() - 1));
}

std::vector<double> frames_of(const std::vector<double>& v, std::size_t n) {
  std::vector<double> f;
  f.reserve(v.size() / n);
  for (std::size_t i = 0; i + n <= v.size(); i += n) {
    double s = 0;
    for (std::size_t k = i; k < i + n; ++k) s += v[k];
    f.push_back(s / double(n));
  }
  return f;
}

}  // namespace

AndersonDarling anderson_darling_normal(std::span<const double> values) {
  const std::size_t n = values.size();
  if (n < min_frames) throw std::invalid_argument("Anderson-Darling needs at least 8 values");
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const double mu = mean_of(v);
  const double sd = sd_of(v, mu);
  if (!(sd > 0)) throw std::invalid_argument("Anderson-Darling: the values have zero variance");
  AndersonDarling r;
  r.a2 = boost::math::statistics::anderson_darling_normality_statistic(v, mu, sd);
  const double dn = double(n);
  r.a2_star = r.a2 * (1 + 0.75 / dn + 2.25 / (dn * dn));  // Stephens 1974, case 3
  const double a = r.a2_star;
  // D'Agostino & Stephens 1986, Table 4.9 (case 3).
  if (a >= 0.6)
    r.p_value = std::exp(1.2937 - 5.709 * a + 0.0186 * a * a);
  else if (a >= 0.34)
    r.p_value = std::exp(0.9177 - 4.279 * a - 1.38 * a * a);
  else if (a >= 0.2)
    r.p_value = 1 - std::exp(-8.318 + 42.796 * a - 59.938 * a * a);
  else
    r.p_value = 1 - std::exp(-13.436 + 101.14 * a - 223.73 * a * a);
  r.p_value = std::clamp(r.p_value, 0.0, 1.0);
  r.normal_at_5pct = a < r.critical_5pct;
  return r;
}

std::vector<AllanPoint> overlapping_adev(std::span<const double> y, double tau0_s) {
  const std::size_t M = y.size();
  std::vector<AllanPoint> out;
  if (M < 3) return out;
  // Phase x_k = sum_{i<k} (y_i - mean) (tau0 factored out), k = 0..M.
  const double mu = mean_of(y);
  std::vector<double> x(M + 1, 0.0);
  for (std::size_t k = 0; k < M; ++k) x[k + 1] = x[k] + (y[k] - mu);
  for (std::size_t m = 1; M >= 2 * m + 1; m *= 2) {
    // sigma^2(m tau0) = sum_j (x_{j+2m} - 2 x_{j+m} + x_j)^2 / (2 m^2 (M - 2m + 1)), j = 0..M-2m
    const std::size_t terms = M - 2 * m + 1;
    double s = 0;
    for (std::size_t j = 0; j < terms; ++j) {
      const double d = x[j + 2 * m] - 2 * x[j + m] + x[j];
      s += d * d;
    }
    const double dm = double(m);
    out.push_back({dm * tau0_s, m, std::sqrt(s / (2 * dm * dm * double(terms))), terms});
  }
  return out;
}

AllanFloor allan_floor(std::span<const AllanPoint> curve) {
  AllanFloor f;
  if (curve.empty()) return f;
  f.min_adev = curve[0].adev;
  f.min_tau_s = curve[0].tau_s;
  for (const auto& p : curve) {
    if (p.adev < f.min_adev) {
      f.min_adev = p.adev;
      f.min_tau_s = p.tau_s;
    }
  }
  const AllanPoint& first = curve[0];
  for (std::size_t k = 1; k < curve.size(); ++k) {
    const AllanPoint& p = curve[k];
    const double white = first.adev * std::sqrt(first.tau_s / p.tau_s);
    // Standard error of an overlapping ADEV with white noise: about
    // 1 / sqrt(2 edf), edf ~ 3 (M - 1) / (2 m) (NIST SP 1065 sec. 5.3).
    const double edf = 1.5 * double(p.terms + 2 * p.m - 2) / double(p.m);
    const double se = 1 / std::sqrt(2 * std::max(edf, 1.0));
    if (p.adev > white * (1 + std::max(floor_excess, 3 * se))) {
      f.low_frequency = true;
      f.white_until_s = curve[k - 1].tau_s;
      f.departs_at_s = p.tau_s;
      break;
    }
  }
  return f;
}

TriadNoise analyze_triad(const std::array<std::vector<double>, 3>& v, std::size_t average, double tau0_s,
                         const std::array<std::string, 3>& names) {
  TriadNoise t;
  std::array<std::vector<double>, 3> frames;
  for (int a = 0; a < 3; ++a) {
    frames[a] = frames_of(v[a], average);
    AxisNoise& ax = t.axes[a];
    ax.name = names[a];
    ax.mean = mean_of(frames[a]);
    ax.sigma = sd_of(frames[a], ax.mean);
    const double dof = double(frames[a].size() - 1);
    boost::math::chi_squared_distribution<double> chi(dof);
    ax.sigma_lo95 = ax.sigma * std::sqrt(dof / boost::math::quantile(chi, 0.975));
    ax.sigma_hi95 = ax.sigma * std::sqrt(dof / boost::math::quantile(chi, 0.025));
    if (ax.sigma > 0) ax.ad = anderson_darling_normal(frames[a]);
    ax.allan = overlapping_adev(v[a], tau0_s);
    ax.floor = allan_floor(ax.allan);
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double s = 0;
      for (std::size_t k = 0; k < frames[a].size(); ++k)
        s += (frames[a][k] - t.axes[a].mean) * (frames[b][k] - t.axes[b].mean);
      const double den = t.axes[a].sigma * t.axes[b].sigma * double(frames[a].size() - 1);
      t.correlation[a][b] = a == b ? 1.0 : (den > 0 ? s / den : 0.0);
    }
  }
  const double smax = std::max({t.axes[0].sigma, t.axes[1].sigma, t.axes[2].sigma});
  const double smin = std::min({t.axes[0].sigma, t.axes[1].sigma, t.axes[2].sigma});
  const double smean = (t.axes[0].sigma + t.axes[1].sigma + t.axes[2].sigma) / 3;
  t.spread_ratio = smin > 0 ? smax / smin - 1 : 0;
  t.spread_pct = smean > 0 ? std::max(smax - smean, smean - smin) / smean * 100 : 0;
  // Sweep of N: 1, 2, 5 per decade while >= 8 frames remain.
  for (std::size_t decade = 1;; decade *= 10) {
    bool any = false;
    for (std::size_t k : {1, 2, 5}) {
      const std::size_t n = k * decade;
      if (v[0].size() / n < min_frames) break;
      any = true;
      SweepPoint p;
      p.average = n;
      for (int a = 0; a < 3; ++a) {
        const std::vector<double> f = frames_of(v[a], n);
        p.frames = f.size();
        p.sigma[a] = sd_of(f, mean_of(f));
      }
      t.sweep.push_back(p);
    }
    if (!any) break;
  }
  return t;
}

namespace {
std::array<std::vector<double>, 3> normalize_by_mean_magnitude(const std::array<std::vector<double>, 3>& v,
                                                               double& magnitude_mean) {
  const std::size_t n = v[0].size();
  // The mean of hypot() scaled by the largest magnitude: neither a squared
  // component (1e200) nor the sum of n magnitudes (1e306) overflows, and a
  // record of 1e-200 does not underflow to zero.
  std::vector<double> m(n);
  double largest = 0;
  for (std::size_t k = 0; k < n; ++k) largest = std::max(largest, m[k] = std::hypot(v[0][k], v[1][k], v[2][k]));
  double s = 0;
  if (largest > 0)
    for (std::size_t k = 0; k < n; ++k) s += m[k] / largest;
  magnitude_mean = largest * (s / double(n));
  std::array<std::vector<double>, 3> out;
  for (int a = 0; a < 3; ++a) {
    out[a].resize(n);
    for (std::size_t k = 0; k < n; ++k) out[a][k] = v[a][k] / magnitude_mean;
  }
  return out;
}
}  // namespace

namespace {
// A measured noise sd that plumb model and limits (and this file's reader)
// would refuse is refused here, naming the record: a noise-free record
// (simulate --ideal) shows no noise at all.
void check_measured_sd(const std::string& source, const TriadNoise& t) {
  for (const auto& axis : t.axes) {
    if (axis.sigma == 0)
      throw DataError(source, 0,
                      fmt::format("the record shows no noise: the sd of {} is 0 (a noise-free record has no noise to "
                                  "measure)",
                                  axis.name));
    if (const std::string problem = noise_sd_problem(axis.sigma); !problem.empty())
      throw DataError(source, 0, fmt::format("the noise sd of {} {}", axis.name, problem));
  }
  // The sweep too: evaluate interpolates it in log-log.
  for (const SweepPoint& p : t.sweep)
    for (std::size_t a = 0; a < 3; ++a)
      if (const std::string problem = noise_sd_problem(p.sigma[a]); !problem.empty())
        throw DataError(source, 0,
                        fmt::format("the noise sd of {} in frames of N = {} {}", t.axes[a].name, p.average, problem));
}
}  // namespace

NoiseReport analyze_noise(const StationaryRecord& rec, const NoiseOptions& o) {
  if (o.average < 1) throw ParameterError("average", "the number of samples per frame must be at least 1, got 0");
  NoiseReport r;
  r.source = rec.source;
  r.samples = rec.g[0].size();
  r.average = o.average;
  r.frames = r.samples / o.average;
  if (o.period_s) {
    if (const std::string problem = sample_period_problem(*o.period_s); !problem.empty())
      throw ParameterError("period_s", "the sample period " + problem);
    r.period_s = *o.period_s;
    r.period_from = "option";
  } else if (rec.period_s) {
    if (const std::string problem = sample_period_problem(*rec.period_s); !problem.empty())
      throw DataError(rec.source, 0, "column 't': the sample period (the median step) " + problem);
    r.period_s = *rec.period_s;
    r.period_from = "t column";
  } else {
    r.period_s = paper::sample_period_s;
    r.period_from = "default";
  }
  if (r.frames < min_frames)
    throw DataError(rec.source, 0,
                    "record too short: " + std::to_string(r.samples) + " samples make " + std::to_string(r.frames) +
                        " frames of " + std::to_string(o.average) +
                        " samples, at least 8 are needed (average fewer samples per frame)");
  double mag = 0;
  const auto g = normalize_by_mean_magnitude(rec.g, mag);
  r.accel = analyze_triad(g, o.average, r.period_s, {"gx", "gy", "gz"});
  r.accel.magnitude_mean = mag;
  check_measured_sd(rec.source, r.accel);
  if (rec.b) {
    double bmag = 0;
    const auto b = normalize_by_mean_magnitude(*rec.b, bmag);
    if (!(bmag > 0)) throw DataError(rec.source, 0, "magnetometer readings bx,by,bz are all zero");
    r.mag = analyze_triad(b, o.average, r.period_s, {"bx", "by", "bz"});
    r.mag->magnitude_mean = bmag;
    check_measured_sd(rec.source, *r.mag);
  }
  return r;
}

NoiseSummary noise_summary(const NoiseReport& r) {
  NoiseSummary s;
  s.sigma = {r.accel.axes[0].sigma, r.accel.axes[1].sigma, r.accel.axes[2].sigma};
  s.mean = {r.accel.axes[0].mean, r.accel.axes[1].mean, r.accel.axes[2].mean};
  s.average = r.average;
  if (r.mag) s.mag_sigma = Vec3<double>{r.mag->axes[0].sigma, r.mag->axes[1].sigma, r.mag->axes[2].sigma};
  s.source = r.source;
  return s;
}

void apply_base(const BaseCalibration& base, StationaryRecord& record) {
  auto& g = record.g;
  for (std::size_t i = 0; i < g[0].size(); ++i) {
    const auto v = base.apply_gravity({g[0][i], g[1][i], g[2][i]});
    g[0][i] = v.x;
    g[1][i] = v.y;
    g[2][i] = v.z;
  }
  if (!record.b) return;
  auto& b = *record.b;
  for (std::size_t i = 0; i < b[0].size(); ++i) {
    const auto v = base.apply_magnetic({b[0][i], b[1][i], b[2][i]});
    b[0][i] = v.x;
    b[1][i] = v.y;
    b[2][i] = v.z;
  }
}

}  // namespace plumb
