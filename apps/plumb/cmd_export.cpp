// plumb export TABLE.json --format c-header -o FILE.h [--prefix NAME]
//   [--grid-method spline|model] [--grid-u-step S] [--grid-cols N]
// The calibration table as a C header for the firmware corrector
// (firmware/plumb_fw.h, docs/firmware.md, docs/formats.md "C header"): two
// prepared, sealed tables, validated here once so that the target only
// checks their CRC-32:
//  * PREFIX_triangulation: the nodes and their triangulation, built by the
//    firmware's own host side (firmware/plumb_fw_build.c) in float;
//  * PREFIX_grid: the library's correction by the spline surface resampled
//    on a regular grid in u = ln(theta) and toolface, for the firmware's
//    bilinear lookup; or, --grid-method model, the model method: the
//    model's four parameters, which the firmware evaluates, and its gated
//    residual on the same kind of grid;
// each with the table's fitted transverse offset and its fade above the
// stand (Corrector::stand_reach()), from which the firmware corrects the
// inclination; and the table's identity (sensor id, table digest, schema
// version).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/cross_validation.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/method.hpp>
#include <plumb/core/residual_model.hpp>
#include <plumb/core/stand_reach.hpp>
#include <plumb/core/version.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/table_file.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "plumb_fw_build.h"

namespace plumb::cli {

namespace {
struct ExportOptions {
  std::string table, format = "c-header", output, prefix = "plumb_table";
  std::string grid_method;    // empty: from the table's recorded default method (grid_method_of)
  double grid_u_step = 0.04;  // ln(theta) step of the grid's lines
  int grid_cols = 0;          // toolface columns of the grid; 0: 360 (every 1 deg), 720 for a model with an open gate
  bool accept_edited_table = false;
};

// C float literal that reads back as exactly `value` rounded to float: %.9g
// (9 significant digits round-trip every float, IEEE 754 sec. 5.12.2), with a
// decimal point added where %.9g prints an integer ("5" -> "5.0f").
std::string float_literal(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(value)));
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}

// Text safe inside a C block comment: printable ASCII only, no "*/", no "??" (trigraphs).
std::string comment_text(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    const char shown = (u >= 0x20 && u < 0x7f) ? c : '?';  // a newline would end a "//"-free comment line
    if (!out.empty() && ((shown == '/' && out.back() == '*') || (shown == '?' && out.back() == '?')))
      out += ' ';  // */, trigraphs (also of two characters shown as '?')
    out += shown;
  }
  return out;
}

// A C string literal of `text` (octal escapes for anything not printable).
std::string string_literal(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u >= 0x20 && u < 0x7f && c != '?') {  // '?' escaped: no trigraphs
      out += c;
    } else {
      out += fmt::format("\\{:03o}", u);
    }
  }
  return out + "\"";
}

bool is_c_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The library's correction (Corrector::dphi_deg with the grid's method) on
// the grid: lines u_first + k u_step, k < lines, columns every 2 pi / cols,
// from two steps below the lowest node (so that the rule below the lowest
// row, continued from the grid's first two lines, is the library's rule:
// both lines lie under the lowest row, where the library's value is that
// rule) to one step above the top node. The model method's grid holds only
// its gated residual k r: the library's correction minus the model's own
// part wrap(phi_model - phi) with the offset's fraction there
// (StandReach::weight), which the firmware computes; below the lowest
// row the residual is held (the firmware's rule hold), above the top row it
// is the top row's. Bounds: at each column the library's region bounds
// u_0(phi) (below -> inside) and u_top(phi) (inside -> above), found by
// bisection on the region it reports; the model has no "above" (it corrects
// there), so its top bound is 2 > ln(pi), above every inclination.
struct Grid {
  int lines = 0, cols = 0;
  float u_first = 0, u_step = 0;
  std::vector<float> v, bounds;
};

