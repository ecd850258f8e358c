// The residual-error model's fit to a calibration table and the table's
// residual after it (plumb/core/residual_fit.hpp, docs/model.md).
#include "plumb/core/residual_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>

#include "core/model_transverse.hpp"
#include "core/spline_surface.hpp"

namespace plumb {

namespace {

// The nodes of a table in fit order: row by row, roll by roll.
struct FitNode {
  std::size_t row, roll;
  double x, y, z, sin_inc, phi;
};

// Residuals f and Jacobian of wrap(atan2(X, Y) - psi_j), (X, Y) = detail::transverse_xy(),
// for the parameters (d0_x, d0_y, mu_x, mu_y, psi_0..psi_J-1). With `b_mu` the
// columns 0-1 are those of b in delta = b + mu z and 2-3 those of mu there
// (at the same solution p, given as d0, mu). The Jacobian holds lambda fixed (first order, as
// toolface_sd_rad): Gauss-Newton still converges to the exact residuals' zero.
void residuals(const std::vector<FitNode>& nodes, const Eigen::VectorXd& p, bool b_mu, Eigen::VectorXd& f,
               Eigen::MatrixXd& jac) {
  const std::size_t n = nodes.size();
  f.resize(static_cast<Eigen::Index>(n));
  jac.setZero(static_cast<Eigen::Index>(n), p.size());
  for (std::size_t k = 0; k < n; ++k) {
    const FitNode& q = nodes[k];
    const auto i = static_cast<Eigen::Index>(k);
    const double zm = q.z - 1.0;
    const auto [X, Y] = detail::transverse_xy(p[0], p[1], p[2], p[3], {q.x, q.y, q.z});
    const double rho2 = X * X + Y * Y;
    f[i] = wrap_pi(std::atan2(X, Y) - p[4 + static_cast<Eigen::Index>(q.roll)]);
    const double zt = b_mu ? q.z : zm;
    jac(i, 0) = -Y / rho2;
    jac(i, 1) = X / rho2;
    jac(i, 2) = -Y * zt / rho2;
    jac(i, 3) = X * zt / rho2;
    jac(i, 4 + static_cast<Eigen::Index>(q.roll)) = -1.0;
  }
}

// Condition number (largest / smallest eigenvalue) of the normal matrix with
// its columns scaled to a unit diagonal.
double scaled_condition(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd d = a.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd s = d.asDiagonal() * a * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
  return lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
}

constexpr double rad2deg = 180.0 / std::numbers::pi;
// The 95 % point of the chi-square distribution with 2 degrees of freedom.
constexpr double kTiltWaldThreshold = 5.991464547107979;
// A row's residual is kept when its leave-one-row-out prediction leaves less
// than this share of its sum of squares (pure noise: the prediction adds the
// neighbours' noise, the share is ~1.5 or more).
constexpr double kGateShare = 0.5;

// The fit of the model to a table, step by step: the nodes, Gauss-Newton
// passes with feasible-GLS weights, the tilt's test, the model's terms, its
// rows and the residual's gate. fit() runs the steps in order; a step that
// finds the table cannot determine the model says why.
class ResidualFitter {
 public:
  ResidualFitter(const CalibrationTable& table, const ModelFitOptions& options)
      : table_(table), options_(options), n_rows_(table.rows.size()) {}

  /// The fitted model, or why the table cannot determine it.
  std::optional<std::string> fit(ResidualModel& m) {
    if (auto why = gather_nodes()) return why;
    start();
    if (auto why = fit_tilt()) return why;
    if (auto why = check_terms()) return why;
    m = model();
    add_residual_gate(m);
    return std::nullopt;
  }

 private:
  using Index = Eigen::Index;
  static Index at(std::size_t k) { return static_cast<Index>(k); }

  // The nodes in fit order; why not when the rows do not share the
  // reference row's roll positions or do not determine the unknowns.
  std::optional<std::string> gather_nodes() {
    if (n_rows_ < 2) return std::string("the table has fewer than two rows");
    const auto& ref = table_.reference_row();
    n_rolls_ = ref.nodes.size();
    for (std::size_t i = 0; i < n_rows_; ++i) {
      const auto& row = table_.rows[i];
      if (row.nodes.size() != n_rolls_)
        return fmt::format("row {} has {} roll positions, the reference row {}", i, row.nodes.size(), n_rolls_);
      for (std::size_t j = 0; j < n_rolls_; ++j) {
        const auto& nd = row.nodes[j];
        if (nd.roll != ref.nodes[j].roll)
          return fmt::format("row {} node {} is roll {}, the reference row's is roll {}", i, j, nd.roll,
                             ref.nodes[j].roll);
        const double inc = deg_to_rad(nd.inc_deg), tf = deg_to_rad(nd.tf_deg);
        const Vec3<double> g = node_reading(inc, tf);
        nodes_.push_back({i, j, g.x, g.y, g.z, std::sin(inc), tf});
      }
    }
    n_ = nodes_.size();
    n_par_ = 4 + n_rolls_;
    if (n_ <= n_par_)
      return fmt::format("{} nodes do not determine {} unknowns (4 offsets and one toolface per roll)", n_, n_par_);
    return std::nullopt;
  }

