// python/plumb_module.cpp - the Python module plumb (docs/python.md): NumPy
// arrays of readings in, a dict of arrays keyed by the column names of
// plumb angles / plumb correct out (plumb/io/log_columns.hpp), and the
// project's files. Like the command line it is a thin layer: it turns
// arguments into the library's quantities, runs the library and hands its
// results back; the errors carry the library's messages.
#include <fcntl.h>
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/core/base_calibration.hpp>
#include <plumb/core/base_fit.hpp>
#include <plumb/core/calibration.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/correction_flags.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/frame_block.hpp>
#include <plumb/core/method.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/core/toolface_conventions.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/core/version.hpp>
#include <plumb/io/base_file.hpp>
#include <plumb/io/check_file.hpp>
#include <plumb/io/evaluation_file.hpp>
#include <plumb/io/log_columns.hpp>
#include <plumb/io/noise_file.hpp>
#include <plumb/io/shots_file.hpp>
#include <plumb/io/stand_file.hpp>
#include <plumb/io/table_file.hpp>

#include "core/triad_overflow.hpp"
#include "io/digest.hpp"
#include "io/frame_compute.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace py = pybind11;

namespace plumb::python {

namespace {

// ------------------------------------------------------------------ errors

// A file that cannot be opened for reading: the system's OSError (FileNotFoundError,
// PermissionError, IsADirectoryError, ...) naming it, before the library reads it.
void require_readable(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    struct stat st {};
    const bool directory = ::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode);
    ::close(fd);
    if (!directory) return;
    errno = EISDIR;
  }
  PyErr_SetFromErrnoWithFilename(PyExc_OSError, path.c_str());
  throw py::error_already_set();
}