Grid resample_grid(const CalibrationTable& table, const Corrector& lib, double u_step, int cols) {
  double u_lo = INFINITY, u_hi = -INFINITY;
  for (const auto& r : table.rows)
    for (const auto& n : r.nodes) {
      u_lo = std::min(u_lo, std::log(n.inc_deg * std::numbers::pi / 180.0));
      u_hi = std::max(u_hi, std::log(n.inc_deg * std::numbers::pi / 180.0));
    }
  constexpr float kNeverAboveU = 2.0f;  // > ln(pi): no inclination is above it
  const ResidualModel* model = lib.residual_model();
  Grid g;
  g.cols = cols;
  g.u_step = static_cast<float>(u_step);
  g.u_first = static_cast<float>(u_lo - 2.0 * u_step);
  g.lines = static_cast<int>(std::ceil((u_hi - double(g.u_first)) / double(g.u_step))) + 2;
  const auto phi_of = [&](int m) { return double(float(double(m) * 2.0 * std::numbers::pi / cols)); };
  for (int k = 0; k < g.lines; ++k)
    for (int m = 0; m < cols; ++m) {
      const double theta = std::exp(double(g.u_first) + double(k) * double(g.u_step)), phi = phi_of(m);
      double v = lib.dphi_deg(theta, phi).value;
      if (model) {  // dphi = -e_model + k r (deg), e_model with the fade's fraction of the offset
        const Vec3<double> reading = node_reading(theta, phi);
        const auto e = model->toolface_error_rad(reading, lib.stand_reach()->weight(reading.z));
        if (e) v += rad_to_deg(*e);
      }
      g.v.push_back(static_cast<float>(v));
    }
  const double u_top = double(g.u_first) + double(g.lines - 1) * double(g.u_step);
  auto bound = [&](int m, auto past) {  // smallest u where past(region) holds, to 1e-9
    double lo = double(g.u_first), hi = u_top;
    while (hi - lo > 1e-9) {
      const double mid = 0.5 * (lo + hi);
      (past(lib.dphi_deg(std::exp(mid), phi_of(m)).region) ? hi : lo) = mid;
    }
    return static_cast<float>(hi);
  };
  g.bounds.resize(2 * std::size_t(cols));
  for (int m = 0; m < cols; ++m) {
    g.bounds[std::size_t(m)] = bound(m, [](Region r) { return r != Region::below; });
    g.bounds[std::size_t(cols + m)] = model ? kNeverAboveU : bound(m, [](Region r) { return r == Region::above; });
  }
  return g;
}

// The header's line on the inclination's correction by `lib`'s offset.
std::string offset_comment(const Corrector& lib, const std::string& tables) {
  const StandReach* r = lib.stand_reach();
  if (!r) return fmt::format(" * inclination ({}): {}.\n", tables, comment_text(lib.offset_note()));
  const ResidualModel& m = *lib.offset_model();
  return fmt::format(
      " * inclination ({}): the table's offset d0 = ({:.4g}, {:.4g}), mu = ({:.4g}, {:.4g}) rad\n"
      " * taken out in full up to the stand's top row ({:.4f} deg), fading above it{}.\n",
      tables, m.d0[0], m.d0[1], m.mu[0], m.mu[1], r->top_inc_deg(),
      r->beyond_inc_deg() ? fmt::format(" to none from {:.4f} deg (beyond_stand)", *r->beyond_inc_deg())
                          : std::string(", never to none"));
}

