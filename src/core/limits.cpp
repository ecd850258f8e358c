#include "plumb/core/limits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/hermite.hpp>
#include <plumb/core/noise_model.hpp>
#include <plumb/core/residual_fit.hpp>

namespace plumb {

namespace {
// The start of the note of a table whose P_max never reaches 4 sigma_tf
// (limit_verdicts tells that case from P_max above it everywhere by it).
constexpr std::string_view never_meaningful_note = "P_max never reaches 4 sigma_tf";

std::vector<double> row_log_inc(const CalibrationTable& t) {
  std::vector<double> u;
  for (const auto& r : t.rows) u.push_back(std::log(r.inc_deg));
  return u;
}
std::vector<double> row_pmax(const CalibrationTable& t) {
  std::vector<double> p;
  for (const auto& r : t.rows) p.push_back(r.p_max_deg);
  return p;
}
}  // namespace

PmaxCurve::PmaxCurve(const CalibrationTable& table) : spline_(row_log_inc(table), row_pmax(table)) {
  const auto& r = table.rows;
  const double s0 = std::sin(deg_to_rad(r[0].inc_deg)), s1 = std::sin(deg_to_rad(r[1].inc_deg));
  c_ = (r[0].p_max_deg - r[1].p_max_deg) / (1.0 / s0 - 1.0 / s1);  // a + c/s0 = p0, a + c/s1 = p1
  a_ = r[0].p_max_deg - c_ / s0;
  u_low_ = std::log(r.front().inc_deg);
  u_high_ = std::log(r.back().inc_deg);
}

double PmaxCurve::operator()(double inc_deg) const {
  const double u = std::log(inc_deg);
  if (u >= u_high_) return 0.0;
  if (u >= u_low_) return spline_(u);
  return std::min(180.0, std::max(0.0, a_ + c_ / std::sin(deg_to_rad(inc_deg))));
}

double dead_zone_deg(double inc_accuracy_deg, double sigma_inc_deg) {
  return std::abs(inc_accuracy_deg) + 2.0 * sigma_inc_deg;
}

namespace {

// The inclinations where f changes sign on a log grid of kSteps from `from`
// to `top`, refined by bisection to 1e-6 relative: the first rise through 0
// (lower) and the first fall after it or after a start >= 0 (upper).
struct Crossings {
  std::optional<double> lower, upper;
  bool ok_at_floor = false, any_ok = false;
};

Crossings find_crossings(const std::function<double(double)>& f, double from, double top) {
  constexpr int kSteps = 400;
  const double l0 = std::log(from), l1 = std::log(top);
  auto bisect = [&](double lo, double hi) {
    const bool lo_sign = f(lo) >= 0;
    while (hi / lo - 1.0 > 1e-6) {
      const double mid = std::sqrt(lo * hi);
      ((f(mid) >= 0) == lo_sign ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
  };
  Crossings c;
  double prev = from;
  bool prev_ok = f(prev) >= 0;
  c.ok_at_floor = prev_ok;
  c.any_ok = prev_ok;
  for (int k = 1; k <= kSteps; ++k) {
    const double inc = std::exp(l0 + (l1 - l0) * k / kSteps);
    const bool ok = f(inc) >= 0;
    c.any_ok = c.any_ok || ok;
    if (ok && !prev_ok && !c.lower) c.lower = bisect(prev, inc);
    if (!ok && prev_ok && (c.lower || c.ok_at_floor) && !c.upper) c.upper = bisect(prev, inc);
    prev = inc;
    prev_ok = ok;
  }
  return c;
}

}  // namespace

void validate_inc_accuracy(double inc_accuracy_deg) {
  // At most 10 deg: a dead zone (eq. 7) wider than that leaves nothing of
  // the table's range (reference row at 16 deg) to correct.
  if (!(inc_accuracy_deg >= 0 && inc_accuracy_deg <= 10))
    throw ParameterError(
        "inc_accuracy_deg",
        fmt::format("the permitted inclination error must be in [0, 10] deg, got {}", inc_accuracy_deg));
}

LimitsResult method_limits(const CalibrationTable& table, double inc_accuracy_deg, double sigma_inc_deg,
                           const std::function<double(double)>& sigma_tf_deg, double search_from_deg) {
  validate_inc_accuracy(inc_accuracy_deg);
  LimitsResult out;
  out.inc_lim_deg = dead_zone_deg(inc_accuracy_deg, sigma_inc_deg);
  const PmaxCurve pmax(table);
  const double top = table.reference_inc_deg;
  auto f = [&](double inc) { return pmax(inc) - 4.0 * sigma_tf_deg(inc); };
  const Crossings c = find_crossings(f, search_from_deg, top);
  out.inc_min_deg = c.lower;
  out.inc_upper_deg = c.upper;
  const bool any_ok = c.any_ok, ok_at_floor = c.ok_at_floor;
  if (!any_ok) {
    out.note = fmt::format(
        "{} between {} and {:.3g} deg: the table's errors are below the noise, "
        "the correction is not meaningful anywhere",
        never_meaningful_note, search_from_deg, top);
  } else if (ok_at_floor) {
    out.note =
        fmt::format("P_max stays above 4 sigma_tf down to {} deg, the bottom of the search: theta_min is below it",
                    search_from_deg);
  } else {
    out.note = fmt::format(
        "P_max = 4 sigma_tf at {:.4g} deg (P_max below the lowest row {:.3g} deg: a + c/sin(theta) "
        "through the two lowest rows)",
        *out.inc_min_deg, table.rows.front().inc_deg);
  }
  return out;
}

ModelLimits model_limits(const CalibrationTable& table, const ResidualModel& model,
                         const std::function<double(double)>& sigma_tf_deg, double search_from_deg) {
  ModelLimits out;
  const double top = table.reference_inc_deg, low = table.rows.front().inc_deg;
  // Eq. (9) with the model's largest correction.
  const Crossings c = find_crossings(
      [&](double inc) { return rad_to_deg(model.max_error_rad(deg_to_rad(inc))) - 4.0 * sigma_tf_deg(inc); },
      search_from_deg, top);
  out.inc_min_deg = c.lower;
  std::string eq9;
  if (!c.any_ok)
    eq9 = fmt::format("the model's correction stays below 4 sigma_tf from {} to {:.3g} deg", search_from_deg, top);
  else if (c.ok_at_floor)
    eq9 = fmt::format("the model's correction exceeds 4 sigma_tf down to {} deg, the bottom of the search",
                      search_from_deg);
  else
    eq9 = fmt::format("the model's largest correction = 4 sigma_tf at {:.4g} deg (eq. 9)", *c.lower);
  // Below the lowest row: where the model's uncertainty reaches the noise
  // (searched downwards: the highest inclination below the lowest row where
  // it does).
  std::string ext;
  if (low > search_from_deg) {
    auto g = [&](double inc) { return sigma_tf_deg(inc) - rad_to_deg(model.max_sd_rad(deg_to_rad(inc))); };
    const Crossings e = find_crossings(g, search_from_deg, low);
    if (!e.any_ok) {
      out.inc_extrap_deg = low;
      ext = fmt::format("the model's uncertainty exceeds sigma_tf already at the lowest row ({:.3g} deg)", low);
    } else if (e.ok_at_floor && !e.upper) {
      ext = fmt::format("the model's uncertainty stays below sigma_tf down to {} deg, the bottom of the search",
                        search_from_deg);
    } else {
      // The highest point below which the uncertainty exceeds the noise.
      out.inc_extrap_deg = e.upper ? *e.upper : *e.lower;
      ext = fmt::format(
          "below the lowest row the model holds down to {:.4g} deg, where its uncertainty reaches "
          "sigma_tf",
          *out.inc_extrap_deg);
    }
  }
  // The residual the model misses, against eq. (9)'s threshold.
  const auto res = table_residuals(table, model);
  std::size_t worst = 0;
  for (std::size_t i = 0; i + 1 < table.rows.size(); ++i) {
    double pr = 0;
    for (double v : res[i]) pr = std::max(pr, std::abs(v));
    const double ratio = pr / (4.0 * sigma_tf_deg(table.rows[i].inc_deg));
    if (ratio > out.residual_ratio_max) {
      out.residual_ratio_max = ratio;
      worst = i;
    }
  }
  const std::string miss =
      out.residual_ratio_max >= 1.0
          ? fmt::format(
                "the table's residual after the model reaches {:.2f} x 4 sigma_tf (row at {:.3g} deg): the "
                "model misses an error above the noise",
                out.residual_ratio_max, table.rows[worst].inc_deg)
          : fmt::format("the table's residual after the model stays below 4 sigma_tf in every row (largest {:.2f} x)",
                        out.residual_ratio_max);
  out.note =
      eq9 + "; " + (ext.empty() ? std::string("no inclination below the lowest row searched") : ext) + "; " + miss;
  return out;
}

MethodLimits noise_limits(const CalibrationTable& table, const Vec3<double>& sigma, const Vec3<double>& mu,
                          double inc_accuracy_deg, double search_from_deg) {
  ModelOptions o;
  o.sigma = sigma;
  o.mu = mu;
  validate(o);
  const double lo = table.rows.front().inc_deg, hi = table.reference_inc_deg;
  std::vector<double> flat;
  for (int k = 0; k < 20; ++k) flat.push_back(deg_to_rad(lo + (hi - lo) * k / 19.0));
  double sigma_inc = 0;
  for (double inc : flat)
    for (double tf : toolface_grid_rad(o)) sigma_inc += first_order_sigma_inc_rad(sigma, inc, tf);
  sigma_inc /= static_cast<double>(toolface_grid_rad(o).size());
  sigma_inc = rad_to_deg(sigma_inc / static_cast<double>(flat.size()));

  constexpr int kGrid = 121;
  std::vector<double> grid_rad, log_inc, log_sigma;
  for (int k = 0; k < kGrid; ++k) {
    const double l = std::log(search_from_deg) + (std::log(hi) - std::log(search_from_deg)) * k / (kGrid - 1);
    log_inc.push_back(l);
    grid_rad.push_back(deg_to_rad(std::exp(l)));
  }
  // Exact projected-normal spread where the toolface is poorly defined; where
  // gamma = sin(theta) / sigma > kFirstOrderGamma the first-order form agrees
  // with it to ~1/gamma^2 (< 0.05 %) and is far cheaper than the quadrature of
  // a density that narrow.
  constexpr double kFirstOrderGamma = 50.0;
  const double sigma_max = std::max({sigma.x, sigma.y, sigma.z});
  const auto tf_grid = toolface_grid_rad(o);
  for (double inc : grid_rad) {
    double s = 0;
    if (std::sin(inc) / sigma_max > kFirstOrderGamma) {
      for (double tf : tf_grid) s += first_order_sigma_tf_rad(sigma, inc, tf);
      s /= static_cast<double>(tf_grid.size());
    } else {
      const double one[] = {inc};
      s = run_analytic(o, one).front().sigma_tf_rad;
    }
    log_sigma.push_back(std::log(rad_to_deg(s)));
  }
  auto sigma_tf_deg = [&](double inc_deg) {
    const double l = std::log(inc_deg);
    if (l <= log_inc.front()) return std::exp(log_sigma.front());
    if (l >= log_inc.back()) return std::exp(log_sigma.back());
    const auto it = std::upper_bound(log_inc.begin(), log_inc.end(), l);
    const std::size_t k = static_cast<std::size_t>(it - log_inc.begin());
    const double t = (l - log_inc[k - 1]) / (log_inc[k] - log_inc[k - 1]);
    return std::exp(log_sigma[k - 1] + t * (log_sigma[k] - log_sigma[k - 1]));
  };
  const LimitsResult r = method_limits(table, inc_accuracy_deg, sigma_inc, sigma_tf_deg, search_from_deg);
  MethodLimits m;
  m.inc_accuracy_deg = inc_accuracy_deg;
  m.sigma_inc_deg = sigma_inc;
  m.inc_lim_deg = r.inc_lim_deg;
  m.inc_min_deg = r.inc_min_deg;
  m.inc_upper_deg = r.inc_upper_deg;
  m.inc_min_note = r.note;
  m.sigma_xyz = {sigma.x, sigma.y, sigma.z};
  if (table.model) m.model = model_limits(table, *table.model, sigma_tf_deg, search_from_deg);
  return m;
}

const char* verdict_label(Verdict v) {
  switch (v) {
    case Verdict::dead_zone:
      return "dead zone";
    case Verdict::below_noise:
      return "correction within the noise";
    case Verdict::helps:
      return "correction helps";
    case Verdict::beyond_stand:
      return "beyond the stand";
  }
  return "";  // unreachable
}

std::vector<InclinationVerdict> limit_verdicts(const MethodLimits& l, double reference_inc_deg) {
  const double lim = l.inc_lim_deg, top = std::max(reference_inc_deg, lim);
  std::vector<InclinationVerdict> out;
  const auto add = [&](double from, std::optional<double> to, Verdict v, std::string meaning) {
    if (to && !(*to > from)) return;  // an empty range
    out.push_back({from, to, v, std::move(meaning)});
  };
  const std::string dead =
      "the inclination is within its own error: toolface and azimuth are not to be trusted, corrected or not";
  const std::string helps = "the stand's error is larger than a frame's noise: use the corrected angles";
  const std::string small =
      "the stand's error is smaller than a frame's noise: the correction still removes it, but one frame's scatter "
      "is larger than what it removes";
  const std::string beyond =
      "above the stand's top row: the stand measured nothing there, the angles are as calibrated "
      "as the tool's own sensors";
  add(0.0, lim, Verdict::dead_zone, dead);
  const bool never = !l.inc_min_deg && l.inc_min_note.rfind(never_meaningful_note, 0) == 0;
  if (never) {
    add(lim, top, Verdict::below_noise, small);
  } else {
    // P_max >= 4 sigma_phi from theta_min (or from the bottom of the search) up to inc_upper (or the top).
    const double from = l.inc_min_deg ? std::max(*l.inc_min_deg, lim) : lim;
    const double to = l.inc_upper_deg ? std::clamp(*l.inc_upper_deg, from, top) : top;
    add(lim, from, Verdict::below_noise, small);
    add(from, to, Verdict::helps, helps);
    add(to, top, Verdict::below_noise, small);
  }
  add(top, std::nullopt, Verdict::beyond_stand, beyond);
  return out;
}

std::string verdict_range_text(const InclinationVerdict& v) {
  if (v.from_deg == 0 && v.to_deg) return fmt::format("below {:.4g} deg", *v.to_deg);
  if (!v.to_deg) return fmt::format("above {:.4g} deg", v.from_deg);
  return fmt::format("{:.4g} to {:.4g} deg", v.from_deg, *v.to_deg);
}

}  // namespace plumb
