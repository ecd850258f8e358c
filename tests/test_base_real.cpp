// plumb base on real instruments, against the software people use today
// (tests/data/real/README.md gives the frames, sources, licences and the
// peers' figures):
// - a DistoX calibration, with PocketTopo's delta for it (Beat Heeb's
//   algorithm, as SexyTopo's tests state it). The delta of plumb's fit is
//   recomputed here from BASE.json by an evaluator of its own: each shot's
//   best attitude by Wahba's problem (SVD), a group's common direction and
//   rolls by alternating the two, nothing shared with the fit's
//   Levenberg-Marquardt;
// - six SAP6 instruments, with mag_cal's figure on the run of rolls left out
//   of its fit, computed here as mag_cal defines it: the norm of the
//   per-component standard deviation (ddof 1) of the laser direction in the
//   earth frame, in degrees.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include <plumb/io/base_file.hpp>

#include "cli_runner.hpp"

namespace plumb {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using test::run_plumb;
using test::TempDir;

const std::string real_dir = PLUMB_REAL_DATA_DIR;
// The DistoX's x is its laser axis, plumb's tool axis is z: plumb's
// (x, y, z) = the DistoX's (y, z, x), a cyclic (proper) relabelling.
const std::string distox_axes = "gx=gy,gy=gz,gz=gx,bx=my,by=mz,bz=mx";

Vector3d ev(const Vec3<double>& v) { return {v.x, v.y, v.z}; }

struct Shot {
  std::string group;
  Vector3d g, m;  // in plumb's tool frame
};

/// The shots of a shots CSV written for plumb base, mapped as --axes maps them.
std::vector<Shot> distox_shots(const std::string& text) {
  std::vector<Shot> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() == 7) f.push_back("");
    Shot s;
    s.group = f[1];
    s.g = {std::stod(f[3]), std::stod(f[4]), std::stod(f[2])};
    s.m = {std::stod(f[6]), std::stod(f[7]), std::stod(f[5])};
    out.push_back(s);
  }
  return out;
}

/// The rotation U maximizing sum_k a_k . U e_k (Wahba's problem by SVD).
Matrix3d wahba(const std::vector<std::pair<Vector3d, Vector3d>>& pairs) {
  Matrix3d n = Matrix3d::Zero();
  for (const auto& [a, e] : pairs) n += e * a.transpose();
  Eigen::JacobiSVD<Matrix3d> svd(n, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Matrix3d v = svd.matrixU(), w = svd.matrixV();
  Matrix3d d = Matrix3d::Identity();
  d(2, 2) = (w * v.transpose()).determinant() > 0 ? 1 : -1;
  return w * d * v.transpose();
}

Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

/// PocketTopo's delta of a calibration: 100 sqrt(mean over shots of the
/// squared distance between each shot's calibrated unit vectors and the
/// nearest pair a common direction (per group) and the common dip allow).
double delta_of(const BaseFile& base, const std::vector<Shot>& shots) {
  const auto& cal = base.calibration;
  const double dip = cal.dip_rad;
  const Vector3d eg(0, 0, 1), em(std::cos(dip), 0, std::sin(dip));
  std::vector<Vector3d> a, b;
  for (const auto& s : shots) {
    a.push_back(ev(cal.apply_gravity({s.g.x(), s.g.y(), s.g.z()})) / cal.accelerometer.magnitude);
    b.push_back(ev(cal.apply_magnetic({s.m.x(), s.m.y(), s.m.z()})) / cal.magnetometer.magnitude);
  }
  std::map<std::string, std::vector<std::size_t>> groups;
  double sum = 0;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (shots[i].group.empty()) {
      const Matrix3d u = wahba({{a[i], eg}, {b[i], em}});
      sum += (a[i] - u * eg).squaredNorm() + (b[i] - u * em).squaredNorm();
    } else {
      groups[shots[i].group].push_back(i);
    }
  }
  for (const auto& [name, idx] : groups) {
    std::vector<double> roll(idx.size(), 0.0);
    Matrix3d qt = wahba({{a[idx[0]], eg}, {b[idx[0]], em}});  // Q^T: earth to the group's frame
    for (int it = 0; it < 500; ++it) {
      for (std::size_t j = 0; j < idx.size(); ++j) {  // each roll, the direction fixed
        const Vector3d wg = qt * eg, wm = qt * em;
        double c = 0, s = 0;
        for (const auto& [v, w] : {std::pair{a[idx[j]], wg}, std::pair{b[idx[j]], wm}}) {
          c += v.x() * w.x() + v.y() * w.y();
          s += v.x() * w.y() - v.y() * w.x();
        }
        roll[j] = std::atan2(s, c);
      }
      std::vector<std::pair<Vector3d, Vector3d>> pairs;  // the direction, the rolls fixed
      for (std::size_t j = 0; j < idx.size(); ++j) {
        pairs.push_back({rz(roll[j]) * a[idx[j]], eg});
        pairs.push_back({rz(roll[j]) * b[idx[j]], em});
      }
      qt = wahba(pairs);
    }
    for (std::size_t j = 0; j < idx.size(); ++j)
      sum += (rz(roll[j]) * a[idx[j]] - qt * eg).squaredNorm() + (rz(roll[j]) * b[idx[j]] - qt * em).squaredNorm();
  }
  return 100 * std::sqrt(sum / double(shots.size()));
}