  // The start of Gauss-Newton: d0 = mu = 0, psi = the reference row's
  // toolfaces (the first step solves the problem linearized in d0, mu, psi);
  // the nodes' relative variances of transverse noise only.
  void start() {
    const auto& ref = table_.reference_row();
    p_ = Eigen::VectorXd::Zero(at(n_par_));
    for (std::size_t j = 0; j < n_rolls_; ++j) p_[4 + at(j)] = deg_to_rad(ref.nodes[j].tf_deg);
    var_.resize(at(n_));
    for (std::size_t k = 0; k < n_; ++k) var_[at(k)] = 1.0 / (nodes_[k].sin_inc * nodes_[k].sin_inc);
    with_mu_ = options_.tilt != TiltTerm::never;
  }

  // Residuals and Jacobian at p; without mu its columns are zero and the
  // normal matrix gets 1 on their diagonal, so that mu stays at 0.
  void linearize() {
    residuals(nodes_, p_, false, f_, jac_);
    if (!with_mu_) jac_.middleCols(2, 2).setZero();
    a_ = jac_.transpose() * var_.cwiseInverse().asDiagonal() * jac_;
    if (!with_mu_) a_(2, 2) = a_(3, 3) = 1.0;
  }

  // Gauss-Newton steps at the current weights until no parameter moves by
  // more than 1e-13 (normalized units or rad): far below any parameter's sd
  // (>= 1e-7 for frame noise of 1e-5), above the rounding of a toolface
  // (~1e-15 rad).
  std::optional<std::string> gauss_newton() {
    for (std::size_t it = 0; it < options_.max_iterations; ++it) {
      linearize();
      const Eigen::VectorXd rhs = -(jac_.transpose() * var_.cwiseInverse().cwiseProduct(f_));
      // Solved with the columns scaled to a unit diagonal: the parameters'
      // scales differ by orders of magnitude (offsets over sin(theta), tilt
      // times tan(theta / 2), toolfaces).
      const Eigen::VectorXd d = a_.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(d.asDiagonal() * a_ * d.asDiagonal());
      if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-13))
        return std::string("the normal matrix is singular: the rows do not separate the offset from the toolfaces");
      const Eigen::VectorXd dp = d.asDiagonal() * ldlt.solve(d.asDiagonal() * rhs);
      p_ += dp;
      ++steps_;
      const double step = dp.cwiseAbs().maxCoeff();
      if (!std::isfinite(step)) return std::string("the fit diverged");
      if (step < 1e-13) return std::nullopt;
    }
    return fmt::format("the fit did not converge in {} steps", options_.max_iterations);
  }

  // Gauss-Newton from the current p, then the feasible-GLS passes that
  // re-estimate the variances; ends linearized at the solution.
  std::optional<std::string> solve() {
    const std::size_t passes = options_.weighting == ModelWeighting::sine_squared ? 1 : 1 + options_.weight_passes;
    for (std::size_t pass = 0; pass < passes; ++pass) {
      if (auto why = gauss_newton()) return why;
      linearize();
      if (pass + 1 == passes) break;
      reweight();
    }
    return std::nullopt;
  }

  // Feasible GLS: re-estimate the variances from the residuals, each squared
  // residual divided by 1 - its leverage (so that its expectation is the
  // node's variance).
  void reweight() {
    const Eigen::VectorXd w = var_.cwiseInverse();
    const Eigen::MatrixXd ainv = a_.inverse();
    Eigen::VectorXd q(at(n_)), keep(at(n_));
    for (Index k = 0; k < at(n_); ++k) {
      const double h = w[k] * jac_.row(k).dot(ainv * jac_.row(k).transpose());
      keep[k] = std::max(1e-3, 1.0 - h);
      q[k] = f_[k] * f_[k] / keep[k];
    }
    if (options_.weighting == ModelWeighting::per_row)
      per_row_variances(keep);
    else
      two_term_variances(q);
  }