// The header's comment: what it holds, of which table, its limits and its offset.
std::string header_comment(const CalibrationTable& t, const std::string& prefix, const std::string& digest,
                           const std::string& grid_method, const Grid& grid, const Corrector& tri, const Corrector& lib,
                           const std::string& method_note) {
  std::string h = fmt::format(
      "/* {}.h - calibration table for the plumb firmware corrector (firmware/plumb_fw.h).\n"
      " * Generated by plumb {}: {}. Do not edit.\n"
      " * sensor: {}\n"
      " * table: schema {} version {}, sha256 {} (of the table's JSON as plumb writes it)\n"
      " * table made by {} from {} (sha256 {}), reference tilt {} at {:.4f} deg\n"
      " * {} rows (stand inclinations) x {} roll positions; validated by plumb export.\n"
      " * {}_triangulation: the nodes' triangulation; {}_grid: the {} on\n"
      " * {} lines (u = ln(theta_rad) from {:.9g}, step {:.9g}) x {} toolface columns.\n"
      " * Each is sealed with its CRC-32: call plumb_fw_check once at start-up.\n",
      prefix, version_string, comment_text(command_line()), comment_text(t.sensor_id), CalibrationTable::schema_name,
      CalibrationTable::schema_version, digest, comment_text(t.created_by), comment_text(t.source_file),
      comment_text(t.source_sha256), t.reference_tilt, t.reference_inc_deg, t.rows.size(), t.rows.front().nodes.size(),
      prefix, prefix,
      grid_method == "model" ? "model method: its parameters, and its gated residual" : "spline's correction",
      grid.lines, double(grid.u_first), double(grid.u_step), grid.cols);
  h += fmt::format(" * {}\n", comment_text(method_note));
  if (!t.accepted_edit.empty()) h += fmt::format(" * WARNING: {}\n", comment_text(t.accepted_edit));
  if (t.limits) {
    h += fmt::format(" * limits (the paper's eq. (7) and (9)): dead zone theta_lim = {:.6g} deg (eq. 7)",
                     t.limits->inc_lim_deg);
    h += t.limits->inc_min_deg ? fmt::format(", theta_min = {:.6g} deg (eq. 9)\n", *t.limits->inc_min_deg)
                               : fmt::format("; no theta_min ({})\n", comment_text(t.limits->inc_min_note));
  } else {
    h += " * no limits: the table has none (plumb limits stores them), so nothing is flagged dead_zone.\n";
  }
  if (tri.stand_reach() || !lib.stand_reach()) {
    h += offset_comment(lib, "both tables");
  } else {  // only the model method has a model (fitted now)
    h += offset_comment(tri, prefix + "_triangulation");
    h += offset_comment(lib, prefix + "_grid");
  }
  return h + " */\n";
}

// The guard's opening, the layout check and the identity macros.
std::string header_macros(const CalibrationTable& t, const std::string& prefix, const std::string& digest) {
  const std::string macro = upper(prefix);
  std::string h = fmt::format("#ifndef {0}_H\n#define {0}_H\n\n#include \"plumb_fw.h\"\n\n", macro);
  h += fmt::format("#if PLUMB_FW_SCHEMA != {}u\n#error \"{}.h was written for plumb_fw.h layout {}\"\n#endif\n\n",
                   PLUMB_FW_SCHEMA, prefix, PLUMB_FW_SCHEMA);
  h += fmt::format("#define {}_SENSOR_ID {}\n", macro, string_literal(t.sensor_id));
  h += fmt::format("#define {}_TABLE_SHA256 {}\n", macro, string_literal(digest));
  h += fmt::format("#define {}_TABLE_SCHEMA_VERSION {}\n", macro, CalibrationTable::schema_version);
  h += fmt::format("#define {}_SOURCE_SHA256 {}\n", macro, string_literal(t.source_sha256));
  h += fmt::format("#define {}_PLUMB_VERSION {}\n", macro, string_literal(version_string));
  h +=
      fmt::format("#define {}_ROWS {}\n#define {}_COLS {}\n", macro, t.rows.size(), macro, t.rows.front().nodes.size());
  return h;
}

