#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <set>

#include <plumb/core/base_fit.hpp>
#include <plumb/core/error.hpp>

namespace plumb {

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double rad_to_deg_v = 180.0 / std::numbers::pi;
constexpr std::size_t min_shots = 12;
/// The most shots one fit takes: a calibration is tens to hundreds of shots
/// (the fit of 10,000 takes seconds).
constexpr std::size_t max_shots = 10000;
/// The most folds of the cross-validation: beyond this many groups, fold k
/// leaves out every group whose index is k modulo it.
constexpr std::size_t max_folds = 20;
/// A shot whose |G| is more than this factor from the median of the shots'
/// is no reading of gravity (mixed units, a bad reading): an accelerometer's
/// offset is a small fraction of g. (A magnetometer's raw |B| is not
/// checked so: its hard-iron offset may be as large as the field itself.)
constexpr double max_gravity_factor = 3.0;
/// A group's rolls must cover at least this arc to find its roll axis.
constexpr double min_roll_span_deg = 30.0;

Vector3d eig(const Vec3<double>& v) { return {v.x, v.y, v.z}; }
Vec3<double> vec(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Triple triple(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Matrix3 matrix3(const Matrix3d& m) {
  Matrix3 out{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = m(r, c);
  return out;
}

Matrix3d skew(const Vector3d& u) {
  Matrix3d s;
  s << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return s;
}

Matrix3d exp_rotation(const Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-300) return Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

Vector3d earth_magnetic(double dip) { return {std::cos(dip), 0.0, std::sin(dip)}; }

/// The shots as the fit sees them: dimensionless readings (raw / the triad's
/// scale) and their groups.
struct Problem {
  std::vector<Vector3d> g, m;                    ///< raw / scale
  std::vector<std::vector<std::size_t>> groups;  ///< indices, each of at least two shots
  std::vector<std::size_t> free;                 ///< free shots
  std::vector<std::string> group_names;          ///< per group
  double g_scale = 1.0, m_scale = 1.0;
};

/// The fit's global parameters (dimensionless).
struct Globals {
  Matrix3d kg = Matrix3d::Identity(), km = Matrix3d::Identity();
  Vector3d bg = Vector3d::Zero(), bm = Vector3d::Zero();
  Vector3d qg = Vector3d::Zero(), qm = Vector3d::Zero();
  Vector3d cg = Vector3d::Zero(), cm = Vector3d::Zero();
  double dip = 0.0;
};

/// The layout of the global parameter vector for a model.
struct Layout {
  bool quad_g, quad_m, cub_g, cub_m;
  explicit Layout(BaseModel model)
      : quad_g(base_model_has_quadratic(model, false)),
        quad_m(base_model_has_quadratic(model, true)),
        cub_g(base_model_has_cubic(model, false)),
        cub_m(base_model_has_cubic(model, true)) {}
  // accelerometer: 8 matrix entries (xy block symmetric), 3 offset, [3 quad], [3 cubic]
  std::size_t g_size() const { return 11 + (quad_g ? 3 : 0) + (cub_g ? 3 : 0); }
  std::size_t m_size() const { return 12 + (quad_m ? 3 : 0) + (cub_m ? 3 : 0); }
  std::size_t size() const { return g_size() + m_size() + 1; }

  void update(Globals& p, const VectorXd& d) const {
    std::size_t k = 0;
    p.kg(0, 0) += d[k++];
    p.kg(0, 1) += d[k];
    p.kg(1, 0) += d[k++];
    p.kg(0, 2) += d[k++];
    p.kg(1, 1) += d[k++];
    p.kg(1, 2) += d[k++];
    p.kg(2, 0) += d[k++];
    p.kg(2, 1) += d[k++];
    p.kg(2, 2) += d[k++];
    for (int i = 0; i < 3; ++i) p.bg[i] += d[k++];
    if (quad_g)
      for (int i = 0; i < 3; ++i) p.qg[i] += d[k++];
    if (cub_g)
      for (int i = 0; i < 3; ++i) p.cg[i] += d[k++];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.km(r, c) += d[k++];
    for (int i = 0; i < 3; ++i) p.bm[i] += d[k++];
    if (quad_m)
      for (int i = 0; i < 3; ++i) p.qm[i] += d[k++];
    if (cub_m)
      for (int i = 0; i < 3; ++i) p.cm[i] += d[k++];
    p.dip += d[k++];
  }
};

Vector3d nonlinear(const Vector3d& v, const Vector3d& q, const Vector3d& c) {
  const Vector3d v2 = v.cwiseProduct(v);
  return v + q.cwiseProduct(v2) + c.cwiseProduct(v2.cwiseProduct(v));
}

/// The 6 x n Jacobian of one shot's residual with respect to the globals.
void global_jacobian(const Layout& L, const Globals& p, const Vector3d& g, const Vector3d& m, const Matrix3d& Rt,
                     Eigen::Ref<MatrixXd> J) {
  J.setZero();
  const Vector3d wg = nonlinear(g, p.qg, p.cg) - p.bg;
  const Vector3d wm = nonlinear(m, p.qm, p.cm) - p.bm;
  std::size_t k = 0;
  // accelerometer matrix: (0,0), (0,1)=(1,0), (0,2), (1,1), (1,2), (2,0), (2,1), (2,2)
  J(0, k++) = wg[0];
  J(0, k) = wg[1];
  J(1, k++) = wg[0];
  J(0, k++) = wg[2];
  J(1, k++) = wg[1];
  J(1, k++) = wg[2];
  J(2, k++) = wg[0];
  J(2, k++) = wg[1];
  J(2, k++) = wg[2];
  J.block<3, 3>(0, k) = -p.kg;
  k += 3;
  if (L.quad_g) {
    for (int i = 0; i < 3; ++i) J.block<3, 1>(0, k + i) = p.kg.col(i) * g[i] * g[i];
    k += 3;
  }
  if (L.cub_g) {
    for (int i = 0; i < 3; ++i) J.block<3, 1>(0, k + i) = p.kg.col(i) * g[i] * g[i] * g[i];
    k += 3;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) J(3 + r, k++) = wm[c];
  J.block<3, 3>(3, k) = -p.km;
  k += 3;
  if (L.quad_m) {
    for (int i = 0; i < 3; ++i) J.block<3, 1>(3, k + i) = p.km.col(i) * m[i] * m[i];
    k += 3;
  }
  if (L.cub_m) {
    for (int i = 0; i < 3; ++i) J.block<3, 1>(3, k + i) = p.km.col(i) * m[i] * m[i] * m[i];
    k += 3;
  }
  J.block<3, 1>(3, k) = -Rt * Vector3d(-std::sin(p.dip), 0.0, std::cos(p.dip));
}

/// A shot's residual (6): calibrated unit vectors minus the attitude's.
Eigen::Matrix<double, 6, 1> residual(const Globals& p, const Vector3d& g, const Vector3d& m, const Matrix3d& Rt) {
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = p.kg * (nonlinear(g, p.qg, p.cg) - p.bg) - Rt.col(2);
  r.tail<3>() = p.km * (nonlinear(m, p.qm, p.cm) - p.bm) - Rt * earth_magnetic(p.dip);
  return r;
}

/// The nuisance attitudes: per group a direction Q and a roll per shot (the
/// first one's fixed at 0), per free shot a rotation.
struct Attitudes {
  std::vector<Matrix3d> q;                ///< per group (tool to earth)
  std::vector<std::vector<double>> roll;  ///< per group, per shot
  std::vector<Matrix3d> r;                ///< per free shot

  Matrix3d group_shot(std::size_t k, std::size_t j) const { return q[k] * rot_z(roll[k][j]); }
};

double cost(const Problem& P, const Globals& p, const Attitudes& A) {
  double s = 0.0;
  for (std::size_t k = 0; k < P.groups.size(); ++k)
    for (std::size_t j = 0; j < P.groups[k].size(); ++j) {
      const auto i = P.groups[k][j];
      s += residual(p, P.g[i], P.m[i], A.group_shot(k, j).transpose()).squaredNorm();
    }
  for (std::size_t f = 0; f < P.free.size(); ++f) {
    const auto i = P.free[f];
    s += residual(p, P.g[i], P.m[i], A.r[f].transpose()).squaredNorm();
  }
  return s;
}

/// The normal equations, the attitudes eliminated: S dg = rhs, and what the
/// back-substitution needs.
struct Reduced {
  MatrixXd S;
  VectorXd rhs;
  std::vector<MatrixXd> hbb_inv, hgb;  ///< per block
  std::vector<VectorXd> gb;
};

/// One pass over the shots: builds the Schur-reduced system with damping
/// lambda (Marquardt: lambda times the diagonal).
Reduced reduce(const Problem& P, const Layout& L, const Globals& p, const Attitudes& A, double lambda) {
  const auto n = static_cast<Eigen::Index>(L.size());
  MatrixXd Hgg = MatrixXd::Zero(n, n);
  VectorXd gg = VectorXd::Zero(n);
  Reduced R;
  MatrixXd Jg(6, n);
  const Vector3d eg(0, 0, 1);
  auto add_block = [&](const MatrixXd& Hbb, const MatrixXd& Hgb, const VectorXd& gb) {
    MatrixXd Hd = Hbb;
    Hd.diagonal() *= (1.0 + lambda);
    Hd.diagonal().array() += 1e-12;
    MatrixXd inv = Hd.ldlt().solve(MatrixXd::Identity(Hd.rows(), Hd.cols()));
    R.hbb_inv.push_back(inv);
    R.hgb.push_back(Hgb);
    R.gb.push_back(gb);
  };
  for (std::size_t k = 0; k < P.groups.size(); ++k) {
    const auto& idx = P.groups[k];
    const auto nb = static_cast<Eigen::Index>(3 + idx.size() - 1);
    MatrixXd Hbb = MatrixXd::Zero(nb, nb), Hgb = MatrixXd::Zero(n, nb);
    VectorXd gb = VectorXd::Zero(nb);
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const auto i = idx[j];
      const Matrix3d Rz = rot_z(A.roll[k][j]);
      const Matrix3d Rt = (A.q[k] * Rz).transpose();
      const auto r = residual(p, P.g[i], P.m[i], Rt);
      global_jacobian(L, p, P.g[i], P.m[i], Rt, Jg);
      MatrixXd Jb = MatrixXd::Zero(6, nb);
      const Vector3d wg = A.q[k].transpose() * eg, wm = A.q[k].transpose() * earth_magnetic(p.dip);
      Jb.block<3, 3>(0, 0) = -Rz.transpose() * skew(wg);
      Jb.block<3, 3>(3, 0) = -Rz.transpose() * skew(wm);
      if (j > 0) {
        const Vector3d ug = Rt.col(2), um = Rt * earth_magnetic(p.dip);
        Jb.block<3, 1>(0, 3 + j - 1) = -ug.cross(Vector3d::UnitZ());
        Jb.block<3, 1>(3, 3 + j - 1) = -um.cross(Vector3d::UnitZ());
      }
      Hgg += Jg.transpose() * Jg;
      gg += Jg.transpose() * r;
      Hbb += Jb.transpose() * Jb;
      Hgb += Jg.transpose() * Jb;
      gb += Jb.transpose() * r;
    }
    add_block(Hbb, Hgb, gb);
  }
  for (std::size_t f = 0; f < P.free.size(); ++f) {
    const auto i = P.free[f];
    const Matrix3d Rt = A.r[f].transpose();
    const auto r = residual(p, P.g[i], P.m[i], Rt);
    global_jacobian(L, p, P.g[i], P.m[i], Rt, Jg);
    MatrixXd Jb(6, 3);
    Jb.block<3, 3>(0, 0) = -skew(Rt.col(2));
    Jb.block<3, 3>(3, 0) = -skew(Rt * earth_magnetic(p.dip));
    Hgg += Jg.transpose() * Jg;
    gg += Jg.transpose() * r;
    add_block(Jb.transpose() * Jb, Jg.transpose() * Jb, Jb.transpose() * r);
  }
  MatrixXd Hd = Hgg;
  Hd.diagonal() *= (1.0 + lambda);
  R.S = Hd;
  R.rhs = -gg;
  for (std::size_t b = 0; b < R.hbb_inv.size(); ++b) {
    const MatrixXd t = R.hgb[b] * R.hbb_inv[b];
    R.S -= t * R.hgb[b].transpose();
    R.rhs += t * R.gb[b];
  }
  return R;
}

void apply_step(const Problem& P, const Layout& L, const Reduced& R, const VectorXd& dg, Globals& p, Attitudes& A) {
  L.update(p, dg);
  std::size_t b = 0;
  for (std::size_t k = 0; k < P.groups.size(); ++k, ++b) {
    const VectorXd db = R.hbb_inv[b] * (-R.gb[b] - R.hgb[b].transpose() * dg);
    A.q[k] = A.q[k] * exp_rotation(db.head<3>());
    for (std::size_t j = 1; j < P.groups[k].size(); ++j) A.roll[k][j] += db[static_cast<Eigen::Index>(3 + j - 1)];
  }
  for (std::size_t f = 0; f < P.free.size(); ++f, ++b) {
    const VectorXd db = R.hbb_inv[b] * (-R.gb[b] - R.hgb[b].transpose() * dg);
    A.r[f] = A.r[f] * exp_rotation(db.head<3>());
  }
}

/// Attitude (tool to earth) from calibrated unit vectors: down = g,
/// east = g x m, north = east x down.
std::optional<Matrix3d> attitude(const Vector3d& g, const Vector3d& m) {
  const double gn = g.stableNorm();
  if (!(gn > 0.0)) return std::nullopt;
  const Vector3d d = g / gn;
  const double mn = m.stableNorm();
  if (!(mn > 0.0)) return std::nullopt;
  Vector3d e = d.cross(m / mn);
  if (!(e.norm() > 1e-12)) return std::nullopt;
  e.normalize();
  const Vector3d n = e.cross(d);
  Matrix3d Rt;  // columns: north, east, down in the tool frame
  Rt.col(0) = n;
  Rt.col(1) = e;
  Rt.col(2) = d;
  return Matrix3d(Rt.transpose());
}

/// A triad's ellipsoid: the symmetric K and centre b with |K (v - b)| = 1 in
/// the least-squares sense. nullopt when the readings do not determine one.
struct Ellipsoid {
  Matrix3d k;
  Vector3d centre;
};
std::optional<Ellipsoid> fit_ellipsoid(const std::vector<Vector3d>& v) {
  MatrixXd A(static_cast<Eigen::Index>(v.size()), 9);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& x = v[i];
    A.row(static_cast<Eigen::Index>(i)) << x[0] * x[0], x[1] * x[1], x[2] * x[2], 2 * x[0] * x[1], 2 * x[0] * x[2],
        2 * x[1] * x[2], 2 * x[0], 2 * x[1], 2 * x[2];
  }
  Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv[8] > 1e-6 * sv[0])) return std::nullopt;
  const VectorXd c = svd.solve(VectorXd::Ones(A.rows()));
  Matrix3d M;
  M << c[0], c[3], c[4], c[3], c[1], c[5], c[4], c[5], c[2];
  const Vector3d lin(c[6], c[7], c[8]);
  Eigen::LDLT<Matrix3d> ldlt(M);
  const Vector3d centre = -ldlt.solve(lin);
  const double rhs = 1.0 + centre.dot(M * centre);
  if (!(rhs > 0.0)) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(M / rhs);
  if (!(es.eigenvalues().minCoeff() > 0.0)) return std::nullopt;
  const Matrix3d k = es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  return Ellipsoid{k, centre};
}