/// The DistoX set with the groups of shots 17-56 left empty (PocketTopo's use).
std::string distox_first_four_groups() {
  std::ifstream in(real_dir + "/distox/sexytopo_set1.csv");
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  while (std::getline(in, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    if (std::stoi(line.substr(0, c1)) > 16) line = line.substr(0, c1 + 1) + line.substr(c2);
    out += line + "\n";
  }
  return out;
}

double json_delta(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in)["quality"]["delta"].get<double>();
}

TEST(BaseOnRealInstruments, DistoXLinearMatchesPocketTopo) {
  TempDir dir;
  const std::string text = distox_first_four_groups();
  const auto shots = dir.write("shots.csv", text);
  const auto r = run_plumb({"base", shots, "-o", dir.file("base.json"), "--axes", distox_axes, "--model", "linear"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double delta = json_delta(dir.file("base.json"));
  const double pockettopo = 0.603272;
  EXPECT_LE(delta, pockettopo * 1.005);
  EXPECT_GE(delta, pockettopo * 0.995);  // the same optimum (a lower one would be a different model)
  // The evaluator of this test finds the same delta for the calibration in BASE.json.
  const BaseFile base = read_base_file(dir.file("base.json"));
  EXPECT_NEAR(delta_of(base, distox_shots(text)), delta, 2e-5);
  EXPECT_NE(r.out.find("delta (PocketTopo's figure): 0.6033"), std::string::npos) << r.out;
  std::cout << "DistoX linear delta " << delta << " (PocketTopo " << pockettopo << ")\n";
}

TEST(BaseOnRealInstruments, DistoXWithHeebsNonLinearTerm) {
  TempDir dir;
  const std::string text = distox_first_four_groups();
  const auto shots = dir.write("shots.csv", text);
  const auto r =
      run_plumb({"base", shots, "-o", dir.file("base.json"), "--axes", distox_axes, "--model", "quadratic-g"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double delta = json_delta(dir.file("base.json"));
  EXPECT_LE(delta, 0.5776);  // PocketTopo: 0.5775869
  const BaseFile base = read_base_file(dir.file("base.json"));
  EXPECT_NEAR(delta_of(base, distox_shots(text)), delta, 2e-5);
  std::cout << "DistoX quadratic-g delta " << delta << " (PocketTopo 0.5775869)\n";
}

// All 14 groups as groups: the figure PocketTopo's use does not give (about
// 0.76), and the leave-one-group-out direction error, the honest one.
TEST(BaseOnRealInstruments, DistoXAllGroups) {
  TempDir dir;
  const auto r =
      run_plumb({"base", real_dir + "/distox/sexytopo_set1.csv", "-o", dir.file("base.json"), "--axes", distox_axes});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir.file("base.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["quality"]["delta"].get<double>(), 0.76, 0.01);
  EXPECT_EQ(j["quality"]["models"].size(), 5u);  // every model cross-validated
  const double held_out = j["quality"]["held_out_direction_deg"].get<double>();
  EXPECT_GT(held_out, 0.3);
  EXPECT_LT(held_out, 0.8);
  std::cout << "DistoX all groups: delta " << j["quality"]["delta"] << ", model " << j["model"]
            << ", held-out direction error " << held_out << " deg\n";
}

// --- SAP6 ---------------------------------------------------------------

/// A device's 24 shots as a CSV of its raw axes, the run `grouped` (0: shots
/// 9-16, 1: shots 17-24) labelled as one group, every other shot free.
std::string sap_csv(const nlohmann::json& j, int grouped) {
  std::string out = "shot,group,Ax,Ay,Az,Mx,My,Mz\n";
  for (int i = 0; i < 24; ++i) {
    const bool in_group = grouped == 0 ? (i >= 8 && i < 16) : (i >= 16);
    const auto& g = j["grav"][i];
    const auto& m = j["mag"][i];
    out += fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", i + 1, in_group ? "run" : "",
                       g[0].get<double>(), g[1].get<double>(), g[2].get<double>(), m[0].get<double>(),
                       m[1].get<double>(), m[2].get<double>());
  }
  return out;
}

// mag_cal's device frame (its .cfg: grav_axes -Y-X+Z, mag_axes +X+Y-Z) has the
// laser along Y; plumb's (x, y, z) = the device's (Z, X, Y), cyclic.
const std::string sap_axes = "gx=Az,gy=-Ay,gz=-Ax,bx=-Mz,by=Mx,bz=My";

/// mag_cal's figure for one run of 8 rolls under a calibration: the laser
/// direction in the earth frame, per component sd (ddof 1), its norm, deg.
double mag_cal_figure(const BaseFile& base, const nlohmann::json& j, int first) {
  std::vector<Vector3d> dirs;
  for (int i = first; i < first + 8; ++i) {
    const auto& g = j["grav"][i];
    const auto& m = j["mag"][i];
    const Vec3<double> graw{g[2].get<double>(), -g[1].get<double>(), -g[0].get<double>()};
    const Vec3<double> mraw{-m[2].get<double>(), m[0].get<double>(), m[1].get<double>()};
    const Vector3d down = ev(base.calibration.apply_gravity(graw)).normalized();
    const Vector3d mag = ev(base.calibration.apply_magnetic(mraw));
    const Vector3d east = down.cross(mag).normalized(), north = east.cross(down);
    dirs.push_back({north.z(), east.z(), down.z()});  // the tool axis (z) in north-east-down
  }
  Vector3d mean = Vector3d::Zero();
  for (const auto& d : dirs) mean += d;
  mean /= double(dirs.size());
  Vector3d var = Vector3d::Zero();
  for (const auto& d : dirs) var += (d - mean).cwiseAbs2();
  var /= double(dirs.size() - 1);
  return std::sqrt(var.sum()) * 180 / std::numbers::pi;
}

/// The figure on the run left out, mean of both ways, for one device.
double sap_held_out(const std::string& device, const std::string& model, const TempDir& dir) {
  std::ifstream in(real_dir + "/sap/" + device + ".json");
  const auto j = nlohmann::json::parse(in);
  double sum = 0;
  for (int way = 0; way < 2; ++way) {
    const auto shots = dir.write(device + std::to_string(way) + ".csv", sap_csv(j, way));
    const auto out = dir.file(device + std::to_string(way) + ".json");
    const auto r = run_plumb({"base", shots, "-o", out, "--axes", sap_axes, "--model", model});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    sum += mag_cal_figure(read_base_file(out), j, way == 0 ? 16 : 8);
  }
  return sum / 2;
}

TEST(BaseOnRealInstruments, Sap6HeldOutRunAgainstMagCal) {
  const std::map<std::string, double> mag_cal{{"BB", 0.705}, {"CF", 0.654}, {"FG", 1.364},
                                              {"HC", 0.732}, {"IB", 0.585}, {"JG", 0.332}};
  TempDir dir;
  double linear_sum = 0, auto_sum = 0;
  for (const auto& [device, peer] : mag_cal) {
    const double linear = sap_held_out(device, "linear", dir);
    const double chosen = sap_held_out(device, "auto", dir);
    EXPECT_LE(linear, 1.05 * peer) << device;
    linear_sum += linear;
    auto_sum += chosen;
    std::cout << fmt::format("SAP6 {}: plumb linear {:.3f} deg, default {:.3f}, mag_cal linear {:.3f}\n", device,
                             linear, chosen, peer);
  }
  EXPECT_LE(linear_sum / 6, 0.729);
  EXPECT_LE(auto_sum / 6, linear_sum / 6 + 1e-12);
  EXPECT_LE(auto_sum / 6, 0.729);
  std::cout << fmt::format("SAP6 mean: plumb linear {:.3f}, default {:.3f}, mag_cal 0.729\n", linear_sum / 6,
                           auto_sum / 6);
}

// --- hostile shots files through the command line --------------------------

TEST(BaseCommand, RefusesBadInputInOneLine) {
  TempDir dir;
  const std::string good = distox_first_four_groups();
  auto expect_error = [&](const std::vector<std::string>& extra, const std::string& text, int code,
                          const std::string& what) {
    const auto shots = dir.write("s.csv", text);
    std::vector<std::string> args{"base", shots, "-o", dir.file("out.json")};
    if (std::find(extra.begin(), extra.end(), "--axes") == extra.end())
      args.insert(args.end(), {"--axes", distox_axes});
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_plumb(args);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.json")));
  };
  // NaN on line 4 (shot 3)
  std::string nan = good;
  const auto at = nan.find("\n3,");
  const auto comma = nan.find(',', nan.find(',', at + 3) + 1);
  nan.replace(comma + 1, nan.find(',', comma + 1) - comma - 1, "nan");
  expect_error({}, nan, 1, "s.csv:4:");
  expect_error({"--drop", "99"}, good, 1, "no shot named '99'");
  expect_error({"--model", "spline"}, good, 2, "--model");
  std::string header_only = good.substr(0, good.find('\n') + 1);
  expect_error({}, header_only, 1, "no shots");
  std::string few = good.substr(0, good.find("\n12,") + 1);
  expect_error({}, few, 1, "at least 12");
  // a reversed axis: the DistoX's y (plumb's gx) with the wrong sign
  expect_error({"--axes", "gx=-gy,gy=gz,gz=gx,bx=my,by=mz,bz=mx"}, good, 1, "reversed, gx or bx");
  // the DistoX's own frame (x the laser): the tool axis is not z
  expect_error({"--axes", "bx=mx,by=my,bz=mz"}, good, 1, "90 deg from z: plumb's tool axis is z");
}

TEST(BaseCommand, DropRefitsWithoutTheNamedShots) {
  TempDir dir;
  const auto shots = dir.write("s.csv", distox_first_four_groups());
  const auto r1 = run_plumb({"base", shots, "-o", dir.file("a.json"), "--axes", distox_axes, "--model", "linear"});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.err.find("plumb: warning: shot 4 (group 1)"), std::string::npos) << r1.err;
  const auto r2 =
      run_plumb({"base", shots, "-o", dir.file("b.json"), "--axes", distox_axes, "--model", "linear", "--drop", "4"});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::ifstream in(dir.file("b.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["quality"]["dropped"], nlohmann::json::array({"4"}));
  EXPECT_EQ(j["quality"]["shots"].size(), 55u);
  EXPECT_LT(j["quality"]["delta"].get<double>(), json_delta(dir.file("a.json")));
}

}  // namespace
}  // namespace plumb