// The header's C definitions, each named PREFIX_NAME, appended to `h`.
class CDefinitions {
 public:
  CDefinitions(std::string& h, const std::string& prefix) : h_(h), prefix_(prefix) {}
  // static const float PREFIX_NAME[n], `per_line` to a line, after the comment `what`.
  void array(const std::string& name, const char* what, const float* a, std::size_t n, std::size_t per_line) {
    h_ += fmt::format("\n/* {} */\nstatic const float {}_{}[{}] = {{\n", what, prefix_, name, n);
    for (std::size_t i = 0; i < n; i += per_line) {
      h_ += "   ";
      for (std::size_t k = i; k < std::min(n, i + per_line); ++k) h_ += " " + float_literal(a[k]) + ",";
      h_ += "\n";
    }
    h_ += "};\n";
  }
  // static const plumb_fw_table PREFIX_NAME, its arrays named by the C expressions given.
  void table(const std::string& name, const plumb_fw_table& x, const char* phi, const char* u, const char* v,
             const char* range, const char* rungs) {
    const plumb_fw_options& o = x.options;
    h_ += fmt::format(
        "\nstatic const plumb_fw_table {}_{} = {{\n"
        "    {}u, {}u, {}, {}, {}, {}, {},\n"
        "    {{{}u, {}, {}, {}, {}u}},\n"
        "    {{{}, {}, {}, {}}}, /* offset: d0_x, d0_y, mu_x, mu_y */\n"
        "    {{{}, {}, {}, {}}}, /* fade: z_top - 1, z_beyond - 1, v1, v2 */\n"
        "    {}, {}, {}, {}, {},\n"
        "    0x{:08X}u /* CRC-32 */\n}};\n",
        prefix_, name, x.schema, x.method, x.rows, x.cols, x.strip_rungs, float_literal(x.u_first),
        float_literal(x.u_step), o.has, float_literal(o.inc_lim_deg), float_literal(o.inc_min_deg),
        float_literal(o.max_inc_deg), o.below, float_literal(x.offset[0]), float_literal(x.offset[1]),
        float_literal(x.offset[2]), float_literal(x.offset[3]), float_literal(x.fade[0]), float_literal(x.fade[1]),
        float_literal(x.fade[2]), float_literal(x.fade[3]), phi, u, v, range, rungs, x.crc32);
  }
  // PREFIX_name as a C expression.
  std::string name(const char* name) const { return prefix_ + "_" + name; }

 private:
  std::string& h_;
  const std::string& prefix_;
};

// PREFIX_triangulation and its arrays.
void triangulation_definitions(CDefinitions& c, const plumb_fw_table& tri) {
  const std::size_t nodes = std::size_t(tri.rows) * std::size_t(tri.cols + 2);
  c.array("tri_phi_rad",
          "triangulation: each row's node toolfaces, rad: its last - 2 pi, its nodes sorted, its first + 2 pi",
          tri.phi_rad, nodes, std::size_t(tri.cols + 2));
  c.array("tri_u", "triangulation: u = ln(theta_rad) of the same nodes (eq. 2)", tri.u, nodes,
          std::size_t(tri.cols + 2));
  c.array("tri_v", "triangulation: dphi_ij of the same nodes, deg (eq. 5)", tri.v, nodes, std::size_t(tri.cols + 2));
  c.array("tri_rungs", "triangulation: per strip and rung, lower (phi, u, v), upper (phi, u, v), plane dv/dphi, dv/du",
          tri.rungs, std::size_t(tri.rows - 1) * std::size_t(tri.strip_rungs) * PLUMB_FW_RUNG_FLOATS,
          PLUMB_FW_RUNG_FLOATS);
  c.table("triangulation", tri, c.name("tri_phi_rad").c_str(), c.name("tri_u").c_str(), c.name("tri_v").c_str(), "NULL",
          c.name("tri_rungs").c_str());
}

// PREFIX_grid and its arrays.
void grid_definitions(CDefinitions& c, const std::string& grid_method, const Grid& grid,
                      const plumb_fw_table& grid_table) {
  c.array("grid_v",
          grid_method == "model"
              ? "grid: the model method's gated residual k r, deg, line by line (u), column by column (toolface)"
              : "grid: the spline's dphi, deg, line by line (u), column by column (toolface)",
          grid.v.data(), grid.v.size(), std::size_t(grid.cols));
  c.array("grid_bounds", "grid: per column the lowest row's u, then the top row's u (the regions)", grid.bounds.data(),
          grid.bounds.size(), std::size_t(grid.cols));
  c.table("grid", grid_table, "NULL", "NULL", c.name("grid_v").c_str(), c.name("grid_bounds").c_str(), "NULL");
}