/// The roll axis of a group's calibrated unit vectors: the normal n of the
/// plane n . v = 1 through them (either sign).
std::optional<Vector3d> roll_axis(const std::vector<Vector3d>& v) {
  if (v.size() < 3) return std::nullopt;
  MatrixXd A(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) A.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Vector3d n = svd.solve(VectorXd::Ones(A.rows()));
  if (!(n.norm() > 0.0) || !n.allFinite()) return std::nullopt;
  return Vector3d(n.normalized());
}

/// The smallest rotation taking unit a onto unit b.
Matrix3d rotation_onto(const Vector3d& a, const Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

/// The arc (deg) a set of angles covers: 360 minus the largest gap.
double arc_span_deg(std::vector<double> a) {
  if (a.size() < 2) return 0.0;
  for (auto& x : a) x = std::fmod(std::fmod(x, 2 * std::numbers::pi) + 2 * std::numbers::pi, 2 * std::numbers::pi);
  std::sort(a.begin(), a.end());
  double gap = a.front() + 2 * std::numbers::pi - a.back();
  for (std::size_t i = 1; i < a.size(); ++i) gap = std::max(gap, a[i] - a[i - 1]);
  return (2 * std::numbers::pi - gap) * rad_to_deg_v;
}

/// The state of one fit.
struct Fit {
  Globals p;
  Attitudes a;
  double cost = 0.0;
  int iterations = 0;
  MatrixXd covariance;  ///< of the globals, sigma^2 S^-1
  double sigma2 = 0.0;
};

/// The initial calibration: each triad's ellipsoid, rotated so that the
/// groups' mean roll axis is z; the magnetometer turned about z to the roll
/// that keeps the dip most constant.
Globals initial_globals(const Problem& P, const std::string& source) {
  const auto eg = fit_ellipsoid(P.g);
  if (!eg)
    throw DataError(source, 0,
                    "the accelerometer readings do not determine its scale in every direction (the shots lie in "
                    "one plane, or too few directions): add shots pointing in other directions");
  const auto em = fit_ellipsoid(P.m);
  if (!em)
    throw DataError(source, 0,
                    "the magnetometer readings do not determine its scale in every direction (the shots lie in one "
                    "plane, or too few directions): add shots pointing in other directions");
  Globals p;
  p.kg = eg->k;
  p.bg = eg->centre;
  p.km = em->k;
  p.bm = em->centre;
  // The tool axis of each triad: the groups' roll axes, weighted by size.
  Vector3d ag = Vector3d::Zero(), am = Vector3d::Zero();
  for (std::size_t k = 0; k < P.groups.size(); ++k) {
    std::vector<Vector3d> vg, vm;
    for (auto i : P.groups[k]) {
      vg.push_back((p.kg * (P.g[i] - p.bg)).normalized());
      vm.push_back((p.km * (P.m[i] - p.bm)).normalized());
    }
    const auto ng = roll_axis(vg), nm = roll_axis(vm);
    if (!ng || !nm) continue;
    // a group whose rolls do not turn has no roll axis to speak of
    std::vector<double> phi;
    for (const auto& v : vg) phi.push_back(std::atan2(v.x() - ng->x() * ng->dot(v), v.y() - ng->y() * ng->dot(v)));
    if (arc_span_deg(phi) < min_roll_span_deg) continue;
    // one sign for every group: the tool axis is one direction in each triad's frame
    const double sg = ag.norm() > 0 ? (ag.dot(*ng) < 0 ? -1.0 : 1.0) : (ng->z() < 0 ? -1.0 : 1.0);
    const double sm = am.norm() > 0 ? (am.dot(*nm) < 0 ? -1.0 : 1.0) : (nm->dot(sg * *ng) < 0 ? -1.0 : 1.0);
    ag += double(vg.size()) * sg * *ng;
    am += double(vm.size()) * sm * *nm;
  }
  if (!(ag.norm() > 0.0) || !(am.norm() > 0.0)) {
    std::string names;
    for (std::size_t k = 0; k < P.groups.size(); ++k) names += (names.empty() ? "" : ", ") + P.group_names[k];
    throw DataError(source, 0,
                    fmt::format("no group's rolls turn the tool by {} deg or more about its axis (groups: {}): the "
                                "tool axis cannot be found",
                                min_roll_span_deg, names));
  }
  // plumb's tool axis is the mapped frame's z, pointing down-hole: the roll
  // axis must lie near it (else the mapping is not plumb's, and which way is
  // down-hole is not known)
  ag.normalize();
  if (std::abs(ag.z()) < std::cos(std::numbers::pi / 4))
    throw DataError(
        source, 0,
        fmt::format("the groups' roll axis is ({:.3f}, {:.3f}, {:.3f}) in the accelerometer's frame, {:.0f} "
                    "deg from z: plumb's tool axis is z (docs/conventions.md): map the axes so that z is "
                    "the tool axis (--axes)",
                    ag.x(), ag.y(), ag.z(), std::acos(std::abs(ag.z())) * rad_to_deg_v));
  if (ag.z() < 0) {
    ag = -ag;
    am = -am;
  }
  p.kg = rotation_onto(ag, Vector3d::UnitZ()) * p.kg;
  p.km = rotation_onto(am.normalized(), Vector3d::UnitZ()) * p.km;
  // The magnetometer's roll about z relative to the accelerometer: the one
  // that keeps g . m most constant (a scan, then the fit refines it).
  double best = -1, best_var = 1e300;
  for (int step = 0; step < 360; ++step) {
    const Matrix3d Rz = rot_z(step * std::numbers::pi / 180.0);
    double s = 0, s2 = 0;
    for (std::size_t i = 0; i < P.g.size(); ++i) {
      const double d = (p.kg * (P.g[i] - p.bg)).normalized().dot((Rz * p.km * (P.m[i] - p.bm)).normalized());
      s += d;
      s2 += d * d;
    }
    const double n = double(P.g.size());
    const double var = s2 / n - (s / n) * (s / n);
    if (var < best_var) {
      best_var = var;
      best = step;
    }
  }
  p.km = rot_z(best * std::numbers::pi / 180.0) * p.km;
  // The accelerometer's convention: a symmetric x-y block (the roll zero).
  const double asym = std::atan2(p.kg(1, 0) - p.kg(0, 1), p.kg(0, 0) + p.kg(1, 1));
  p.kg = rot_z(-asym) * p.kg;
  p.km = rot_z(-asym) * p.km;
  double dip_sum = 0;
  for (std::size_t i = 0; i < P.g.size(); ++i)
    dip_sum += std::asin(
        std::clamp((p.kg * (P.g[i] - p.bg)).normalized().dot((p.km * (P.m[i] - p.bm)).normalized()), -1.0, 1.0));
  p.dip = dip_sum / double(P.g.size());
  return p;
}

Attitudes initial_attitudes(const Problem& P, const Globals& p) {
  Attitudes A;
  auto shot_attitude = [&](std::size_t i) {
    const auto R = attitude(p.kg * (P.g[i] - p.bg), p.km * (P.m[i] - p.bm));
    return R ? *R : Matrix3d::Identity();
  };
  for (const auto& idx : P.groups) {
    const Matrix3d Q = shot_attitude(idx.front());
    A.q.push_back(Q);
    std::vector<double> rolls{0.0};
    for (std::size_t j = 1; j < idx.size(); ++j) {
      const Matrix3d rel = Q.transpose() * shot_attitude(idx[j]);
      rolls.push_back(std::atan2(rel(1, 0), rel(0, 0)));
    }
    A.roll.push_back(rolls);
  }
  for (auto i : P.free) A.r.push_back(shot_attitude(i));
  return A;
}

Fit levenberg_marquardt(const Problem& P, const Layout& L, Globals p, Attitudes A) {
  Fit F;
  double c = cost(P, p, A);
  double lambda = 1e-3;
  int it = 0;
  for (; it < 200; ++it) {  // 200: as Heeb's algorithm; a good start converges in 5-50
    const auto R = reduce(P, L, p, A, lambda);
    const VectorXd dg = R.S.ldlt().solve(R.rhs);
    Globals p2 = p;
    Attitudes A2 = A;
    apply_step(P, L, R, dg, p2, A2);
    const double c2 = cost(P, p2, A2);
    if (std::isfinite(c2) && c2 <= c) {
      const bool converged = c - c2 <= 1e-15 * std::max(c, 1e-300) + 1e-300;
      p = p2;
      A = A2;
      c = c2;
      lambda = std::max(lambda / 10, 1e-12);
      if (converged) break;
    } else {
      lambda *= 10;
      if (lambda > 1e12) break;
    }
  }
  F.p = p;
  F.a = A;
  F.cost = c;
  F.iterations = it;
  const auto R = reduce(P, L, p, A, 0.0);
  std::size_t nuisance = 3 * P.free.size();
  for (const auto& g : P.groups) nuisance += 3 + g.size() - 1;
  const double dof = 6.0 * double(P.g.size()) - double(L.size() + nuisance);
  F.sigma2 = dof > 0 ? c / dof : 0.0;
  F.covariance = F.sigma2 * R.S.ldlt().solve(MatrixXd::Identity(R.S.rows(), R.S.cols()));
  return F;
}

/// The calibration in the tool's input units from the dimensionless fit.
BaseCalibration to_calibration(const Globals& p, const Problem& P, BaseModel model) {
  BaseCalibration cal;
  cal.model = model;
  auto triad = [](const Matrix3d& k, const Vector3d& b, const Vector3d& q, const Vector3d& c, double s) {
    TriadCalibration t;
    const Matrix3d unit = k / s;  // per input unit
    const double det = unit.determinant();
    const double mag = 1.0 / std::cbrt(det);
    t.matrix = matrix3(unit * mag);
    t.offset = triple(b * s);
    t.quadratic = triple(q);
    t.cubic = triple(c);
    t.scale = s;
    t.magnitude = mag;
    return t;
  };
  cal.accelerometer = triad(p.kg, p.bg, p.qg, p.cg, P.g_scale);
  cal.magnetometer = triad(p.km, p.bm, p.qm, p.cm, P.m_scale);
  cal.dip_rad = p.dip;
  return cal;
}

/// The flat vector of what BASE.json reports, from the globals (for the
/// propagation of the covariance).
VectorXd reported(const Globals& p, const Problem& P, BaseModel model) {
  const auto cal = to_calibration(p, P, model);
  VectorXd out(2 * 19 + 1);
  Eigen::Index k = 0;
  for (const auto* t : {&cal.accelerometer, &cal.magnetometer}) {
    for (const auto& row : t->matrix)
      for (double x : row) out[k++] = x;
    for (double x : t->offset) out[k++] = x;
    for (double x : t->quadratic) out[k++] = x;
    for (double x : t->cubic) out[k++] = x;
    out[k++] = t->magnitude;
  }
  out[k++] = cal.dip_rad;
  return out;
}

Problem make_problem(const std::vector<BaseShot>& shots, const std::vector<std::size_t>& use) {
  Problem P;
  std::vector<double> gn, mn;
  for (auto i : use) {
    gn.push_back(eig(shots[i].gravity).stableNorm());
    mn.push_back(eig(shots[i].magnetic).stableNorm());
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  P.g_scale = median(gn);
  P.m_scale = median(mn);
  std::map<std::string, std::vector<std::size_t>> by_group;
  std::vector<std::string> order;
  for (std::size_t j = 0; j < use.size(); ++j) {
    const auto& s = shots[use[j]];
    P.g.push_back(eig(s.gravity) / P.g_scale);
    P.m.push_back(eig(s.magnetic) / P.m_scale);
    if (s.group.empty()) {
      P.free.push_back(j);
    } else {
      if (!by_group.count(s.group)) order.push_back(s.group);
      by_group[s.group].push_back(j);
    }
  }
  for (const auto& name : order) {
    const auto& idx = by_group[name];
    if (idx.size() >= 2) {
      P.groups.push_back(idx);
      P.group_names.push_back(name);
    } else
      P.free.push_back(idx.front());
  }
  return P;
}

Fit fit_problem(const Problem& P, BaseModel model, const std::string& source) {
  const Layout L(model);
  const Globals p0 = initial_globals(P, source);
  const Attitudes a0 = initial_attitudes(P, p0);
  return levenberg_marquardt(P, L, p0, a0);
}

/// Whether a fit is one plumb can accept: both matrices proper (a reflection
/// undoes a reversed axis, which the axis mapping must fix instead) and a
/// misfit below ~6 deg rms (delta 10).
bool acceptable(const Fit& F, std::size_t shots) {
  // the fitted |G| and |B| (1/cbrt det K, in units of the shots' median
  // magnitude) must be of the shots' field: a degenerate solution is not
  const double dg = F.p.kg.determinant(), dm = F.p.km.determinant();
  const auto of_the_field = [](double det) {
    const double magnitude = 1.0 / std::cbrt(det);
    return magnitude > 1.0 / 3.0 && magnitude < 3.0;
  };
  return dg > 0 && dm > 0 && of_the_field(dg) && of_the_field(dm) && 100.0 * std::sqrt(F.cost / double(shots)) <= 10.0;
}

/// The rms angle (deg) between each shot's tool axis and their mean.
std::optional<double> direction_spread_deg(const std::vector<Vector3d>& axes) {
  if (axes.size() < 2) return std::nullopt;
  Vector3d mean = Vector3d::Zero();
  for (const auto& a : axes) mean += a;
  if (!(mean.norm() > 0)) return std::nullopt;
  mean.normalize();
  double s = 0;
  for (const auto& a : axes) {
    const double ang = std::atan2(a.cross(mean).norm(), a.dot(mean));
    s += ang * ang;
  }
  return std::sqrt(s / double(axes.size())) * rad_to_deg_v;
}

/// Leave-one-group-out: each group's direction spread under the calibration
/// fitted without its shots, and their rms over all held-out shots.
struct HeldOut {
  std::vector<std::optional<double>> per_group;
  std::optional<double> overall;
};
HeldOut leave_one_group_out(const std::vector<BaseShot>& shots, const std::vector<std::size_t>& use, const Problem& P,
                            BaseModel model, const std::string& source) {
  HeldOut h;
  h.per_group.assign(P.groups.size(), std::nullopt);
  if (P.groups.size() < 2) return h;
  double s = 0;
  std::size_t n = 0;
  const std::size_t folds = std::min(P.groups.size(), max_folds);
  for (std::size_t fold = 0; fold < folds; ++fold) {
    std::vector<std::size_t> rest;
    std::vector<bool> out(use.size(), false);
    for (std::size_t k = fold; k < P.groups.size(); k += folds)
      for (auto j : P.groups[k]) out[j] = true;
    for (std::size_t j = 0; j < use.size(); ++j)
      if (!out[j]) rest.push_back(use[j]);
    const Problem Pk = make_problem(shots, rest);
    if (Pk.groups.empty()) continue;
    Fit F;
    try {
      F = fit_problem(Pk, model, source);
    } catch (const DataError&) {
      continue;  // the others alone determine no calibration: no figure for these groups
    }
    if (!acceptable(F, Pk.g.size())) continue;
    const auto cal = to_calibration(F.p, Pk, model);
    for (std::size_t k = fold; k < P.groups.size(); k += folds) {
      std::vector<Vector3d> axes;
      for (auto j : P.groups[k]) {
        const auto& shot = shots[use[j]];
        const auto t = tool_axis_ned(cal.apply_gravity(shot.gravity), cal.apply_magnetic(shot.magnetic));
        if (t) axes.push_back(eig(*t));
      }
      const auto spread = direction_spread_deg(axes);
      h.per_group[k] = spread;
      if (spread) {
        s += *spread * *spread * double(axes.size());
        n += axes.size();
      }
    }
  }
  if (n > 0) h.overall = std::sqrt(s / double(n));
  return h;
}

std::string shot_label(const BaseShot& s) { return s.name.empty() ? fmt::format("line {}", s.line) : s.name; }

/// Refuses what no calibration can use.
void check_shots(const std::vector<BaseShot>& shots, const std::string& source) {
  if (shots.size() < min_shots)
    throw DataError(source, 0,
                    fmt::format("{} shots: a base calibration needs at least {} (24 parameters; 56 in 14 directions "
                                "is the usual set)",
                                shots.size(), min_shots));
  if (shots.size() > max_shots)
    throw DataError(
        source, 0,
        fmt::format("{} shots: one fit takes at most {} (a calibration is tens to hundreds)", shots.size(), max_shots));
  std::vector<double> gn, mn;
  for (const auto& s : shots) {
    if (!eig(s.gravity).allFinite() || !eig(s.magnetic).allFinite())
      throw DataError(source, s.line, fmt::format("shot {}: a reading is not a finite number", shot_label(s)));
    gn.push_back(eig(s.gravity).stableNorm());
    mn.push_back(eig(s.magnetic).stableNorm());
    if (!(gn.back() > 0.0) || !(mn.back() > 0.0) || !std::isfinite(gn.back()) || !std::isfinite(mn.back()))
      throw DataError(source, s.line,
                      fmt::format("shot {}: a triad reads zero, or beyond a double's range", shot_label(s)));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double g_med = median(gn);
  for (std::size_t i = 0; i < shots.size(); ++i)
    if (gn[i] > max_gravity_factor * g_med || gn[i] < g_med / max_gravity_factor)
      throw DataError(source, shots[i].line,
                      fmt::format("shot {}: its |G| is {:.3g} times the median of the shots': no reading of gravity "
                                  "(mixed units, or a bad reading: --drop {})",
                                  shot_label(shots[i]), gn[i] / g_med, shot_label(shots[i])));
}

/// Which reversed axis explains an unacceptable fit: for each triad, among
/// the flips of one of its axes that give an acceptable fit, the one whose
/// matrices are nearest the identity (flipping another axis of the triad
/// fits as well, with the triad turned 180 deg about it: the mapping is taken
/// to be right but for one sign). A tool and its mirror image calibrate
/// alike, so a reversed accelerometer axis and the same magnetometer axis
/// explain the shots equally: both are named ("gx or bx"). nullopt when no
/// flip fits.
std::optional<std::string> reversed_axis(const std::vector<BaseShot>& shots, const std::vector<std::size_t>& use,
                                         BaseModel model, const std::string& source) {
  static constexpr std::array<const char*, 6> names{"gx", "gy", "gz", "bx", "by", "bz"};
  std::array<std::optional<std::string>, 2> best;
  std::array<double, 2> best_distance{1e300, 1e300};
  for (int axis = 0; axis < 6; ++axis) {
    std::vector<BaseShot> flipped = shots;
    for (auto& s : flipped) {
      auto& v = axis < 3 ? s.gravity : s.magnetic;
      (axis % 3 == 0 ? v.x : axis % 3 == 1 ? v.y : v.z) *= -1;
    }
    try {
      const auto P = make_problem(flipped, use);
      const auto F = fit_problem(P, model, source);
      if (!acceptable(F, P.g.size())) continue;
      const double distance = (F.p.kg / std::cbrt(F.p.kg.determinant()) - Matrix3d::Identity()).norm() +
                              (F.p.km / std::cbrt(F.p.km.determinant()) - Matrix3d::Identity()).norm();
      const auto triad = static_cast<std::size_t>(axis / 3);
      if (distance < best_distance[triad]) {
        best_distance[triad] = distance;
        best[triad] = names[static_cast<std::size_t>(axis)];
      }
    } catch (const DataError&) {
    }
  }
  if (best[0] && best[1]) return *best[0] + " or " + *best[1];
  return best[0] ? best[0] : best[1];
}

/// The one shot whose removal lets the others fit an acceptable calibration,
/// among the 12 the ellipsoids fit worst; nullptr when none does.
const BaseShot* culprit(const std::vector<BaseShot>& shots, const std::vector<std::size_t>& use, BaseModel model,
                        const std::string& source) {
  const Problem P = make_problem(shots, use);
  const auto eg = fit_ellipsoid(P.g), em = fit_ellipsoid(P.m);
  std::vector<std::pair<double, std::size_t>> misfit;
  for (std::size_t j = 0; j < use.size(); ++j) {
    double e = 0;
    if (eg) e += std::abs((eg->k * (P.g[j] - eg->centre)).norm() - 1.0);
    if (em) e += std::abs((em->k * (P.m[j] - em->centre)).norm() - 1.0);
    if (!eg || !em) e += std::abs(P.g[j].norm() - 1.0) + std::abs(P.m[j].norm() - 1.0);
    misfit.push_back({-e, j});
  }
  std::sort(misfit.begin(), misfit.end());
  for (std::size_t c = 0; c < std::min<std::size_t>(12, misfit.size()); ++c) {
    std::vector<std::size_t> rest;
    for (std::size_t j = 0; j < use.size(); ++j)
      if (j != misfit[c].second) rest.push_back(use[j]);
    try {
      const Problem Pr = make_problem(shots, rest);
      if (Pr.groups.empty()) continue;
      if (acceptable(fit_problem(Pr, model, source), Pr.g.size())) return &shots[use[misfit[c].second]];
    } catch (const DataError&) {
    }
  }
  return nullptr;
}

}  // namespace

std::optional<Vec3<double>> tool_axis_ned(const Vec3<double>& g_cal, const Vec3<double>& m_cal) {
  const auto R = attitude(eig(g_cal), eig(m_cal));
  if (!R) return std::nullopt;
  return vec(R->col(2));
}

BaseFitResult fit_base(const std::vector<BaseShot>& shots, const BaseFitOptions& options) {
  const auto& source = options.source;
  check_shots(shots, source);
  std::vector<std::size_t> use(shots.size());
  for (std::size_t i = 0; i < shots.size(); ++i) use[i] = i;
  const Problem P = make_problem(shots, use);
  if (P.groups.empty())
    throw DataError(source, 0,
                    "no group of two or more shots: the tool axis cannot be found without shots that share one "
                    "direction at several rolls (give them a common value in the group column)");

  BaseFitResult result;
  BaseModel model = options.model.value_or(BaseModel::linear);
  if (!options.model) {
    if (P.groups.size() >= 2) {
      std::optional<double> best;
      for (const auto m : base_models) {
        ModelScore score;
        score.model = m;
        const auto F = fit_problem(P, m, source);
        score.delta = 100.0 * std::sqrt(F.cost / double(P.g.size()));
        score.held_out_direction_deg = leave_one_group_out(shots, use, P, m, source).overall;
        result.models.push_back(score);
        // a more complex model must cut the held-out error by 10 % to be chosen: less is
        // within the figure's own scatter (a few % between tumbles of one tool)
        if (score.held_out_direction_deg && (!best || *score.held_out_direction_deg < 0.9 * *best)) {
          best = score.held_out_direction_deg;
          model = m;
        }
      }
      result.model_chosen = true;
    } else {
      result.warnings.push_back(
          "one group: no cross-validation of the model (it needs two groups); the linear model is used");
    }
  }

  const Fit F = fit_problem(P, model, source);
  const double delta = 100.0 * std::sqrt(F.cost / double(P.g.size()));
  // A misfit of more than ~6 deg rms, or a matrix that reflects: name the
  // reversed axis when flipping one explains the shots.
  if (!acceptable(F, P.g.size())) {
    const auto axis = reversed_axis(shots, use, model, source);
    if (axis)
      throw DataError(source, 0,
                      fmt::format("the shots fit a calibration only with one axis reversed, {} (a tool and "
                                  "its mirror image calibrate alike, so the shots cannot tell which): check the "
                                  "signs of the axis mapping (--axes)",
                                  *axis));
    if (const auto bad = culprit(shots, use, model, source))
      throw DataError(source, bad->line,
                      fmt::format("the shots fit no calibration, but for shot {}: the others do without it (a bad "
                                  "reading? --drop {})",
                                  shot_label(*bad), shot_label(*bad)));
    throw DataError(source, 0,
                    fmt::format("the shots fit no calibration (delta {:.3g}, rms misfit {:.3g} deg): check the "
                                "axis mapping, the units and the group column",
                                delta, delta / 100.0 * rad_to_deg_v));
  }

  result.calibration = to_calibration(F.p, P, model);
  result.delta = delta;
  result.iterations = F.iterations;
  result.parameters = Layout(model).size();
  // Uncertainties: the covariance of the globals carried to the reported
  // quantities by a numerical Jacobian.
  {
    const Layout L(model);
    const auto n = static_cast<Eigen::Index>(L.size());
    const VectorXd y0 = reported(F.p, P, model);
    MatrixXd J(y0.size(), n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double h = 1e-7 * std::max(1.0, std::sqrt(std::abs(F.covariance(j, j))) * 1e3);
      VectorXd d = VectorXd::Zero(n);
      d[j] = h;
      Globals p1 = F.p, p2 = F.p;
      L.update(p1, d);
      L.update(p2, -d);
      J.col(j) = (reported(p1, P, model) - reported(p2, P, model)) / (2 * h);
    }
    const VectorXd var = (J * F.covariance * J.transpose()).diagonal();
    Eigen::Index k = 0;
    for (auto* t : {&result.accelerometer_sd, &result.magnetometer_sd}) {
      for (auto& row : t->matrix)
        for (double& x : row) x = std::sqrt(std::max(0.0, var[k++]));
      for (double& x : t->offset) x = std::sqrt(std::max(0.0, var[k++]));
      for (double& x : t->quadratic) x = std::sqrt(std::max(0.0, var[k++]));
      for (double& x : t->cubic) x = std::sqrt(std::max(0.0, var[k++]));
      t->magnitude = std::sqrt(std::max(0.0, var[k++]));
    }
    result.dip_sd_rad = std::sqrt(std::max(0.0, var[k++]));
    // A parameter the shots leave undetermined shows as a singular normal
    // matrix: a value or an uncertainty that is not finite.
    if (!y0.allFinite() || !var.allFinite() || !std::isfinite(delta))
      throw DataError(source, 0,
                      "the shots do not determine every parameter of the calibration (an uncertainty is not finite): "
                      "add shots in other directions or use a simpler --model");
  }

  // Per shot and per group.
  std::vector<Matrix3d> Rt(P.g.size());
  for (std::size_t k = 0; k < P.groups.size(); ++k)
    for (std::size_t j = 0; j < P.groups[k].size(); ++j) Rt[P.groups[k][j]] = F.a.group_shot(k, j).transpose();
  for (std::size_t f = 0; f < P.free.size(); ++f) Rt[P.free[f]] = F.a.r[f].transpose();
  std::vector<double> e2(P.g.size());
  for (std::size_t i = 0; i < P.g.size(); ++i) {
    const auto r = residual(F.p, P.g[i], P.m[i], Rt[i]);
    ShotResidual s;
    s.name = shot_label(shots[i]);
    s.group = shots[i].group;
    s.line = shots[i].line;
    s.gravity_deg = r.head<3>().norm() * rad_to_deg_v;
    s.magnetic_deg = r.tail<3>().norm() * rad_to_deg_v;
    s.total_deg = r.norm() * rad_to_deg_v;
    e2[i] = r.squaredNorm();
    result.shots.push_back(s);
  }
  const double total = std::accumulate(e2.begin(), e2.end(), 0.0);
  for (std::size_t i = 0; i < P.g.size(); ++i) {
    const double others = (total - e2[i]) / double(P.g.size() - 1);
    result.shots[i].bad = e2[i] > options.bad_shot_factor * options.bad_shot_factor * others;
  }
  const auto held = leave_one_group_out(shots, use, P, model, source);
  result.held_out_direction_deg = held.overall;
  for (std::size_t k = 0; k < P.groups.size(); ++k) {
    GroupQuality q;
    q.group = P.group_names[k];
    q.shots = P.groups[k].size();
    double s = 0;
    std::vector<double> roll;
    for (std::size_t j = 0; j < P.groups[k].size(); ++j) {
      s += e2[P.groups[k][j]];
      roll.push_back(F.a.roll[k][j]);
    }
    q.rms_deg = std::sqrt(s / double(q.shots)) * rad_to_deg_v;
    q.roll_span_deg = arc_span_deg(roll);
    q.held_out_direction_deg = held.per_group[k];
    if (q.roll_span_deg < min_roll_span_deg)
      result.warnings.push_back(
          fmt::format("group {}: its rolls cover only {:.1f} deg about the tool axis: it "
                      "determines the tool axis little",
                      q.group, q.roll_span_deg));
    result.groups.push_back(q);
  }
  if (std::none_of(result.groups.begin(), result.groups.end(),
                   [](const GroupQuality& g) { return g.roll_span_deg >= min_roll_span_deg; })) {
    std::string names;
    for (const auto& g : result.groups) names += (names.empty() ? "" : ", ") + g.group;
    throw DataError(source, 0,
                    fmt::format("no group's rolls turn the tool by {} deg or more about its axis (groups: {}): the "
                                "tool axis cannot be found",
                                min_roll_span_deg, names));
  }
  {
    std::map<std::string, std::vector<std::size_t>> members;
    for (std::size_t i = 0; i < shots.size(); ++i)
      if (!shots[i].group.empty()) members[shots[i].group].push_back(i);
    for (const auto& [group, idx] : members)
      if (idx.size() == 1)
        result.warnings.push_back(
            fmt::format("group {} has one shot ({}): it is used as a free shot", group, shot_label(shots[idx[0]])));
  }
  for (const auto& s : result.shots)
    if (s.bad)
      result.warnings.push_back(fmt::format(
          "shot {}{}: residual {:.2f} deg, more than {} x the others' rms: a bad "
          "shot? (--drop {} refits without it)",
          s.name, s.group.empty() ? "" : " (group " + s.group + ")", s.total_deg, options.bad_shot_factor, s.name));
  return result;
}

}  // namespace plumb