  // One variance per row: its sum of squared residuals over its sum of 1 - leverage.
  void per_row_variances(const Eigen::VectorXd& keep) {
    for (std::size_t i = 0; i < n_rows_; ++i) {
      double sq = 0, d = 0;
      for (std::size_t k = 0; k < n_; ++k)
        if (nodes_[k].row == i) {
          sq += f_[at(k)] * f_[at(k)];
          d += keep[at(k)];
        }
      const double v = std::max(sq / d, 1e-24);
      for (std::size_t k = 0; k < n_; ++k)
        if (nodes_[k].row == i) var_[at(k)] = v;
    }
  }

  // q ~ A + C / sin^2, weighted by the current variance (the sd of a squared
  // normal residual is sqrt(2) times its variance); A, C >= 0.
  void two_term_variances(const Eigen::VectorXd& q) {
    Eigen::MatrixXd m(at(n_), 2);
    Eigen::VectorXd wq(at(n_));
    for (Index k = 0; k < at(n_); ++k) {
      const double sn = nodes_[static_cast<std::size_t>(k)].sin_inc;
      m(k, 0) = 1.0 / var_[k];
      m(k, 1) = 1.0 / (sn * sn * var_[k]);
      wq[k] = q[k] / var_[k];
    }
    Eigen::Vector2d ac = m.colPivHouseholderQr().solve(wq);
    if (ac[0] < 0 || ac[1] < 0) {  // one term only: the better of the two
      const double c_only = m.col(1).dot(wq) / m.col(1).squaredNorm();
      const double a_only = m.col(0).dot(wq) / m.col(0).squaredNorm();
      const double rc = (wq - c_only * m.col(1)).squaredNorm(), ra = (wq - a_only * m.col(0)).squaredNorm();
      ac = rc <= ra ? Eigen::Vector2d(0.0, std::max(c_only, 0.0)) : Eigen::Vector2d(std::max(a_only, 0.0), 0.0);
    }
    for (Index k = 0; k < at(n_); ++k) {
      const double sn = nodes_[static_cast<std::size_t>(k)].sin_inc;
      var_[k] = std::max(ac[0] + ac[1] / (sn * sn), 1e-24);
    }
  }

  // The degrees of freedom, and the covariance of the free parameters scaled
  // by the weighted residual variance.
  void covariance() {
    dof_ = n_ - n_par_ + (with_mu_ ? 0 : 2);
    s2_ = var_.cwiseInverse().dot(f_.cwiseProduct(f_)) / static_cast<double>(dof_);
    cov_ = s2_ * a_.inverse();
    cov_ = 0.5 * (cov_ + cov_.transpose()).eval();  // exactly symmetric, as the table's reader requires
    if (!with_mu_) {
      cov_.middleRows(2, 2).setZero();
      cov_.middleCols(2, 2).setZero();
    }
  }

  // The fit with mu (unless never), its Wald statistic mu' C_mu^-1 mu
  // (chi-square, 2 dof, when mu = 0) and condition numbers; with the
  // automatic tilt, the refit with mu = 0 when mu is not significant.
  std::optional<std::string> fit_tilt() {
    if (auto why = solve()) return why;
    covariance();
    if (with_mu_) {
      const Eigen::Vector2d mu = p_.segment(2, 2);
      wald_ = mu.dot(cov_.block(2, 2, 2, 2).ldlt().solve(mu));
      mu_full_ = {mu[0], mu[1]};
      mu_full_sd_ = {std::sqrt(cov_(2, 2)), std::sqrt(cov_(3, 3))};
    }
    condition_ = scaled_condition(a_);
    Eigen::MatrixXd jb;
    {
      Eigen::VectorXd fb;
      residuals(nodes_, p_, true, fb, jb);  // the same solution, columns of (b, mu)
    }
    condition_b_mu_ = scaled_condition(jb.transpose() * var_.cwiseInverse().asDiagonal() * jb);
    tilt_fitted_ = with_mu_;
    if (options_.tilt == TiltTerm::automatic && wald_ < kTiltWaldThreshold) {
      with_mu_ = false;  // not significant: refit with mu = 0, which the correction then uses
      p_[2] = p_[3] = 0.0;
      if (auto why = solve()) return why;
      covariance();
      tilt_fitted_ = false;
    }
    return std::nullopt;
  }