std::string c_header(const CalibrationTable& t, const std::string& prefix, const plumb_fw_table& tri,
                     const std::string& grid_method, const Grid& grid, const plumb_fw_table& grid_table,
                     const Corrector& tri_lib, const Corrector& lib, const std::string& method_note) {
  const std::string digest = sha256_hex(table_to_json(t));
  std::string h = header_comment(t, prefix, digest, grid_method, grid, tri_lib, lib, method_note);
  h += header_macros(t, prefix, digest);
  CDefinitions c(h, prefix);
  triangulation_definitions(c, tri);
  grid_definitions(c, grid_method, grid, grid_table);
  h += fmt::format("\n#endif /* {}_H */\n", upper(prefix));
  return h;
}

void check_export_options(const ExportOptions& o) {
  if (o.format != "c-header") throw UsageError(fmt::format("--format: '{}' is not one of c-header", o.format));
  if (!is_c_identifier(o.prefix)) throw UsageError(fmt::format("--prefix: '{}' is not a C identifier", o.prefix));
  // The header's guard PREFIX_H, its macros PREFIX_* and its tables prefix_*
  // must not be the firmware's own (plumb_fw.h: PLUMB_FW_H, PLUMB_FW_*,
  // plumb_fw_*), nor a name C reserves (a leading underscore).
  const std::string macro = upper(o.prefix);
  if (macro == "PLUMB_FW" || macro.rfind("PLUMB_FW_", 0) == 0 || o.prefix.front() == '_')
    throw UsageError(fmt::format("--prefix: '{}' makes names of {}: choose another", o.prefix,
                                 o.prefix.front() == '_' ? "the C implementation (a leading underscore)"
                                                         : "the firmware's own plumb_fw.h (PLUMB_FW_H, plumb_fw_*)"));
  if (!(std::isfinite(o.grid_u_step) && o.grid_u_step >= 1e-3 && o.grid_u_step <= 1.0))
    throw UsageError(fmt::format("--grid-u-step: {} is not in [0.001, 1]", o.grid_u_step));
  if (!o.grid_method.empty() && o.grid_method != "spline" && o.grid_method != "model")
    throw UsageError(fmt::format("--grid-method: '{}' is not one of spline, model", o.grid_method));
  if (o.grid_cols != 0 && (o.grid_cols < 8 || o.grid_cols > 1440))
    throw UsageError(fmt::format("--grid-cols: {} is not in [8, 1440]", o.grid_cols));
}

// The table fits the firmware's arrays.
void check_firmware_size(const CalibrationTable& table, const std::string& path) {
  const std::size_t rows = table.rows.size();
  const std::size_t cols = table.rows.empty() ? 0 : table.rows.front().nodes.size();
  if (rows > PLUMB_FW_MAX_ROWS || cols > PLUMB_FW_MAX_COLS)
    throw DataError(path, 0,
                    fmt::format("table has {} rows x {} roll positions; the firmware corrector holds at most {} x {} "
                                "(PLUMB_FW_MAX_ROWS, PLUMB_FW_MAX_COLS in firmware/plumb_fw.h)",
                                rows, cols, PLUMB_FW_MAX_ROWS, PLUMB_FW_MAX_COLS));
}

// The firmware's options from the table's limits: below the lowest row by the inverse sine.
plumb_fw_options firmware_options(const CalibrationTable& table) {
  plumb_fw_options options{};
  options.below = PLUMB_FW_BELOW_INVERSE_SINE;
  if (table.limits) {
    options.has |= PLUMB_FW_HAS_INC_LIM;
    options.inc_lim_deg = static_cast<float>(table.limits->inc_lim_deg);
    if (table.limits->inc_min_deg) {
      options.has |= PLUMB_FW_HAS_INC_MIN;
      options.inc_min_deg = static_cast<float>(*table.limits->inc_min_deg);
    }
  }
  return options;
}