// Writing a table or a noise record: what the library refuses there is the
// file, not the data (a Table or Noise object is valid): an OSError with the
// library's message.
template <class F>
void writing(F&& write) {
  try {
    write();
  } catch (const DataError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

// -------------------------------------------------------------- the arrays

// An (N, 3) float64 array as the kernel's rows read it: in place when it is
// float64 already (any strides: a C-contiguous array is not copied), else
// converted once.
struct Triads {
  py::array_t<double> array;
  std::size_t rows = 0;
  const char* data = nullptr;
  py::ssize_t row_stride = 0, col_stride = 0;  // bytes

  double at(std::size_t i, std::size_t k) const {
    double v;  // (memcpy: a view of a packed structured array need not be aligned)
    std::memcpy(&v, data + static_cast<py::ssize_t>(i) * row_stride + static_cast<py::ssize_t>(k) * col_stride,
                sizeof v);
    return v;
  }
};

Triads triads_of(const py::object& obj, const char* name) {
  Triads t;
  if (py::isinstance<py::array_t<double>>(obj))  // an array of native float64
    t.array = py::reinterpret_borrow<py::array_t<double>>(obj);
  else
    t.array = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!t.array) {
    PyErr_Clear();
    throw py::type_error(fmt::format("{}: expected an (N, 3) array of numbers", name));
  }
  if (t.array.ndim() != 2 || t.array.shape(1) != 3)
    throw py::value_error(fmt::format("{}: expected an (N, 3) array, got shape ({})", name, [&] {
      std::string s;
      for (py::ssize_t d = 0; d < t.array.ndim(); ++d) s += fmt::format("{}{}", d ? ", " : "", t.array.shape(d));
      return s;
    }()));
  t.rows = static_cast<std::size_t>(t.array.shape(0));
  t.data = reinterpret_cast<const char*>(t.array.data());
  t.row_stride = t.array.strides(0);
  t.col_stride = t.array.strides(1);
  return t;
}

// ---------------------------------------------------------------- the run

// What one call of angles() or correct() computes.
struct Run {
  const BaseCalibration* base = nullptr;  ///< applied to the readings first
  const Corrector* corrector = nullptr;
  std::optional<ReadingNoise> noise;
  double tf_switch_deg = default_tf_switch_deg;
};

// A row the kernel cannot take, found while the GIL was released.
struct BadRow {
  std::size_t row = 0;
  bool magnetic = false;
  std::string what;
};

std::string triad_text(const Triads& t, std::size_t i) {
  return fmt::format("({}, {}, {})", t.at(i, 0), t.at(i, 1), t.at(i, 2));
}

// The first row of the block (rows first, first + 1, ...) whose raw reading
// the command line refuses as it reads it: not a finite number, or a
// gravity reading of zero length.
std::optional<BadRow> refused_input(const Triads& g, const Triads* b, std::size_t first, const TriadBlock& in) {
  for (std::size_t j = 0; j < in.size(); ++j) {
    const std::size_t i = first + j;
    if (!std::isfinite(in.gx[j]) || !std::isfinite(in.gy[j]) || !std::isfinite(in.gz[j]))
      return BadRow{i, false, "gravity reading " + triad_text(g, i) + " is not finite"};
    if (in.gx[j] == 0 && in.gy[j] == 0 && in.gz[j] == 0)
      return BadRow{i, false, "gravity reading " + triad_text(g, i) + " has zero length: no direction"};
    if (b && (!std::isfinite(in.bx[j]) || !std::isfinite(in.by[j]) || !std::isfinite(in.bz[j])))
      return BadRow{i, true, "magnetometer reading " + triad_text(*b, i) + " is not finite"};
  }
  return std::nullopt;
}

// The first row the kernel could not take, as the log pipeline refuses it
// after computing (FrameReader::check_magnitudes): a magnitude beyond
// double's range. `in` holds the readings the kernel used.
std::optional<BadRow> refused_result(const Triads& g, const Triads* b, std::size_t first, const TriadBlock& in,
                                     const AnglesBlock& out) {
  for (std::size_t j = 0; j < in.size(); ++j) {
    const std::size_t i = first + j;
    if (std::isnan(out.inc_deg[j]))
      return BadRow{i, false, "gravity reading " + triad_text(g, i) + ": its magnitude overflows (more than 1.8e308)"};
    if (b && std::isnan(out.b_total[j]) && detail::magnitude_overflows(in.bx[j], in.by[j], in.bz[j]))
      return BadRow{i, true,
                    "magnetometer reading " + triad_text(*b, i) + ": its magnitude overflows (more than 1.8e308)"};
  }
  return std::nullopt;
}

// The frames of g (and b) through the library's kernel (compute_frames, the
// log pipeline's), a block at a time, into one array per column of
// output_columns that the run writes; the flags as integers. The GIL is
// released while the kernel runs.
py::dict compute(const Run& run, const py::object& g_obj, const py::object& b_obj) {
  const Triads g = triads_of(g_obj, "g");
  std::optional<Triads> b;
  if (!b_obj.is_none()) {
    b = triads_of(b_obj, "b");
    if (b->rows != g.rows)
      throw py::value_error(
          fmt::format("b: {} rows, but g has {}: one magnetometer reading per gravity reading", b->rows, g.rows));
  }
  ColumnSelection selection;
  selection.corrected = run.corrector != nullptr;
  selection.uncertainty = run.corrector != nullptr && run.noise.has_value();

  py::dict result;
  std::vector<std::pair<std::vector<double> AnglesBlock::*, double*>> columns;
  unsigned* flags = nullptr;
  const auto n = static_cast<py::ssize_t>(g.rows);
  for (const OutputColumn& c : output_columns) {
    if (!selection.has(c.when)) continue;
    if (c.kind == ColumnKind::flags) {
      py::array_t<unsigned> a(n);
      flags = a.mutable_data();
      result[py::str(std::string(c.csv_name))] = a;
    } else if (c.value) {
      py::array_t<double> a(n);
      columns.emplace_back(c.value, a.mutable_data());
      result[py::str(std::string(c.csv_name))] = a;
    }
  }

  std::optional<BadRow> bad;
  {
    py::gil_scoped_release release;
    constexpr std::size_t block_rows = 4096;
    TriadBlock in;
    AnglesBlock out;
    const ReadingNoise* noise = selection.uncertainty ? &*run.noise : nullptr;
    for (std::size_t first = 0; first < g.rows && !bad; first += block_rows) {
      const std::size_t m = std::min(block_rows, g.rows - first);
      in.clear();
      for (std::size_t j = 0; j < m; ++j) {
        in.gx.push_back(g.at(first + j, 0));
        in.gy.push_back(g.at(first + j, 1));
        in.gz.push_back(g.at(first + j, 2));
      }
      if (b)
        for (std::size_t j = 0; j < m; ++j) {
          in.bx.push_back(b->at(first + j, 0));
          in.by.push_back(b->at(first + j, 1));
          in.bz.push_back(b->at(first + j, 2));
        }
      bad = refused_input(g, b ? &*b : nullptr, first, in);
      if (bad) break;
      compute_frames(run.base, run.corrector, noise, run.tf_switch_deg, std::nullopt, in, out);
      bad = refused_result(g, b ? &*b : nullptr, first, in, out);
      for (auto& [field, to] : columns) std::copy((out.*field).begin(), (out.*field).end(), to + first);
      std::copy(out.flags.begin(), out.flags.end(), flags + first);
    }
  }
  if (bad) throw py::value_error(fmt::format("{}[{}]: {}", bad->magnetic ? "b" : "g", bad->row, bad->what));
  return result;
}

// ------------------------------------------------------------- the values

std::optional<ReadingNoise> reading_noise(const std::optional<NoiseReport>& noise,
                                          const std::optional<std::size_t>& row_samples,
                                          const std::optional<std::array<double, 3>>& sigma,
                                          const std::optional<std::array<double, 3>>& mag_sigma) {
  if (noise && sigma) throw py::value_error("noise, sigma: give one of them, not both");
  if (mag_sigma && !sigma) throw py::value_error("mag_sigma goes with sigma");
  if (row_samples && !noise) throw py::value_error("row_samples goes with noise");
  std::optional<ReadingNoise> r;
  if (sigma) {
    r = ReadingNoise{{(*sigma)[0], (*sigma)[1], (*sigma)[2]}, std::nullopt};
    if (mag_sigma) r->mag = Vec3<double>{(*mag_sigma)[0], (*mag_sigma)[1], (*mag_sigma)[2]};
  } else if (noise) {
    const std::size_t n = row_samples ? *row_samples : noise->average;
    r = ReadingNoise{sigma_for_average(noise->accel, n, noise->source).sigma, std::nullopt};
    if (noise->mag) r->mag = sigma_for_average(*noise->mag, n, noise->source).sigma;
  }
  if (r) validate(*r);
  return r;
}

py::list flag_names(unsigned bits) {
  unsigned known = 0;
  py::list words;
  for (const CorrectionFlagInfo& f : correction_flags) {
    known |= unsigned(f.flag);
    if (bits & unsigned(f.flag)) words.append(f.word);
  }
  if (bits & ~known) throw py::value_error(fmt::format("flag_names: bits {:#x} are no flag's", bits & ~known));
  return words;
}

// A table as read, with the name its errors and the corrector's give it.
struct Table {
  CalibrationTable table;
  std::string file;
};

// A NOISE.json as read.
struct Noise {
  NoiseReport report;
  std::string file;
};

py::array_t<double> triad_array(const std::vector<Vec3<double>>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    m(i, 0) = v[i].x;
    m(i, 1) = v[i].y;
    m(i, 2) = v[i].z;
  }
  return a;
}

