// The Python module plumb against the library in one process (an embedded
// interpreter imports the built module): plumb.correct and plumb.angles give
// the library's own values bit for bit, every column, with the flags; the
// table, the readings and the expected values are made here with the
// library's calls (Corrector::correct_block, toolface_conventions_block,
// corrected_uncertainty_block, apply_base_block), not through the module's
// code.
#include <gtest/gtest.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/axes.hpp>
#include <plumb/core/base_calibration.hpp>
#include <plumb/core/base_fit.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/core/toolface_conventions.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/io/base_file.hpp>
#include <plumb/io/log_columns.hpp>
#include <plumb/io/shots_file.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "cli_runner.hpp"

namespace py = pybind11;
using namespace plumb;
using plumb::test::TempDir;

namespace {

// The interpreter, started once for the executable, and the built module.
py::module_& plumb_module() {
  static py::scoped_interpreter interpreter;
  static py::module_ module = [] {
    py::module_::import("sys").attr("path").attr("insert")(0, PLUMB_PYTHON_MODULE_DIR);
    return py::module_::import("plumb");
  }();
  return module;
}

// Readings over the whole range of inclination, most near vertical, with
// exact verticals and a field along gravity among them.
TriadBlock readings(std::size_t n) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(0, 1);
  TriadBlock t;
  for (std::size_t i = 0; i < n; ++i) {
    const double inc = i % 3 == 0 ? 180 * u(rng) : 20 * u(rng) * u(rng);
    const double tf = 360 * u(rng), azi = 360 * u(rng);
    const double s = std::sin(deg_to_rad(inc)), c = std::cos(deg_to_rad(inc));
    double gx = -9.81 * s * std::sin(deg_to_rad(tf)), gy = -9.81 * s * std::cos(deg_to_rad(tf)), gz = 9.81 * c;
    if (i % 97 == 0) gx = gy = 0;  // vertical: no toolface
    t.gx.push_back(gx);
    t.gy.push_back(gy);
    t.gz.push_back(gz);
    const double a = deg_to_rad(azi);
    t.bx.push_back(i % 89 == 0 ? 0.0 : 20000 * std::cos(a) + 3000 * u(rng));
    t.by.push_back(i % 89 == 0 ? 0.0 : 20000 * std::sin(a) - 3000 * u(rng));
    t.bz.push_back(i % 89 == 0 ? 50000.0 : 45000 + 1000 * u(rng));
  }
  return t;
}

py::array_t<double> rows(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z) {
  py::array_t<double> a({static_cast<py::ssize_t>(x.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < x.size(); ++i) {
    m(i, 0) = x[i];
    m(i, 1) = y[i];
    m(i, 2) = z[i];
  }
  return a;
}

// Every column the module returned against the library's block, bit for bit
// (NaN where the library has NaN), and no column the library does not write.
void expect_same(const py::dict& got, const AnglesBlock& want, const ColumnSelection& selection) {
  std::size_t compared = 0;
  for (const OutputColumn& c : output_columns) {
    if (!selection.has(c.when) || (!c.value && c.kind != ColumnKind::flags)) continue;
    const std::string name(c.csv_name);
    ASSERT_TRUE(got.contains(name)) << name;
    ++compared;
    if (c.kind == ColumnKind::flags) {
      const auto f = got[name.c_str()].cast<py::array_t<unsigned>>();
      ASSERT_EQ(static_cast<std::size_t>(f.size()), want.flags.size());
      for (std::size_t i = 0; i < want.flags.size(); ++i) ASSERT_EQ(f.at(i), want.flags[i]) << name << " row " << i;
      continue;
    }
    const auto v = got[name.c_str()].cast<py::array_t<double>>();
    const std::vector<double>& w = want.*c.value;
    ASSERT_EQ(static_cast<std::size_t>(v.size()), w.size()) << name;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (std::isnan(w[i]))
        ASSERT_TRUE(std::isnan(v.at(i))) << name << " row " << i;
      else
        ASSERT_EQ(std::memcmp(&w[i], v.data(i), sizeof(double)), 0)
            << name << " row " << i << ": " << v.at(i) << " vs " << w[i];
    }
  }
  EXPECT_EQ(got.size(), compared);
}

class PythonModule : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const SensorModel sensor = default_sensor();
    CalibrationTable t =
        build_table(stand_positions(simulate_stand(sensor, StandPlan{}, 11), "stand"), TableOptions{}, "stand");
    t.model = fit_residual_model(t);
    dir_ = new TempDir;
    path_ = dir_->file("table.json");
    write_table_file(path_, t);
    table_ = new CalibrationTable(read_table_file(path_));  // as the module reads it
  }
  static void TearDownTestSuite() {
    delete table_;
    delete dir_;
  }
  static TempDir* dir_;
  static std::string path_;
  static CalibrationTable* table_;
};
TempDir* PythonModule::dir_ = nullptr;
std::string PythonModule::path_;
CalibrationTable* PythonModule::table_ = nullptr;