  // Why not when a term is beyond a calibrated tool's residual error or the
  // fit does not determine it.
  std::optional<std::string> check_terms() const {
    constexpr const char* term_names[4] = {"d0_x", "d0_y", "mu_x", "mu_y"};
    for (Index k = 0; k < 4; ++k) {
      if (!(std::abs(p_[k]) <= max_model_term))
        return fmt::format("the fitted {} = {:.4g} exceeds {}: not a residual error of a calibrated tool",
                           term_names[k], p_[k], max_model_term);
      // The bound the table's reader holds the covariance to.
      if (!(cov_(k, k) <= max_model_variance))
        return fmt::format("the fit does not determine {}: its sd {:.4g} exceeds {}", term_names[k],
                           std::sqrt(cov_(k, k)), max_model_term);
    }
    return std::nullopt;
  }

  // The model of the solution, with the fit's rms and assumed sigma per row.
  ResidualModel model() const {
    ResidualModel m;
    m.d0 = {p_[0], p_[1]};
    m.mu = {p_[2], p_[3]};
    for (Index k = 0; k < 4; ++k)
      for (Index l = 0; l < 4; ++l) m.covariance[k][l] = cov_(k, l);
    m.tilt_fitted = tilt_fitted_;
    m.tilt_wald = wald_;
    m.mu_full = mu_full_;
    m.mu_full_sd = mu_full_sd_;
    m.weighting = weighting_name(options_.weighting);
    m.nodes = n_;
    m.dof = dof_;
    m.iterations = steps_;
    m.sigma_scale = std::sqrt(s2_);
    m.condition = condition_;
    m.condition_b_mu = condition_b_mu_;
    for (std::size_t i = 0; i < n_rows_; ++i) {
      ResidualModelRow r;
      r.tilt = table_.rows[i].tilt;
      r.inc_deg = table_.rows[i].inc_deg;
      double sf = 0, sv = 0;
      for (std::size_t k = 0; k < n_; ++k)
        if (nodes_[k].row == i) {
          sf += f_[at(k)] * f_[at(k)];
          sv += s2_ * var_[at(k)];
        }
      r.fit_rms_deg = rad2deg * std::sqrt(sf / static_cast<double>(n_rolls_));
      r.sigma_deg = rad2deg * std::sqrt(sv / static_cast<double>(n_rolls_));
      m.rows.push_back(r);
    }
    return m;
  }

  // The spline surface over the residual grid `res` without row `skip_row`
  // and roll `skip_roll` (n_rows_, n_rolls_: none).
  SplineSurface leave_out_surface(const std::vector<std::vector<double>>& res, std::size_t skip_row,
                                  std::size_t skip_roll) const {
    std::vector<std::vector<GridNode>> rows;
    for (std::size_t i = 0; i < n_rows_; ++i) {
      if (i == skip_row) continue;
      std::vector<GridNode> row;
      for (std::size_t l = 0; l < n_rolls_; ++l)
        if (l != skip_roll) {
          const auto& nd = table_.rows[i].nodes[l];
          row.push_back({deg_to_rad(nd.inc_deg), deg_to_rad(nd.tf_deg), res[i][l]});
        }
      rows.push_back(std::move(row));
    }
    return SplineSurface(NodeGrid(std::move(rows)), SplineOptions{Extrapolation::hold, SlopeLimit::hyman});
  }

  // The sums of squared leave-out prediction errors per row: each roll left
  // out in turn (in every non-reference row), each non-reference row left
  // out in turn. False for a table that cannot be interpolated.
  bool leave_out_errors(const std::vector<std::vector<double>>& res, std::vector<double>& sse_roll,
                        std::vector<double>& sse_row) const {
    const auto add_error = [&](const SplineSurface& s, std::size_t i, std::size_t j, std::vector<double>& sse) {
      const auto& nd = table_.rows[i].nodes[j];
      const double e = s.evaluate(deg_to_rad(nd.inc_deg), deg_to_rad(nd.tf_deg)).value - res[i][j];
      sse[i] += e * e;
    };
    try {
      for (std::size_t j = 0; j < n_rolls_; ++j) {
        const SplineSurface s = leave_out_surface(res, n_rows_, j);
        for (std::size_t i = 0; i + 1 < n_rows_; ++i) add_error(s, i, j, sse_roll);
      }
      for (std::size_t i = 0; i + 1 < n_rows_; ++i) {
        const SplineSurface s = leave_out_surface(res, i, n_rolls_);
        for (std::size_t j = 0; j < n_rolls_; ++j) add_error(s, i, j, sse_row);
      }
    } catch (const DataError&) {
      return false;  // a table that cannot be interpolated: no residual is added
    }
    return true;
  }