// The firmware's own build of the triangulation, in float.
std::unique_ptr<plumb_fw_build> firmware_triangulation(const CalibrationTable& table, const plumb_fw_options& options,
                                                       const std::string& path) {
  std::vector<float> inc, tf, dphi;
  for (const auto& r : table.rows)
    for (const auto& n : r.nodes) {
      inc.push_back(static_cast<float>(n.inc_deg));
      tf.push_back(static_cast<float>(n.tf_deg));
      dphi.push_back(static_cast<float>(n.dphi_deg));
    }
  const int rows = int(table.rows.size()), cols = table.rows.empty() ? 0 : int(table.rows.front().nodes.size());
  auto build = std::make_unique<plumb_fw_build>();
  const int rc = plumb_fw_build_triangulation(build.get(), inc.data(), tf.data(), dphi.data(), rows, cols, &options);
  if (rc != PLUMB_FW_OK)
    throw DataError(path, 0,
                    fmt::format("the firmware's triangulation refuses the table in float ({}, row {}, position {})",
                                plumb_fw_error_name(rc), build->error_row, build->error_col));
  return build;
}

// The grid's toolface columns: --grid-cols, else every 1 deg; for the model
// with a residual (a row whose gate is open) every 0.5 deg, because the
// residual's spline has kinks in toolface that 360 columns follow only to
// 1.7e-3 deg (docs/firmware.md, Accuracy).
int grid_columns(const ExportOptions& o, const Corrector& lib, bool model) {
  if (o.grid_cols != 0) return o.grid_cols;
  const auto& rows_of = lib.residual_model();
  const bool open_gate =
      model && rows_of &&
      std::any_of(rows_of->rows.begin(), rows_of->rows.end(), [](const ResidualModelRow& r) { return r.gate > 0; });
  return open_gate ? 720 : 360;
}

// The table's offset and fade as `lib` corrects the inclination (none when
// the table has no model), and the table sealed.
void set_offset(plumb_fw_table& t, const Corrector& lib) {
  const StandReach* reach = lib.stand_reach();
  if (!reach) {
    (void)plumb_fw_set_offset(&t, nullptr);
    return;
  }
  const StandReach::Terms& r = reach->terms();
  const double terms[10] = {r.d0x, r.d0y, r.mux, r.muy, r.v0, r.v1, r.v2, r.z_top, r.v_top, r.z_beyond};
  if (plumb_fw_set_offset(&t, terms) != PLUMB_FW_OK)  // a model the library accepted is finite
    throw std::logic_error("plumb export: the table's offset is not finite");
}

// PREFIX_grid's table over `grid`, sealed: the grid's method, or the model
// method with its residual held below the lowest row; the offset of `lib`
// (for the model method its own model).
plumb_fw_table grid_table(const Grid& grid, const plumb_fw_options& options, const Corrector& lib, bool model) {
  plumb_fw_table g{};
  g.method = model ? PLUMB_FW_MODEL : PLUMB_FW_GRID;
  g.rows = grid.lines;
  g.cols = grid.cols;
  g.u_first = grid.u_first;
  g.u_step = grid.u_step;
  g.options = options;
  if (model) g.options.below = PLUMB_FW_BELOW_HOLD;
  g.v = grid.v.data();
  g.u_range = grid.bounds.data();
  set_offset(g, lib);
  return g;
}

// PREFIX_grid's method: --grid-method, else the table's recorded default
// (calibrate's cross-validation; spline for a table without one), as
// correct, evaluate and report follow it: the model method as the model
// grid, spline as the spline's grid, triangulation as PREFIX_triangulation
// (beside the spline's grid); a default the firmware does not have is
// refused, naming it.
std::string grid_method_of(const ExportOptions& o, const CalibrationTable& table) {
  if (!o.grid_method.empty()) return o.grid_method;
  const MethodInfo& d = method_info(recorded_default_method(table));
  if (!d.firmware)
    throw DataError(o.table, 0,
                    fmt::format("the table's recorded default method is {}, which the firmware corrector does not "
                                "have: give --grid-method spline or model to export another method",
                                d.name));
  return d.method == InterpolationMethod::model ? "model" : "spline";
}