// The names errors give the positions and the shots handed over as arrays:
// "positions:K" is the K-th (from 1, as a file's line).
constexpr const char* positions_name = "positions";
constexpr const char* shots_name = "shots";

// A base calibration (BASE.json, plumb base), read or fitted here; `fit`
// when fitted here (what save_base writes).
struct Base {
  BaseCalibration calibration;
  BaseFileInfo info;
  std::string file;    ///< the file read, "" when fitted here
  std::string sha256;  ///< of the file's bytes (read), of its text as save_base writes it (fitted)
  std::optional<BaseFitResult> fit;
};

void warn(const std::string& text) {
  if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

Base load_base(const std::string& path) {
  require_readable(path);
  BaseFile f = read_base_file(path);
  return {f.calibration, std::move(f.info), path, f.sha256, std::nullopt};
}

// A shots file (read_base_shots) as base()'s arguments.
py::dict load_shots(const std::string& path, const std::string& axes) {
  require_readable(path);
  const std::string bytes = read_whole(path, SIZE_MAX, max_line_bytes);
  const std::vector<BaseShot> shots = read_base_shots(bytes, path, AxisMap::parse(axes), std::nullopt);
  std::vector<Vec3<double>> g, b;
  std::vector<std::string> group, name;
  for (const BaseShot& s : shots) {
    g.push_back(s.gravity);
    b.push_back(s.magnetic);
    group.push_back(s.group);
    name.push_back(s.name);
  }
  py::dict d;
  d["g"] = triad_array(g);
  d["b"] = triad_array(b);
  d["group"] = group;
  d["name"] = name;
  d["axes"] = AxisMap::parse(axes).to_string();
  return d;
}

Base fit_base_arrays(const py::object& g_obj, const py::object& b_obj,
                     const std::optional<std::vector<std::string>>& group,
                     const std::optional<std::vector<std::string>>& name, const std::string& model,
                     double bad_shot_factor, const std::string& axes) {
  const Triads g = triads_of(g_obj, "g");
  const Triads b = triads_of(b_obj, "b");
  if (b.rows != g.rows) throw py::value_error(fmt::format("b: {} rows, but g has {}", b.rows, g.rows));
  for (const auto* labels : {&group, &name})
    if (*labels && (*labels)->size() != g.rows)
      throw py::value_error(fmt::format("{}: {} labels, but g has {} rows", labels == &group ? "group" : "name",
                                        (*labels)->size(), g.rows));
  BaseFitOptions options;
  if (model != "auto") {
    options.model = parse_base_model(model);
    if (!options.model)
      throw py::value_error(
          fmt::format("model: '{}' is not one of auto, linear, quadratic-g, quadratic, cubic", model));
  }
  options.bad_shot_factor = bad_shot_factor;
  options.source = shots_name;
  std::vector<BaseShot> shots;
  for (std::size_t i = 0; i < g.rows; ++i)
    shots.push_back({{g.at(i, 0), g.at(i, 1), g.at(i, 2)},
                     {b.at(i, 0), b.at(i, 1), b.at(i, 2)},
                     group ? (*group)[i] : std::string(),
                     name ? (*name)[i] : std::to_string(i + 1),
                     i + 1});
  Base out;
  out.info.source = shots_name;
  out.info.axes = AxisMap::parse(axes).to_string();
  {
    py::gil_scoped_release release;
    out.fit = fit_base(shots, options);
  }
  out.calibration = out.fit->calibration;
  std::ostringstream text;
  write_base_json(text, *out.fit, out.info);
  out.sha256 = sha256_hex(text.str());
  for (const std::string& w : out.fit->warnings) warn(w);
  return out;
}

std::string base_json(const Base& base) {
  if (!base.fit)
    throw py::value_error(fmt::format("{}: a base read from a file has no fit to write: copy the file", base.file));
  std::ostringstream text;
  write_base_json(text, *base.fit, base.info);
  return text.str();
}

Table load_table(const std::string& path, bool accept_edited) {
  require_readable(path);
  TableFile f = read_table_file(path, TableReadOptions{accept_edited});
  if (!f.warning.empty()) warn(f.warning);
  return {std::move(f.table), path};
}

Noise load_noise(const std::string& path) {
  require_readable(path);
  return {read_noise_file(path), path};
}

// The base calibration a run with `table` applies: the table's own (the
// stand was calibrated on it; `given` must then be the same file), else
// `given`; nullptr for none.
const BaseCalibration* base_of(const Table* table, const std::optional<Base>& given) {
  if (table && table->table.base) {
    const TableBase& own = *table->table.base;
    if (given && given->sha256 != own.sha256)
      throw py::value_error(
          fmt::format("base: {} was built on the base calibration {} (sha256 {}), not on this one "
                      "(sha256 {}): give the same base or none (the table's is applied)",
                      table->file, own.file, own.sha256, given->sha256));
    return &own.calibration;
  }
  return given ? &given->calibration : nullptr;
}

py::dict correct(const Table& table, const py::object& g, const py::object& b, const std::optional<std::string>& method,
                 const std::string& below, const std::optional<double>& max_inc_deg, double tf_switch_deg,
                 const std::optional<Noise>& noise, const std::optional<std::size_t>& row_samples,
                 const std::optional<std::array<double, 3>>& sigma,
                 const std::optional<std::array<double, 3>>& mag_sigma, const std::optional<Base>& base) {
  const CorrectorOptions options{method ? parse_method(*method) : recorded_default_method(table.table),
                                 parse_extrapolation(below), max_inc_deg};
  const Corrector corrector(table.table, options, table.file);
  Run run;
  run.base = base_of(&table, base);
  run.corrector = &corrector;
  run.tf_switch_deg = tf_switch_deg;
  run.noise =
      reading_noise(noise ? std::optional<NoiseReport>(noise->report) : std::nullopt, row_samples, sigma, mag_sigma);
  if (run.noise && !corrector.offset_model())
    throw py::value_error(fmt::format(
        "noise, sigma: the calibration's part of the uncertainty is not known without the table's residual-error "
        "model: {} ({})",
        corrector.offset_note(), table.file));
  return compute(run, g, b);
}

// A (N,) array of `rows` values, converted once; ValueError naming `name`.
template <class T>
py::array_t<T> column_of(const py::object& obj, const char* name, std::size_t rows) {
  auto a = py::array_t<T, py::array::forcecast>::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(fmt::format("{}: expected an (N,) array of numbers", name));
  }
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != rows)
    throw py::value_error(fmt::format("{}: expected {} values, one per row of g", name, rows));
  return a;
}