  // The residual after the model and its gate. Two leave-out predictions by
  // the spline surface over the residual grid: each roll left out in turn
  // (its residual in every non-reference row predicted from the other rolls)
  // and each non-reference row left out in turn (predicted from the other
  // rows; the lowest row by the next one, held). A row's residual is kept
  // when the row-out prediction leaves less than the share kGateShare of its
  // sum of squares (predicting 0 leaves all of it): structure the model
  // misses repeats from row to row, the stand's noise does not. The roll-out
  // prediction is recorded but does not decide: the slow part of the
  // sensor's noise correlates neighbouring rolls (one-frame stands pass it on
  // noise alone), and a third harmonic in toolface, at the Nyquist limit of
  // every other 30-deg roll, fails it although it is structure
  // (docs/model.md).
  void add_residual_gate(ResidualModel& m) const {
    const auto res = table_residuals(table_, m);
    std::vector<double> sse_roll(n_rows_, 0.0), sse_row(n_rows_, 0.0), sse_zero(n_rows_, 0.0);
    const bool loo_ok = n_rolls_ > 3 && n_rows_ > 2 && leave_out_errors(res, sse_roll, sse_row);
    for (std::size_t i = 0; i < n_rows_; ++i) {
      for (double v : res[i]) sse_zero[i] += v * v;
      ResidualModelRow& r = m.rows[i];
      const double nr = static_cast<double>(n_rolls_);
      r.residual_rms_deg = std::sqrt(sse_zero[i] / nr);
      r.roll_out_rms_deg = loo_ok ? std::sqrt(sse_roll[i] / nr) : r.residual_rms_deg;
      r.row_out_rms_deg = loo_ok ? std::sqrt(sse_row[i] / nr) : r.residual_rms_deg;
      r.gate = (loo_ok && i + 1 < n_rows_ && sse_row[i] < kGateShare * sse_zero[i]) ? 1.0 : 0.0;
    }
  }

  const CalibrationTable& table_;
  const ModelFitOptions& options_;
  const std::size_t n_rows_;
  std::size_t n_rolls_ = 0, n_ = 0, n_par_ = 0;
  std::vector<FitNode> nodes_;
  Eigen::VectorXd p_, var_, f_;  ///< parameters, nodes' relative variances, residuals
  Eigen::MatrixXd jac_, a_;      ///< Jacobian and normal matrix at p_
  bool with_mu_ = true;
  std::size_t steps_ = 0, dof_ = 0;
  Eigen::MatrixXd cov_;
  double s2_ = 0, wald_ = 0, condition_ = 0, condition_b_mu_ = 0;
  std::array<double, 2> mu_full_{}, mu_full_sd_{};
  bool tilt_fitted_ = false;
};

}  // namespace

std::optional<ResidualModel> fit_residual_model(const CalibrationTable& table, const ModelFitOptions& options,
                                                std::string* why_not) {
  ResidualModel m;
  if (const auto why = ResidualFitter(table, options).fit(m)) {
    if (why_not) *why_not = *why;
    return std::nullopt;
  }
  return m;
}

std::vector<std::vector<double>> table_residuals(const CalibrationTable& table, const ResidualModel& model) {
  const auto& ref = table.reference_row();
  auto e_deg = [&](const TableNode& nd) -> std::optional<double> {
    const auto e = model.toolface_error_rad(node_reading(deg_to_rad(nd.inc_deg), deg_to_rad(nd.tf_deg)));
    if (!e) return std::nullopt;
    return rad2deg * *e;
  };
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    std::vector<double> row;
    for (std::size_t j = 0; j < table.rows[i].nodes.size(); ++j) {
      const auto& nd = table.rows[i].nodes[j];
      if (i + 1 == table.rows.size()) {
        row.push_back(0.0);
        continue;
      }
      const auto er = j < ref.nodes.size() ? e_deg(ref.nodes[j]) : std::nullopt;
      const auto ei = e_deg(nd);
      row.push_back(er && ei ? wrap_180(nd.dphi_deg - (*er - *ei)) : nd.dphi_deg);
    }
    out.push_back(std::move(row));
  }
  return out;
}

NodeGrid residual_grid(const CalibrationTable& table, const ResidualModel& model) {
  const auto res = table_residuals(table, model);
  std::vector<std::vector<GridNode>> rows;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const double k = i < model.rows.size() ? model.rows[i].gate : 0.0;
    std::vector<GridNode> row;
    for (std::size_t j = 0; j < table.rows[i].nodes.size(); ++j) {
      const auto& nd = table.rows[i].nodes[j];
      row.push_back({deg_to_rad(nd.inc_deg), deg_to_rad(nd.tf_deg), k * res[i][j]});
    }
    rows.push_back(std::move(row));
  }
  return NodeGrid(std::move(rows));
}

}  // namespace plumb
