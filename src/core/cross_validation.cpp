#include "plumb/core/cross_validation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <plumb/core/error.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/core/residual_model.hpp>

namespace plumb {

namespace {

constexpr double rad2deg = 180.0 / pi_v<double>;
constexpr double exact_deg = 1e-9;  // a score below this is rounding: the prediction is exact

double wrap_180(double deg) { return deg - 360.0 * std::round(deg / 360.0); }

struct Accumulator {
  std::size_t n = 0;
  double ss = 0, ss_scaled = 0, max_abs = 0;
  void add(double err_deg, double inc_deg) {
    ++n;
    ss += err_deg * err_deg;
    const double scaled = err_deg * std::sin(deg_to_rad(inc_deg));
    ss_scaled += scaled * scaled;
    max_abs = std::max(max_abs, std::abs(err_deg));
  }
  LeaveOutStats stats() const {
    if (n == 0) return {};
    const double k = static_cast<double>(n);
    return {n, std::sqrt(ss / k), max_abs, std::sqrt(ss_scaled / k)};
  }
};

// A prediction of dphi (deg) at table node `node`, whose roll is `ref` on
// the reference row, made from a reduced table.
using Predictor = std::function<double(const TableNode& node, const TableNode& ref)>;

// What is cross-validated: one of the method table's methods, or the model alone.
struct Candidate {
  std::optional<InterpolationMethod> method;  // empty: the model alone
  bool needs_model() const { return !method || *method == InterpolationMethod::model; }
};

// e_model of a table node, rad; empty where the model has no toolface.
std::optional<double> node_error_rad(const ResidualModel& m, const TableNode& n) {
  return m.toolface_error_rad(node_reading(deg_to_rad(n.inc_deg), deg_to_rad(n.tf_deg)));
}

// The predictor of one candidate from a reduced table `t` whose model (when
// the candidate needs one) is already fitted; empty with the reason.
std::optional<Predictor> make_predictor(const Candidate& c, const CalibrationTable& t, Extrapolation below,
                                        std::string& why) {
  if (!c.method) {  // the model alone: e_model(ref) - e_model(node); 0 (no correction) where it has no toolface
    return Predictor([m = *t.model](const TableNode& node, const TableNode& ref) {
      const auto er = node_error_rad(m, ref), ei = node_error_rad(m, node);
      return er && ei ? wrap_180(rad2deg * (*er - *ei)) : 0.0;
    });
  }
  try {
    auto corrector =
        std::make_shared<const Corrector>(t, CorrectorOptions{*c.method, below, std::nullopt}, t.source_file);
    if (*c.method != InterpolationMethod::model)
      return Predictor([corrector](const TableNode& node, const TableNode&) {
        return corrector->dphi_deg(deg_to_rad(node.inc_deg), deg_to_rad(node.tf_deg)).value;
      });
    // The model method corrects absolutely, -e_model(node) + residual; relative
    // to the reference row that is that plus e_model(ref).
    return Predictor([corrector](const TableNode& node, const TableNode& ref) {
      const double abs_deg = corrector->dphi_deg(deg_to_rad(node.inc_deg), deg_to_rad(node.tf_deg)).value;
      const auto er = node_error_rad(*corrector->residual_model(), ref);
      return wrap_180(abs_deg + (er ? rad2deg * *er : 0.0));
    });
  } catch (const DataError& e) {
    why = e.message();
    return std::nullopt;
  }
}

struct Outcome {
  std::optional<CrossValidation> cv;
  std::string why_not;
};

// Both leave-out schemes for every candidate at once; the model is fitted once
// per reduced table and shared by the candidates that need it.
std::vector<Outcome> leave_out(const CalibrationTable& table, const std::vector<Candidate>& candidates,
                               Extrapolation below) {
  const std::size_t k = candidates.size();
  std::vector<Accumulator> roll_out(k), row_out(k);
  std::vector<Outcome> out(k);
  std::vector<bool> failed(k, false);
  const bool any_model =
      std::any_of(candidates.begin(), candidates.end(), [](const Candidate& c) { return c.needs_model(); });
  const auto& ref = table.reference_row();
  const std::size_t n_rolls = ref.nodes.size();

  // Predicts the left-out nodes of reduced table `t` (`what` names what was left out).
  auto run = [&](CalibrationTable& t, const std::string& what, auto&& for_each_left_out) {
    std::string fit_why;
    if (any_model) t.model = fit_residual_model(t, {}, &fit_why);
    for (std::size_t c = 0; c < k; ++c) {
      if (failed[c]) continue;
      std::string why = fit_why;
      std::optional<Predictor> p;
      if (!candidates[c].needs_model() || t.model) p = make_predictor(candidates[c], t, below, why);
      if (!p) {
        failed[c] = true;
        out[c].why_not = fmt::format("with {} left out: {}", what, why);
        continue;
      }
      for_each_left_out(*p, c);
    }
  };
  if (n_rolls > 3) {  // dropping one must leave the three a row needs
    for (std::size_t j = 0; j < n_rolls; ++j) {
      CalibrationTable t = table;
      for (auto& r : t.rows) r.nodes.erase(r.nodes.begin() + static_cast<std::ptrdiff_t>(j));
      run(t, fmt::format("roll {}", ref.nodes[j].roll), [&](const Predictor& p, std::size_t c) {
        for (std::size_t i = 0; i + 1 < table.rows.size(); ++i) {
          const auto& n = table.rows[i].nodes[j];
          roll_out[c].add(wrap_180(p(n, ref.nodes[j]) - n.dphi_deg), n.inc_deg);
        }
      });
    }
  }
  for (std::size_t i = 1; i + 1 < table.rows.size(); ++i) {
    CalibrationTable t = table;
    t.rows.erase(t.rows.begin() + static_cast<std::ptrdiff_t>(i));
    run(t, fmt::format("tilt {}", table.rows[i].tilt), [&](const Predictor& p, std::size_t c) {
      for (std::size_t j = 0; j < n_rolls; ++j) {
        const auto& n = table.rows[i].nodes[j];
        row_out[c].add(wrap_180(p(n, ref.nodes[j]) - n.dphi_deg), n.inc_deg);
      }
    });
  }
  for (std::size_t c = 0; c < k; ++c)
    if (!failed[c]) out[c].cv = CrossValidation{roll_out[c].stats(), row_out[c].stats()};
  return out;
}

std::string scores_text(const std::string& name, const CrossValidation& cv) {
  return fmt::format("{} {:.4f} deg (each roll left out {:.4f}, each row left out {:.4f} deg rms)", name, cv.score_deg(),
                     cv.roll_out.rms_deg, cv.row_out.rms_deg);
}

MethodScore score_of(const std::string& name, const CrossValidation& cv) {
  return {name, cv.roll_out.rms_deg, cv.row_out.rms_deg, cv.score_deg()};
}

}  // namespace

double CrossValidation::score_deg() const {
  const double n = static_cast<double>(roll_out.n + row_out.n);
  if (n == 0) return 0.0;
  const double ss = static_cast<double>(roll_out.n) * roll_out.rms_scaled_deg * roll_out.rms_scaled_deg +
                    static_cast<double>(row_out.n) * row_out.rms_scaled_deg * row_out.rms_scaled_deg;
  return std::sqrt(ss / n);
}

std::optional<CrossValidation> cross_validate(const CalibrationTable& table, InterpolationMethod method,
                                              Extrapolation below, std::string* why_not) {
  auto r = leave_out(table, {Candidate{method}}, below).front();
  if (why_not) *why_not = r.why_not;
  return r.cv;
}

std::optional<CrossValidation> cross_validate_model_only(const CalibrationTable& table, std::string* why_not) {
  auto r = leave_out(table, {Candidate{std::nullopt}}, Extrapolation::hold).front();
  if (why_not) *why_not = r.why_not;
  return r.cv;
}

MethodComparison compare_methods(const CalibrationTable& table, Extrapolation below) {
  std::vector<Candidate> candidates;
  for (const MethodInfo& info : methods) candidates.push_back({info.method});
  candidates.push_back({std::nullopt});
  const auto outcomes = leave_out(table, candidates, below);

  MethodComparison out;
  DefaultMethod& d = out.default_method;
  std::string model_why;
  for (std::size_t c = 0; c + 1 < candidates.size(); ++c) {
    const InterpolationMethod m = *candidates[c].method;
    if (outcomes[c].cv) {
      out.methods.emplace_back(m, *outcomes[c].cv);
      d.scores.push_back(score_of(method_name(m), *outcomes[c].cv));
    } else if (m == InterpolationMethod::model) {
      model_why = outcomes[c].why_not;
    }
  }
  out.model_only = outcomes.back().cv;
  out.model_note = outcomes.back().why_not;
  if (out.model_only) d.scores.push_back(score_of("model_only", *out.model_only));

  // The best interpolator by score (the model method is not one).
  const std::pair<InterpolationMethod, CrossValidation>* best = nullptr;
  for (const auto& e : out.methods)
    if (e.first != InterpolationMethod::model && (!best || e.second.score_deg() < best->second.score_deg())) best = &e;
  if (!best) {
    d.method = method_name(InterpolationMethod::spline);
    d.reason = "no method could be cross-validated on this table; default: spline";
    return out;
  }
  const std::string best_name = method_name(best->first);
  if (best->second.roll_out.n + best->second.row_out.n == 0) {
    d.method = method_name(InterpolationMethod::spline);
    d.reason = fmt::format(
        "the table is too small to leave anything out ({} rows x {} rolls: a roll out needs 4 rolls, a row out 3 "
        "rows); default: spline",
        table.rows.size(), table.reference_row().nodes.size());
    return out;
  }
  if (!out.model_only || !model_why.empty()) {
    d.method = best_name;
    d.reason =
        fmt::format("model: not usable on this table ({}); default: {}, the best interpolator by cross-validation",
                    out.model_only ? model_why : out.model_note, best_name);
    return out;
  }
  const double ratio = out.model_only->score_deg() / best->second.score_deg();
  const std::string versus = fmt::format("model alone {} vs {}", scores_text("", *out.model_only).substr(1),
                                         scores_text(best_name, best->second));
  // A table the model reproduces to rounding (a noise-free tool within the model) describes it whatever the ratio.
  if (ratio <= model_adequacy_ratio || out.model_only->score_deg() < exact_deg) {
    d.method = method_name(InterpolationMethod::model);
    d.reason = fmt::format(
        "{} (x{:.2f} <= {:.2f}): the model describes the table; default: model (it also removes the reference "
        "row's own error, which a cross-validation of dphi cannot see)",
        versus, ratio, model_adequacy_ratio);
  } else {
    d.method = best_name;
    d.reason = fmt::format("{} (x{:.2f} > {:.2f}): the model lacks a term; default: {}", versus, ratio,
                           model_adequacy_ratio, best_name);
  }
  return out;
}

InterpolationMethod recorded_default_method(const CalibrationTable& table) {
  return table.default_method ? parse_method(table.default_method->method) : InterpolationMethod::spline;
}

}  // namespace plumb