Vec3<double> vec3(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

// The labels of the positions: `station` as given, else "0", "1", ...
std::vector<std::string> stations_of(const std::optional<std::vector<std::string>>& station, std::size_t rows) {
  if (station && station->size() != rows)
    throw py::value_error(fmt::format("station: {} labels, but g has {} rows", station->size(), rows));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < rows; ++i) out.push_back(station ? (*station)[i] : std::to_string(i));
  return out;
}

Table calibrate_arrays(const py::object& tilt_obj, const py::object& roll_obj, const py::object& g_obj,
                       const std::optional<std::vector<std::string>>& station, const py::object& samples_obj,
                       double reference_inc_deg, const std::string& sensor_id, const std::string& below,
                       const std::optional<std::array<double, 3>>& sigma, const std::array<double, 3>& mu,
                       const std::optional<double>& inc_accuracy_deg, const std::optional<Base>& base) {
  const Triads g = triads_of(g_obj, "g");
  const auto tilt = column_of<long long>(tilt_obj, "tilt", g.rows);
  const auto roll = column_of<long long>(roll_obj, "roll", g.rows);
  const std::optional<py::array_t<long long>> samples =
      samples_obj.is_none() ? std::nullopt : std::optional(column_of<long long>(samples_obj, "samples", g.rows));
  if (sigma.has_value() != inc_accuracy_deg.has_value())
    throw py::value_error("sigma and inc_accuracy_deg go together: both are needed for the method's limits");
  const std::vector<std::string> labels = stations_of(station, g.rows);
  std::vector<StandPosition> positions;
  for (std::size_t i = 0; i < g.rows; ++i) {
    const long long n = samples ? samples->at(i) : 1;
    if (n < 1) throw py::value_error(fmt::format("samples[{}]: {} rows averaged; at least 1", i, n));
    positions.push_back(
        {labels[i], tilt.at(i), roll.at(i), {g.at(i, 0), g.at(i, 1), g.at(i, 2)}, static_cast<std::size_t>(n), i + 1});
  }
  CalibrationOptions options;
  options.table.reference_inc_deg = reference_inc_deg;
  options.table.sensor_id = sensor_id;
  options.below = parse_extrapolation(below);
  if (sigma) options.limits = CalibrationNoise{vec3(*sigma), vec3(mu), *inc_accuracy_deg};
  if (base) options.base = TableBase{base->file, base->sha256, base->info.axes, base->calibration};
  Calibration c;
  {
    py::gil_scoped_release release;
    c = calibrate(positions, options, positions_name);
  }
  return {std::move(c.table), positions_name};
}

