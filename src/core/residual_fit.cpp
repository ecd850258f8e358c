// The residual-error model's fit to a calibration table and the table's
// residual after it (plumb/core/residual_fit.hpp, docs/model.md).
#include "plumb/core/residual_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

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

}  // namespace

std::optional<ResidualModel> fit_residual_model(const CalibrationTable& table, const ModelFitOptions& options,
                                                std::string* why_not) {
  auto refuse = [&](const std::string& why) -> std::optional<ResidualModel> {
    if (why_not) *why_not = why;
    return std::nullopt;
  };
  if (table.rows.size() < 2) return refuse("the table has fewer than two rows");
  const auto& ref = table.reference_row();
  const std::size_t n_rolls = ref.nodes.size();
  std::vector<FitNode> nodes;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& row = table.rows[i];
    if (row.nodes.size() != n_rolls)
      return refuse(fmt::format("row {} has {} roll positions, the reference row {}", i, row.nodes.size(), n_rolls));
    for (std::size_t j = 0; j < n_rolls; ++j) {
      const auto& nd = row.nodes[j];
      if (nd.roll != ref.nodes[j].roll)
        return refuse(
            fmt::format("row {} node {} is roll {}, the reference row's is roll {}", i, j, nd.roll, ref.nodes[j].roll));
      const double inc = deg_to_rad(nd.inc_deg), tf = deg_to_rad(nd.tf_deg);
      const Vec3<double> g = node_reading(inc, tf);
      nodes.push_back({i, j, g.x, g.y, g.z, std::sin(inc), tf});
    }
  }
  const std::size_t n = nodes.size(), n_par = 4 + n_rolls;
  if (n <= n_par)
    return refuse(fmt::format("{} nodes do not determine {} unknowns (4 offsets and one toolface per roll)", n, n_par));

  Eigen::VectorXd p = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_par));
  for (std::size_t j = 0; j < n_rolls; ++j) p[4 + static_cast<Eigen::Index>(j)] = deg_to_rad(ref.nodes[j].tf_deg);
  // Relative variances of the nodes' toolfaces; start: transverse noise only.
  Eigen::VectorXd var(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) var[static_cast<Eigen::Index>(k)] = 1.0 / (nodes[k].sin_inc * nodes[k].sin_inc);

  Eigen::VectorXd f;
  Eigen::MatrixXd jac, a;
  std::size_t steps = 0;
  bool with_mu = true;
  // Residuals and Jacobian at p; without mu its columns are zero and the
  // normal matrix gets 1 on their diagonal, so that mu stays at 0.
  auto linearize = [&] {
    residuals(nodes, p, false, f, jac);
    if (!with_mu) jac.middleCols(2, 2).setZero();
    a = jac.transpose() * var.cwiseInverse().asDiagonal() * jac;
    if (!with_mu) a(2, 2) = a(3, 3) = 1.0;
  };
  // Gauss-Newton from the linearized solution (p = 0, psi = phi_ref: the
  // first step solves the problem linearized in d0, mu, psi), then the
  // feasible-GLS passes that re-estimate the variances.
  auto solve = [&]() -> std::optional<std::string> {
    const std::size_t passes = options.weighting == ModelWeighting::sine_squared ? 1 : 1 + options.weight_passes;
    for (std::size_t pass = 0; pass < passes; ++pass) {
      bool converged = false;
      for (std::size_t it = 0; it < options.max_iterations; ++it) {
        linearize();
        const Eigen::VectorXd rhs = -(jac.transpose() * var.cwiseInverse().cwiseProduct(f));
        // Solved with the columns scaled to a unit diagonal: the parameters'
        // scales differ by orders of magnitude (offsets over sin(theta), tilt
        // times tan(theta / 2), toolfaces).
        const Eigen::VectorXd d = a.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
        const Eigen::LDLT<Eigen::MatrixXd> ldlt(d.asDiagonal() * a * d.asDiagonal());
        if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-13))
          return std::string("the normal matrix is singular: the rows do not separate the offset from the toolfaces");
        const Eigen::VectorXd dp = d.asDiagonal() * ldlt.solve(d.asDiagonal() * rhs);
        p += dp;
        ++steps;
        // Converged when no parameter moves by more than 1e-13 (normalized
        // units or rad): far below any parameter's sd (>= 1e-7 for frame noise
        // of 1e-5), above the rounding of a toolface (~1e-15 rad).
        const double step = dp.cwiseAbs().maxCoeff();
        if (!std::isfinite(step)) return std::string("the fit diverged");
        if (step < 1e-13) {
          converged = true;
          break;
        }
      }
      if (!converged) return fmt::format("the fit did not converge in {} steps", options.max_iterations);
      linearize();
      if (pass + 1 == passes) break;
      // Feasible GLS: re-estimate the variances from the residuals, each
      // squared residual divided by 1 - its leverage (so that its expectation
      // is the node's variance).
      const Eigen::VectorXd w = var.cwiseInverse();
      const Eigen::MatrixXd ainv = a.inverse();
      Eigen::VectorXd q(static_cast<Eigen::Index>(n)), keep(static_cast<Eigen::Index>(n));
      for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k) {
        const double h = w[k] * jac.row(k).dot(ainv * jac.row(k).transpose());
        keep[k] = std::max(1e-3, 1.0 - h);
        q[k] = f[k] * f[k] / keep[k];
      }
      if (options.weighting == ModelWeighting::per_row) {
        for (std::size_t i = 0; i < table.rows.size(); ++i) {
          double sq = 0, d = 0;
          for (std::size_t k = 0; k < n; ++k)
            if (nodes[k].row == i) {
              sq += f[static_cast<Eigen::Index>(k)] * f[static_cast<Eigen::Index>(k)];
              d += keep[static_cast<Eigen::Index>(k)];
            }
          const double v = std::max(sq / d, 1e-24);
          for (std::size_t k = 0; k < n; ++k)
            if (nodes[k].row == i) var[static_cast<Eigen::Index>(k)] = v;
        }
      } else {
        // q ~ A + C / sin^2, weighted by the current variance (the sd of a
        // squared normal residual is sqrt(2) times its variance); A, C >= 0.
        Eigen::MatrixXd m(static_cast<Eigen::Index>(n), 2);
        Eigen::VectorXd wq(static_cast<Eigen::Index>(n));
        for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k) {
          const double sn = nodes[static_cast<std::size_t>(k)].sin_inc;
          m(k, 0) = 1.0 / var[k];
          m(k, 1) = 1.0 / (sn * sn * var[k]);
          wq[k] = q[k] / var[k];
        }
        Eigen::Vector2d ac = m.colPivHouseholderQr().solve(wq);
        if (ac[0] < 0 || ac[1] < 0) {  // one term only: the better of the two
          const double c_only = m.col(1).dot(wq) / m.col(1).squaredNorm();
          const double a_only = m.col(0).dot(wq) / m.col(0).squaredNorm();
          const double rc = (wq - c_only * m.col(1)).squaredNorm(), ra = (wq - a_only * m.col(0)).squaredNorm();
          ac = rc <= ra ? Eigen::Vector2d(0.0, std::max(c_only, 0.0)) : Eigen::Vector2d(std::max(a_only, 0.0), 0.0);
        }
        for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k) {
          const double sn = nodes[static_cast<std::size_t>(k)].sin_inc;
          var[k] = std::max(ac[0] + ac[1] / (sn * sn), 1e-24);
        }
      }
    }
    return std::nullopt;
  };
  // Covariance of the free parameters, scaled by the weighted residual variance.
  auto covariance = [&](std::size_t dof) {
    const double s2 = var.cwiseInverse().dot(f.cwiseProduct(f)) / static_cast<double>(dof);
    Eigen::MatrixXd c = s2 * a.inverse();
    c = 0.5 * (c + c.transpose()).eval();  // exactly symmetric, as the table's reader requires
    if (!with_mu) {
      c.middleRows(2, 2).setZero();
      c.middleCols(2, 2).setZero();
    }
    return std::pair{c, s2};
  };

  if (options.tilt == TiltTerm::never) {
    with_mu = false;
  }
  if (const auto err = solve()) return refuse(*err);
  std::size_t dof = n - n_par + (with_mu ? 0 : 2);
  auto [cov, s2] = covariance(dof);
  // The tilt's Wald statistic mu' C_mu^-1 mu (chi-square, 2 dof, when mu = 0).
  double wald = 0;
  std::array<double, 2> mu_full{}, mu_full_sd{};
  if (with_mu) {
    const Eigen::Vector2d mu = p.segment(2, 2);
    wald = mu.dot(cov.block(2, 2, 2, 2).ldlt().solve(mu));
    mu_full = {mu[0], mu[1]};
    mu_full_sd = {std::sqrt(cov(2, 2)), std::sqrt(cov(3, 3))};
  }
  const double condition = scaled_condition(a);
  Eigen::MatrixXd jb;
  {
    Eigen::VectorXd fb;
    residuals(nodes, p, true, fb, jb);  // the same solution, columns of (b, mu)
  }
  const double condition_b_mu = scaled_condition(jb.transpose() * var.cwiseInverse().asDiagonal() * jb);
  bool tilt_fitted = with_mu;
  if (options.tilt == TiltTerm::automatic && wald < kTiltWaldThreshold) {
    with_mu = false;  // not significant: refit with mu = 0, which the correction then uses
    p[2] = p[3] = 0.0;
    if (const auto err = solve()) return refuse(*err);
    dof = n - n_par + 2;
    std::tie(cov, s2) = covariance(dof);
    tilt_fitted = false;
  }

  constexpr const char* term_names[4] = {"d0_x", "d0_y", "mu_x", "mu_y"};
  for (Eigen::Index k = 0; k < 4; ++k) {
    if (!(std::abs(p[k]) <= max_model_term))
      return refuse(fmt::format("the fitted {} = {:.4g} exceeds {}: not a residual error of a calibrated tool",
                                term_names[k], p[k], max_model_term));
    // The bound the table's reader holds the covariance to.
    if (!(cov(k, k) <= max_model_variance))
      return refuse(fmt::format("the fit does not determine {}: its sd {:.4g} exceeds {}", term_names[k],
                                std::sqrt(cov(k, k)), max_model_term));
  }
  ResidualModel m;
  m.d0 = {p[0], p[1]};
  m.mu = {p[2], p[3]};
  for (Eigen::Index k = 0; k < 4; ++k)
    for (Eigen::Index l = 0; l < 4; ++l) m.covariance[k][l] = cov(k, l);
  m.tilt_fitted = tilt_fitted;
  m.tilt_wald = wald;
  m.mu_full = mu_full;
  m.mu_full_sd = mu_full_sd;
  m.weighting = weighting_name(options.weighting);
  m.nodes = n;
  m.dof = dof;
  m.iterations = steps;
  m.sigma_scale = std::sqrt(s2);
  m.condition = condition;
  m.condition_b_mu = condition_b_mu;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    ResidualModelRow r;
    r.tilt = table.rows[i].tilt;
    r.inc_deg = table.rows[i].inc_deg;
    double sf = 0, sv = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (nodes[k].row == i) {
        sf += f[static_cast<Eigen::Index>(k)] * f[static_cast<Eigen::Index>(k)];
        sv += s2 * var[static_cast<Eigen::Index>(k)];
      }
    r.fit_rms_deg = rad2deg * std::sqrt(sf / static_cast<double>(n_rolls));
    r.sigma_deg = rad2deg * std::sqrt(sv / static_cast<double>(n_rolls));
    m.rows.push_back(r);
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
  const auto res = table_residuals(table, m);
  const std::size_t n_rows = table.rows.size();
  std::vector<double> sse_roll(n_rows, 0.0), sse_row(n_rows, 0.0), sse_zero(n_rows, 0.0);
  auto surface = [&](std::size_t skip_row, std::size_t skip_roll) {
    std::vector<std::vector<GridNode>> rows;
    for (std::size_t i = 0; i < n_rows; ++i) {
      if (i == skip_row) continue;
      std::vector<GridNode> row;
      for (std::size_t l = 0; l < n_rolls; ++l)
        if (l != skip_roll) {
          const auto& nd = table.rows[i].nodes[l];
          row.push_back({deg_to_rad(nd.inc_deg), deg_to_rad(nd.tf_deg), res[i][l]});
        }
      rows.push_back(std::move(row));
    }
    return SplineSurface(NodeGrid(std::move(rows)), SplineOptions{Extrapolation::hold, SlopeLimit::hyman});
  };
  auto add_error = [&](const SplineSurface& s, std::size_t i, std::size_t j, std::vector<double>& sse) {
    const auto& nd = table.rows[i].nodes[j];
    const double e = s.evaluate(deg_to_rad(nd.inc_deg), deg_to_rad(nd.tf_deg)).value - res[i][j];
    sse[i] += e * e;
  };
  bool loo_ok = n_rolls > 3 && n_rows > 2;
  if (loo_ok) {
    try {
      for (std::size_t j = 0; j < n_rolls; ++j) {
        const SplineSurface s = surface(n_rows, j);
        for (std::size_t i = 0; i + 1 < n_rows; ++i) add_error(s, i, j, sse_roll);
      }
      for (std::size_t i = 0; i + 1 < n_rows; ++i) {
        const SplineSurface s = surface(i, n_rolls);
        for (std::size_t j = 0; j < n_rolls; ++j) add_error(s, i, j, sse_row);
      }
    } catch (const DataError&) {
      loo_ok = false;  // a table that cannot be interpolated: no residual is added
    }
  }
  for (std::size_t i = 0; i < n_rows; ++i) {
    for (double v : res[i]) sse_zero[i] += v * v;
    ResidualModelRow& r = m.rows[i];
    const double nr = static_cast<double>(n_rolls);
    r.residual_rms_deg = std::sqrt(sse_zero[i] / nr);
    r.roll_out_rms_deg = loo_ok ? std::sqrt(sse_roll[i] / nr) : r.residual_rms_deg;
    r.row_out_rms_deg = loo_ok ? std::sqrt(sse_row[i] / nr) : r.residual_rms_deg;
    r.gate = (loo_ok && i + 1 < n_rows && sse_row[i] < kGateShare * sse_zero[i]) ? 1.0 : 0.0;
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