void run_export(const ExportOptions& given, OutputScope& outputs) {
  check_export_options(given);
  const CalibrationTable table = load_table(given.table, given.accept_edited_table);
  if (table.base)
    throw DataError(given.table, 0,
                    fmt::format("the table records the base calibration {}, and the firmware corrector does not "
                                "apply a base calibration: its corrections would be of uncalibrated readings",
                                one_line(table.base->file)));
  ExportOptions o = given;
  o.grid_method = grid_method_of(given, table);
  check_firmware_size(table, o.table);
  // The library's own check first (a DataError naming the rows and nodes),
  // then the firmware's build of the same triangulation in float, with the
  // offset the library's triangulation corrects the inclination by.
  const Corrector tri(table, CorrectorOptions{InterpolationMethod::triangulation, Extrapolation::inverse_sine, {}},
                      o.table);
  // The grid's method through the library's one evaluation path; the model
  // method fits the model now when the table has none (a DataError when it
  // cannot).
  const bool model = o.grid_method == "model";
  const Corrector lib(
      table,
      CorrectorOptions{
          model ? InterpolationMethod::model : InterpolationMethod::spline, Extrapolation::inverse_sine, {}},
      o.table);
  const plumb_fw_options options = firmware_options(table);
  const auto build = firmware_triangulation(table, options, o.table);
  set_offset(build->table, tri);
  const Grid grid = resample_grid(table, lib, o.grid_u_step, grid_columns(o, lib, model));
  const plumb_fw_table g = grid_table(grid, options, lib, model);
  AtomicOutput out(o.output, outputs);
  const std::string default_name = method_name(recorded_default_method(table));
  const std::string method_note =
      given.grid_method.empty()
          ? fmt::format("the table's recorded default method, {}: {}", default_name,
                        default_name == "triangulation" ? o.prefix + "_triangulation" : o.prefix + "_grid")
          : fmt::format("{}_grid by --grid-method {}; the table's recorded default method is {}", o.prefix,
                        o.grid_method, default_name);
  out.stream() << c_header(table, o.prefix, build->table, o.grid_method, grid, g, tri, lib, method_note);
  out.commit();
}
}  // namespace

void add_export(CLI::App& app, OutputScope& outputs) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand("export", "Write the table for the firmware corrector as a C header");
  input_file(cmd->add_option("table", o->table, "table JSON"))->required();
  cmd->add_option("--format", o->format, "output format: c-header (the only one)")->capture_default_str();
  output_file(cmd->add_option("-o,--output", o->output, "header to write; - for stdout"))->required();
  cmd->add_option("--prefix", o->prefix, "C name of the tables; macros are its upper case")->capture_default_str();
  cmd->add_option("--grid-method", o->grid_method,
                  "PREFIX_grid: spline (its correction on the grid) or model (the model method); default: the "
                  "table's recorded default method (model: model; spline or triangulation: spline)");
  cmd->add_option("--grid-u-step", o->grid_u_step, "grid step in ln(theta)")->capture_default_str();
  cmd->add_option("--grid-cols", o->grid_cols,
                  "grid columns in toolface, in [8, 1440] (default 360; 720 for --grid-method model when the "
                  "residual's gate is open in a row)");
  add_accept_edited_table(*cmd, o->accept_edited_table);
  cmd->footer(
      "Writes static const plumb_fw_table PREFIX_triangulation and PREFIX_grid (the spline's correction on a\n"
      "regular grid, or the model method: its parameters and its residual on that grid), each sealed with a CRC-32, "
      "and PREFIX_SENSOR_ID, _TABLE_SHA256, "
      "_TABLE_SCHEMA_VERSION.\n"
      "Check them with plumb_fw_check, correct with plumb_fw_correct (firmware/plumb_fw.h; docs/firmware.md).");
  cmd->callback([o, &outputs] { naming_input_on_bad_alloc(o->table, [&] { run_export(*o, outputs); }); });
}

}  // namespace plumb::cli