TEST_F(PythonModule, CorrectIsTheLibrarysCorrectionBitForBit) {
  ASSERT_TRUE(table_->model.has_value());
  const TriadBlock in = readings(20000);
  py::module_& plumb = plumb_module();
  const py::object table = plumb.attr("load_table")(path_);
  const py::array_t<double> g = rows(in.gx, in.gy, in.gz), b = rows(in.bx, in.by, in.bz);
  for (const InterpolationMethod method : {InterpolationMethod::spline, InterpolationMethod::triangulation,
                                           InterpolationMethod::linear, InterpolationMethod::model}) {
    SCOPED_TRACE(method_name(method));
    const Corrector corrector(*table_, CorrectorOptions{method, Extrapolation::inverse_sine, std::nullopt}, path_);
    AnglesBlock want;
    corrector.correct_block(in, want);
    toolface_conventions_block(in, default_tf_switch_deg, want);
    const py::dict got = plumb.attr("correct")(table, g, b, py::arg("method") = method_name(method));
    expect_same(got, want, ColumnSelection{false, true, false, false});

    // With the readings' noise: the uncertainties too.
    const ReadingNoise noise{{2e-4, 3e-4, 1e-4}, Vec3<double>{1e-4, 1e-4, 2e-4}};
    corrected_uncertainty_block(corrector, in, noise, want);
    const py::dict with_sd = plumb.attr("correct")(table, g, b, py::arg("method") = method_name(method),
                                                   py::arg("sigma") = std::vector<double>{2e-4, 3e-4, 1e-4},
                                                   py::arg("mag_sigma") = std::vector<double>{1e-4, 1e-4, 2e-4});
    expect_same(with_sd, want, ColumnSelection{false, true, true, false});
  }
}

TEST_F(PythonModule, TheBaseCalibrationIsTheLibrarysBitForBit) {
  // A real DistoX's shots (tests/data/real/distox), the base fitted to them and written as BASE.json.
  const std::string shots_file = std::string(PLUMB_REAL_DATA_DIR) + "/distox/sexytopo_set1.csv";
  const AxisMap axes = AxisMap::parse("gx=gy,gy=gz,gz=gx,bx=my,by=mz,bz=mx");
  const std::vector<BaseShot> shots = read_base_shots(plumb::test::read_file(shots_file), shots_file, axes, {});
  const BaseFitResult fit = fit_base(shots, BaseFitOptions{});
  {
    std::ofstream out(dir_->file("base.json"));
    write_base_json(out, fit, BaseFileInfo{shots_file, "", axes.to_string(), {}});
  }
  const BaseCalibration base = read_base_file(dir_->file("base.json")).calibration;
  TriadBlock in;
  for (const BaseShot& s : shots) {
    for (auto [v, x] : {std::pair{&in.gx, s.gravity.x},
                        {&in.gy, s.gravity.y},
                        {&in.gz, s.gravity.z},
                        {&in.bx, s.magnetic.x},
                        {&in.by, s.magnetic.y},
                        {&in.bz, s.magnetic.z}})
      v->push_back(x);
  }
  py::module_& plumb = plumb_module();
  const py::array_t<double> g = rows(in.gx, in.gy, in.gz), b = rows(in.bx, in.by, in.bz);
  const py::object py_base = plumb.attr("load_base")(dir_->file("base.json"));
  TriadBlock calibrated = in;
  apply_base_block(base, calibrated);
  const Corrector corrector(*table_, CorrectorOptions{}, path_);
  AnglesBlock want;
  corrector.correct_block(calibrated, want);
  toolface_conventions_block(calibrated, default_tf_switch_deg, want);
  expect_same(plumb.attr("correct")(plumb.attr("load_table")(path_), g, b, py::arg("method") = "spline",
                                    py::arg("base") = py_base),
              want, ColumnSelection{false, true, false, false});
  station_angles_block(calibrated, want);
  toolface_conventions_block(calibrated, default_tf_switch_deg, want);
  expect_same(plumb.attr("angles")(g, b, py::arg("base") = py_base), want, ColumnSelection{});
}

TEST_F(PythonModule, AnglesAreTheLibrarysAnglesBitForBit) {
  TriadBlock in = readings(5000);
  py::module_& plumb = plumb_module();
  AnglesBlock want;
  station_angles_block(in, want);
  toolface_conventions_block(in, 2.5, want);
  expect_same(
      plumb.attr("angles")(rows(in.gx, in.gy, in.gz), rows(in.bx, in.by, in.bz), py::arg("tf_switch_deg") = 2.5), want,
      ColumnSelection{});
  // Without a magnetometer.
  for (auto* v : {&in.bx, &in.by, &in.bz}) v->clear();
  station_angles_block(in, want);
  toolface_conventions_block(in, default_tf_switch_deg, want);
  expect_same(plumb.attr("angles")(rows(in.gx, in.gy, in.gz)), want, ColumnSelection{});
}

}  // namespace