py::object evaluate_arrays(const Table& table, const py::object& g_obj, const py::object& b_obj,
                           const py::object& set_inc, const py::object& set_tf, const py::object& set_azi,
                           const std::optional<std::vector<std::string>>& methods, const std::string& below,
                           const py::object& tilt_obj, const std::optional<std::vector<std::string>>& station,
                           const py::object& rows_obj, const std::optional<double>& row_step_s,
                           const py::object& g_clean_obj, const py::object& b_clean_obj,
                           const std::optional<Noise>& noise, const std::optional<std::size_t>& row_samples,
                           const std::optional<std::array<double, 3>>& sigma,
                           const std::optional<std::array<double, 3>>& mag_sigma, const std::optional<Base>& base) {
  const Triads g = triads_of(g_obj, "g");
  const Triads b = triads_of(b_obj, "b");
  if (b.rows != g.rows) throw py::value_error(fmt::format("b: {} rows, but g has {}", b.rows, g.rows));
  const auto inc = column_of<double>(set_inc, "set_inc_deg", g.rows);
  const auto tf = column_of<double>(set_tf, "set_tf_deg", g.rows);
  const auto azi = column_of<double>(set_azi, "set_azi_deg", g.rows);
  const std::optional<py::array_t<long long>> tilt =
      tilt_obj.is_none() ? std::nullopt : std::optional(column_of<long long>(tilt_obj, "tilt", g.rows));
  if (g_clean_obj.is_none() != b_clean_obj.is_none()) throw py::value_error("g_clean, b_clean: give both or neither");
  std::optional<Triads> g_clean, b_clean;
  if (!g_clean_obj.is_none()) {
    g_clean = triads_of(g_clean_obj, "g_clean");
    b_clean = triads_of(b_clean_obj, "b_clean");
    if (g_clean->rows != g.rows || b_clean->rows != g.rows)
      throw py::value_error(fmt::format("g_clean, b_clean: one noise-free reading per row of g ({})", g.rows));
  }
  const std::optional<py::array_t<long long>> rows =
      rows_obj.is_none() ? std::nullopt : std::optional(column_of<long long>(rows_obj, "rows", g.rows));
  if (noise && sigma) throw py::value_error("noise, sigma: give one of them, not both");
  if (mag_sigma && !sigma) throw py::value_error("mag_sigma goes with sigma");
  if (row_samples && !noise) throw py::value_error("row_samples goes with noise");
  const std::vector<std::string> labels = stations_of(station, g.rows);
  std::vector<CheckPosition> checks;
  for (std::size_t i = 0; i < g.rows; ++i) {
    CheckPosition c;
    c.station = labels[i];
    c.line = i + 1;
    if (tilt) c.tilt = tilt->at(i);
    c.G = {g.at(i, 0), g.at(i, 1), g.at(i, 2)};
    c.B = {b.at(i, 0), b.at(i, 1), b.at(i, 2)};
    c.set_inc_deg = inc.at(i);
    c.set_tf_deg = tf.at(i);
    c.set_azi_deg = azi.at(i);
    const long long n = rows ? rows->at(i) : 1;
    if (n < 1) throw py::value_error(fmt::format("rows[{}]: {} rows averaged; at least 1", i, n));
    c.rows = static_cast<std::size_t>(n);
    c.row_step_s = row_step_s;
    if (g_clean) {
      c.G_clean = Vec3<double>{g_clean->at(i, 0), g_clean->at(i, 1), g_clean->at(i, 2)};
      c.B_clean = Vec3<double>{b_clean->at(i, 0), b_clean->at(i, 1), b_clean->at(i, 2)};
    }
    checks.push_back(std::move(c));
  }
  if (const BaseCalibration* applied = base_of(&table, base)) apply_base(*applied, checks);
  std::vector<InterpolationMethod> which;
  for (const std::string& name : methods ? *methods : std::vector<std::string>{}) which.push_back(parse_method(name));
  if (which.empty()) which.push_back(recorded_default_method(table.table));
  MethodEvaluationOptions options;
  options.below = parse_extrapolation(below);
  options.table_file = table.file;
  options.check_file = positions_name;
  if (sigma) {
    options.noise = CheckNoiseModel{};
    options.noise->sigma = vec3(*sigma);
    if (mag_sigma) options.noise->mag_sigma = vec3(*mag_sigma);
  } else if (noise) {
    options.noise = CheckNoiseModel{};
    options.noise->record = noise->report;
    options.noise->row_samples = row_samples;
  }
  std::string json;
  {
    py::gil_scoped_release release;
    const Evaluation ev = evaluate_methods(table.table, which, checks, options).evaluation;
    json = evaluation_to_json({table.file, positions_name, table.table.accepted_edit, ev});
  }
  return py::module_::import("json").attr("loads")(json);
}

// A stand file's positions (read_stand_positions) as calibrate()'s arguments.
py::dict load_stand(const std::string& path, std::size_t average) {
  require_readable(path);
  Input in(path);
  const std::vector<StandPosition> positions = read_stand_positions(in.stream(), in.name(), average);
  py::dict d;
  std::vector<std::string> station;
  std::vector<long long> tilt, roll, samples;
  std::vector<Vec3<double>> g;
  for (const StandPosition& p : positions) {
    station.push_back(p.station);
    tilt.push_back(p.tilt);
    roll.push_back(p.roll);
    samples.push_back(static_cast<long long>(p.samples));
    g.push_back(p.g_mean);
  }
  d["station"] = station;
  d["tilt"] = py::array(py::cast(tilt));
  d["roll"] = py::array(py::cast(roll));
  d["g"] = triad_array(g);
  d["samples"] = py::array(py::cast(samples));
  return d;
}

// A check file's positions (read_check_positions) as evaluate()'s arguments.
py::dict load_check(const std::string& path) {
  require_readable(path);
  Input in(path);
  const std::vector<CheckPosition> checks = read_check_positions(in.stream(), in.name());
  std::vector<std::string> station;
  std::vector<Vec3<double>> g, b, g_clean, b_clean;
  std::vector<double> inc, tf, azi;
  std::vector<long long> tilt, rows;
  for (const CheckPosition& c : checks) {
    rows.push_back(static_cast<long long>(c.rows));
    station.push_back(c.station);
    g.push_back(c.G);
    b.push_back(c.B);
    inc.push_back(c.set_inc_deg);
    tf.push_back(c.set_tf_deg);
    azi.push_back(c.set_azi_deg);
    if (c.tilt) tilt.push_back(*c.tilt);
    if (c.G_clean && c.B_clean) {
      g_clean.push_back(*c.G_clean);
      b_clean.push_back(*c.B_clean);
    }
  }
  const bool clean = !checks.empty() && g_clean.size() == checks.size();
  py::dict d;
  d["station"] = station;
  d["g"] = triad_array(g);
  d["b"] = triad_array(b);
  d["set_inc_deg"] = py::array(py::cast(inc));
  d["set_tf_deg"] = py::array(py::cast(tf));
  d["set_azi_deg"] = py::array(py::cast(azi));
  d["tilt"] = tilt.size() == checks.size() && !checks.empty() ? py::object(py::array(py::cast(tilt))) : py::none();
  d["rows"] = py::array(py::cast(rows));
  d["g_clean"] = clean ? py::object(triad_array(g_clean)) : py::none();
  d["b_clean"] = clean ? py::object(triad_array(b_clean)) : py::none();
  d["row_step_s"] = checks.empty() ? std::nullopt : checks.front().row_step_s;
  return d;
}

py::dict angles(const py::object& g, const py::object& b, double tf_switch_deg, const std::optional<Base>& base) {
  Run run;
  run.base = base_of(nullptr, base);
  run.tf_switch_deg = tf_switch_deg;
  return compute(run, g, b);
}

}  // namespace

}  // namespace plumb::python

using namespace plumb;
using namespace plumb::python;

PYBIND11_MODULE(plumb, m) {
  m.doc() =
      "plumb: inclination, toolface and azimuth of a borehole inclinometer, and the stand calibration that "
      "corrects them (docs/python.md). Angles are degrees; readings are (N, 3) float64 arrays in the tool frame, "
      "any units (the triads' own).";
  m.attr("__version__") = version_string;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const DataError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ParameterError& e) {
      PyErr_SetString(PyExc_ValueError, fmt::format("{}: {}", e.parameter(), e.what()).c_str());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Table>(m, "Table", "A calibration table (plumb calibrate's TABLE.json; docs/formats.md).")
      .def_property_readonly(
          "file", [](const Table& t) { return t.file; }, "the file it was read from (names it in errors)")
      .def_property_readonly(
          "sensor_id", [](const Table& t) { return t.table.sensor_id; }, "identity of the tool")
      .def_property_readonly(
          "reference_inc_deg", [](const Table& t) { return t.table.reference_inc_deg; },
          "inclination of the reference row, deg")
      .def_property_readonly(
          "row_inc_deg",
          [](const Table& t) {
            std::vector<double> v;
            for (const TableRow& r : t.table.rows) v.push_back(r.inc_deg);
            return v;
          },
          "the rows' inclinations, deg, ascending (the last is the reference row)")
      .def_property_readonly(
          "default_method", [](const Table& t) { return std::string(method_name(recorded_default_method(t.table))); },
          "the method correct() uses unless told: the one calibrate recorded, spline for a table without one")
      .def_property_readonly(
          "has_model", [](const Table& t) { return t.table.model.has_value(); },
          "whether the table holds the fitted residual-error model (docs/model.md)")
      .def_property_readonly(
          "stand_g_total", [](const Table& t) { return t.table.stand_g_total; },
          "mean |G| of the stand positions, in the stand file's unit (None in tables of older plumb)")
      .def(
          "to_json", [](const Table& t) { return table_to_json(t.table); },
          "the table's file text (schema plumb.calibration_table, docs/formats.md)")
      .def("__repr__", [](const Table& t) {
        return fmt::format("<plumb.Table '{}': {} rows, reference {:.4g} deg, sensor '{}'>", t.file,
                           t.table.rows.size(), t.table.reference_inc_deg, t.table.sensor_id);
      });

  py::class_<Noise>(m, "Noise", "A noise record (plumb noise's NOISE.json; docs/formats.md).")
      .def_property_readonly(
          "file", [](const Noise& n) { return n.file; }, "the file it was read from")
      .def_property_readonly(
          "average", [](const Noise& n) { return n.report.average; }, "raw samples per frame of the record (N)")
      .def_property_readonly(
          "period_s", [](const Noise& n) { return n.report.period_s; }, "sample period, s")
      .def_property_readonly(
          "accel_sigma",
          [](const Noise& n) {
            std::vector<double> v;
            for (const auto& a : n.report.accel.axes) v.push_back(a.sigma);
            return v;
          },
          "accelerometer sd per axis of a frame of `average` samples, normalised (|G| = 1)")
      .def_property_readonly(
          "mag_sigma",
          [](const Noise& n) -> std::optional<std::vector<double>> {
            if (!n.report.mag) return std::nullopt;
            std::vector<double> v;
            for (const auto& a : n.report.mag->axes) v.push_back(a.sigma);
            return v;
          },
          "magnetometer sd per axis, normalised (|B| = 1); None without a magnetometer")
      .def("__repr__", [](const Noise& n) {
        return fmt::format("<plumb.Noise '{}': N = {}, period {:g} s>", n.file, n.report.average, n.report.period_s);
      });

  m.def("load_table", &load_table, py::arg("path"), py::kw_only(), py::arg("accept_edited") = false,
        "Reads a calibration table (TABLE.json) as plumb correct does: its fields checked, its content digest "
        "too (an edited table is refused unless accept_edited; a table without a digest is read with a "
        "UserWarning). ValueError with plumb's message for a bad table, OSError for a file that cannot be read.");
  m.def(
      "save_table", [](const Table& t, const std::string& path) { writing([&] { write_table_file(path, t.table); }); },
      py::arg("table"), py::arg("path"),
      "Writes the table to path, whole or not at all (the format plumb calibrate writes). OSError when it cannot.");
  m.def("load_noise", &load_noise, py::arg("path"),
        "Reads a noise record (NOISE.json, plumb noise -o). ValueError with plumb's message for a bad record, "
        "OSError for a file that cannot be read.");
  m.def(
      "save_noise", [](const Noise& n, const std::string& path) { writing([&] { write_noise_file(path, n.report); }); },
      py::arg("noise"), py::arg("path"),
      "Writes the noise record to path, whole or not at all. OSError when it cannot.");

  py::class_<Base>(m, "Base",
                   "A base calibration of both triads (plumb base's BASE.json; docs/formats.md), read by "
                   "load_base or fitted by base().")
      .def_property_readonly(
          "file", [](const Base& b) { return b.file; }, "the file it was read from ('' when fitted here)")
      .def_property_readonly(
          "model", [](const Base& b) { return std::string(base_model_name(b.calibration.model)); },
          "linear, quadratic-g, quadratic or cubic")
      .def_property_readonly(
          "axes", [](const Base& b) { return b.info.axes; },
          "the axis mapping the shots were read with (the arrays given to angles/correct must be in that frame)")
      .def_property_readonly(
          "dip_deg", [](const Base& b) { return rad_to_deg(b.calibration.dip_rad); },
          "magnetic dip of the calibration site, deg")
      .def_property_readonly(
          "g_magnitude", [](const Base& b) { return b.calibration.accelerometer.magnitude; },
          "the fitted |G|, the shots' unit")
      .def_property_readonly(
          "b_magnitude", [](const Base& b) { return b.calibration.magnetometer.magnitude; },
          "the fitted |B|, the shots' unit")
      .def_property_readonly(
          "delta",
          [](const Base& b) -> std::optional<double> { return b.fit ? std::optional(b.fit->delta) : std::nullopt; },
          "PocketTopo's delta (100 x rms unit-vector residual of both triads); None for a base read from a file")
      .def_property_readonly(
          "held_out_direction_deg", [](const Base& b) { return b.fit ? b.fit->held_out_direction_deg : std::nullopt; },
          "leave-one-group-out direction error of the tool axis, deg (None with fewer than two groups or for a "
          "base read from a file)")
      .def_property_readonly(
          "bad_shots",
          [](const Base& b) {
            std::vector<std::string> v;
            if (b.fit)
              for (const ShotResidual& r : b.fit->shots)
                if (r.bad) v.push_back(r.name);
            return v;
          },
          "the names of the shots the fit calls bad (outliers)")
      .def("to_json", &base_json, "BASE.json's text, as plumb base writes it (a fitted base only)")
      .def("__repr__", [](const Base& b) {
        return fmt::format("<plumb.Base '{}': model {}>", b.file, base_model_name(b.calibration.model));
      });
  m.def("load_base", &load_base, py::arg("path"),
        "Reads a base calibration (BASE.json, plumb base -o). ValueError with plumb's message for a bad file, "
        "OSError for one that cannot be read.");
  m.def("load_shots", &load_shots, py::arg("path"), py::kw_only(), py::arg("axes") = "",
        "Reads a shots file (CSV or LAS: shot, group, gx..gz, bx..bz or mx..mz; docs/formats.md) as plumb base "
        "reads it, the columns mapped by axes (plumb's --axes text, e.g. 'gx=gy,gy=gz,gz=gx,bx=my,by=mz,bz=mx'; "
        "'' none): a dict of base()'s arguments, g, b ((N, 3), the file's units), group, name (labels), axes "
        "(the mapping as recorded).");
  m.def("base", &fit_base_arrays, py::arg("g"), py::arg("b"), py::kw_only(), py::arg("group") = py::none(),
        py::arg("name") = py::none(), py::arg("model") = "auto", py::arg("bad_shot_factor") = 3.0, py::arg("axes") = "",
        "The base calibration of both triads from calibration shots, as plumb base fits it.\n\n"
        "g, b: (N, 3) raw readings of each shot, tool frame, any units; group: (N,) labels, shots with the same "
        "non-empty group share one tool-axis direction ('' a free shot); name: (N,) labels for messages "
        "(default '1', '2', ...); model: auto (chosen by leave-one-group-out cross-validation), linear, "
        "quadratic-g, quadratic or cubic; bad_shot_factor: a shot is bad beyond this many times the others' rms "
        "residual; axes: the mapping the arrays were read with, recorded in BASE.json.\n\n"
        "Returns a Base (save_base writes it); what the data cannot determine is a UserWarning. ValueError with "
        "plumb's message when nothing can be determined, naming shots:K, the K-th shot counted from 1.");
  m.def(
      "save_base",
      [](const Base& b, const std::string& path) {
        const std::string text = base_json(b);
        writing([&] {
          AtomicOutput out(path);
          out.stream() << text;
          out.commit();
        });
      },
      py::arg("base"), py::arg("path"), "Writes a fitted base to path, whole or not at all. OSError when it cannot.");

  m.def("angles", &angles, py::arg("g"), py::arg("b") = py::none(), py::kw_only(),
        py::arg("tf_switch_deg") = default_tf_switch_deg, py::arg("base") = py::none(),
        "The angles of every reading, as plumb angles computes them.\n\n"
        "g: (N, 3) accelerometer readings, b: (N, 3) magnetometer readings or None; tool frame, any units. "
        "float64 arrays are read in place (no copy, any strides); others are converted once. "
        "tf_switch_deg: tf_ref_deg is the magnetic toolface below this inclination, the gravity toolface at and "
        "above it, deg. base: a Base, applied to every reading first (as --base).\n\n"
        "Returns a dict of (N,) arrays keyed by the columns plumb angles writes: inc_deg, tf_deg, azi_deg "
        "(deg), gtotal (g's unit), btotal (b's unit), dip_deg, gtf_deg, mtf_deg, tf_ref_deg (deg), float64 with "
        "NaN where the command line writes an empty field; flags, uint32 bits (flag_names). "
        "ValueError naming the row of a reading that is not finite, has zero length or overflows.");
  m.def("correct", &correct, py::arg("table"), py::arg("g"), py::arg("b") = py::none(), py::kw_only(),
        py::arg("method") = py::none(), py::arg("below") = "inverse_sine", py::arg("max_inc_deg") = py::none(),
        py::arg("tf_switch_deg") = default_tf_switch_deg, py::arg("noise") = py::none(),
        py::arg("row_samples") = py::none(), py::arg("sigma") = py::none(), py::arg("mag_sigma") = py::none(),
        py::arg("base") = py::none(),
        "Every reading corrected by the table, as plumb correct computes it.\n\n"
        "table: a Table (load_table); g, b as for angles(). method: spline, triangulation, linear or model "
        "(None: the table's recorded default). below: the rule under the lowest row, inverse_sine, linear_log "
        "or hold. max_inc_deg: pass every angle through above this inclination, deg (None: the table's "
        "reference row and the stand's reach). tf_switch_deg as for angles(). With noise (a Noise, each row a "
        "frame of row_samples raw samples, default the record's N) or sigma (accelerometer sd SX, SY, SZ of a "
        "row, normalised; mag_sigma the magnetometer's) the corrected angles' standard uncertainties too. The "
        "table's own base calibration (calibrate with base) is applied to every reading first, as plumb correct "
        "applies it; else base, a Base, when given (as --base).\n\n"
        "Returns the angles() columns, then inc_corr_deg, tf_corr_deg, azi_corr_deg, gtf_corr_deg, "
        "mtf_corr_deg, tf_ref_corr_deg (deg), flags, and with the noise inc_corr_sd_deg, tf_corr_sd_deg, "
        "azi_corr_sd_deg (deg): (N,) arrays, NaN where the command line writes an empty field.");
  m.def("load_stand", &load_stand, py::arg("path"), py::kw_only(), py::arg("average") = 0,
        "Reads a stand file (station, tilt, roll, gx, gy, gz; docs/formats.md) into its positions, each the mean "
        "of its station's rows (average > 0: of the first `average` rows), as plumb calibrate reads it: a dict of "
        "calibrate()'s arguments, station (labels), tilt, roll (int64), g ((N, 3) mean readings, the file's "
        "unit), samples (rows averaged). ValueError with plumb's message, OSError for a file that cannot be "
        "read.");
  m.def("load_check", &load_check, py::arg("path"),
        "Reads a check file (station, gx..bz, set_inc, set_tf, set_azi[, tilt]; docs/formats.md) into its "
        "positions, as plumb evaluate reads it: a dict of evaluate()'s arguments, station, g, b ((N, 3) mean "
        "readings), set_inc_deg, set_tf_deg, set_azi_deg (deg), tilt (int64, or None without the column), rows "
        "(rows averaged), row_step_s (the median time step between rows, s; None without a t column), g_clean, "
        "b_clean (the noise-free readings, or None without those columns). "
        "ValueError with plumb's message, OSError for a file that cannot be read.");
  m.def("calibrate", &calibrate_arrays, py::arg("tilt"), py::arg("roll"), py::arg("g"), py::kw_only(),
        py::arg("station") = py::none(), py::arg("samples") = py::none(),
        py::arg("reference_inc_deg") = paper::reference_inc_deg, py::arg("sensor_id") = "",
        py::arg("below") = "inverse_sine", py::arg("sigma") = py::none(),
        py::arg("mu") = std::array<double, 3>{0, 0, 0}, py::arg("inc_accuracy_deg") = py::none(),
        py::arg("base") = py::none(),
        "The calibration table of stand positions, as plumb calibrate makes it from a stand file: the table of "
        "toolface errors (eq. 5), the residual-error model, the default method from every method's "
        "cross-validation and, with sigma and inc_accuracy_deg, the limits (eq. 7, 9).\n\n"
        "tilt, roll: (N,) integer setting indices of each position; g: (N, 3) its mean accelerometer reading, "
        "tool frame, any unit; station: (N,) labels (default '0', '1', ...); samples: (N,) rows averaged into "
        "each (default 1). reference_inc_deg: the reference row is the tilt nearest to it, deg. below: the rule "
        "under the lowest row for the cross-validation. sigma, mu: accelerometer noise sd and mean per axis, "
        "normalised; inc_accuracy_deg: the permitted inclination error, deg. base: a Base, applied to the "
        "positions first and recorded in the table (as calibrate --base): correct and evaluate then apply it "
        "to every reading.\n\n"
        "Returns a Table (save_table writes it; it has no source digest: no stand file). ValueError with plumb's "
        "message for positions that make no table, naming positions:K, the K-th position counted from 1.");
  m.def("evaluate", &evaluate_arrays, py::arg("table"), py::arg("g"), py::arg("b"), py::arg("set_inc_deg"),
        py::arg("set_tf_deg"), py::arg("set_azi_deg"), py::kw_only(), py::arg("methods") = py::none(),
        py::arg("below") = "inverse_sine", py::arg("tilt") = py::none(), py::arg("station") = py::none(),
        py::arg("rows") = py::none(), py::arg("row_step_s") = py::none(), py::arg("g_clean") = py::none(),
        py::arg("b_clean") = py::none(), py::arg("noise") = py::none(), py::arg("row_samples") = py::none(),
        py::arg("sigma") = py::none(), py::arg("mag_sigma") = py::none(), py::arg("base") = py::none(),
        "Raw against corrected errors on check positions with known settings, as plumb evaluate --json.\n\n"
        "g, b: (N, 3) mean readings of each position; set_inc_deg, set_tf_deg, set_azi_deg: (N,) its set "
        "inclination, toolface and azimuth, deg; methods: the methods to compare (the first is the main one; "
        "default the table's recorded one); tilt: (N,) band indices (default: bands by inclination); station: "
        "labels; rows: (N,) rows averaged into each position (default 1); row_step_s: the time between rows, s "
        "(None: unknown); g_clean, b_clean: (N, 3) noise-free readings (a simulated check file's), for the "
        "noise limit of the clean readings. noise (with row_samples: raw samples per position, default the record's N) "
        "or sigma (with "
        "mag_sigma): the noise model's noise limit and the uncertainties' coverage. The table's base calibration "
        "(calibrate with base) is applied to every reading first, else base (a Base) when given.\n\n"
        "Returns the document of plumb evaluate --json as a dict (docs/formats.md, \"evaluate --json\"): per "
        "inclination band the mean and max |error| of each angle in deg, raw and corrected, with the noise "
        "limit.");
  m.def("flag_names", &flag_names, py::arg("bits"),
        "The words of the flag bits set in bits (an int from a flags array), in bit order: the words the CSV "
        "output's flags column joins by '|'. ValueError for a bit that is no flag's.");
  py::dict bits;
  for (const CorrectionFlagInfo& f : correction_flags) bits[f.word] = unsigned(f.flag);
  m.attr("FLAGS") = bits;
}
