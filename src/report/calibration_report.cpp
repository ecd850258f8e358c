// The calibration report of one tool; see plumb/report/calibration_report.hpp.
#include "plumb/report/calibration_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/core/limits.hpp>
#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/core/version.hpp>
#include <plumb/io/check_file.hpp>
#include <plumb/io/check_results_file.hpp>
#include <plumb/io/evaluation_file.hpp>
#include <plumb/io/model_run_file.hpp>
#include <plumb/io/noise_file.hpp>
#include <plumb/io/stand_file.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/report/certificate.hpp>

#include "core/circular.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"

namespace plumb {

namespace {

using report::Axis;
using report::Figure;
using report::Panel;
using report::Series;
using report::Style;

/// A published number as the paper prints it: three significant digits and an
/// unpadded exponent (paper::mean_sigma_inc_deg -> "7.07e-3").
std::string paper_notation(double v) {
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  return fmt::format("{:.2f}e{}", v / std::pow(10.0, e), e);
}
/// Fewest rows of a stand position to speak of a spread.
constexpr std::size_t kMinSpreadRows = 8;
/// Where sin(theta)/sigma exceeds this the first-order toolface spread equals
/// the exact one; below it the exact curve is drawn too.
constexpr double kFirstOrderGamma = 50.0;

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(lo * std::pow(hi / lo, k / double(n - 1)));
  return v;
}

std::string num(double v, int digits = 4) { return fmt::format("{:.{}g}", v, digits); }

Panel panel(std::string title, Axis x, Axis y, std::vector<Series> series) {
  Panel p;
  p.title = std::move(title);
  p.x_axis = std::move(x);
  p.y_axis = std::move(y);
  p.series = std::move(series);
  return p;
}

Figure figure(std::string id, std::string title, std::string caption, std::vector<Panel> panels, int columns = 1) {
  Figure f;
  f.id = std::move(id);
  f.title = std::move(title);
  f.caption = std::move(caption);
  f.panels = std::move(panels);
  f.columns = columns;
  return f;
}

Axis axis(std::string label, bool log = false) {
  Axis a;
  a.label = std::move(label);
  a.log = log;
  return a;
}

Vec3<double> accel_sigma(const NoiseReport& noise) {
  const auto& a = noise.accel.axes;
  return {a[0].sigma, a[1].sigma, a[2].sigma};
}

/// The noise model the report runs: the record's accelerometer sigmas, the
/// report's seed and draws.
ModelOptions report_model(const NoiseReport& noise, const CalibrationReportOptions& options) {
  ModelOptions mo;
  mo.sigma = accel_sigma(noise);
  mo.samples = options.mc_samples;
  mo.seed = options.seed;
  return mo;
}

}  // namespace

// ---------------------------------------------------------------- loading

StandSpreads read_stand_spreads(std::istream& input, const std::string& name, const AxisMap& axes) {
  const StandRows rows = read_stand_rows(input, name, axes);
  StandSpreads out;
  for (const StandStation& s : rows.stations) {
    std::vector<double> tf;
    Vec3<double> sum{0, 0, 0};
    for (std::size_t k = 0; k < s.readings.size(); ++k) {
      const Vec3<double>& g = s.readings[k];
      const auto phi = toolface_rad(g);
      if (!phi) throw DataError(name, s.reading_lines[k], "a vertical raw sample has no toolface");
      tf.push_back(*phi);
      sum.x += g.x;
      sum.y += g.y;
      sum.z += g.z;
    }
    if (tf.size() < kMinSpreadRows) continue;
    const double mean_tf = *circular_mean_rad<double>(tf);
    out.positions.push_back({rad_to_deg(inclination_rad(sum)), rad_to_deg(*toolface_rad(sum)),
                             rad_to_deg(*rms_deviation_rad<double>(tf, mean_tf)), tf.size()});
  }
  out.row_step_s = rows.row_step_s;
  return out;
}

namespace {

/// The positions of an evaluation file are those of the check file: as
/// many, the same stations with the same set values, in its order.
void check_positions_of(const std::vector<CheckResult>& positions, const CalibrationReportData& d) {
  if (positions.size() != d.checks.size())
    throw DataError(d.positions_file, 0,
                    fmt::format("{} positions, the check file {} has {}: not an evaluation of it", positions.size(),
                                d.check_file, d.checks.size()));
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const CheckResult& p = positions[k];
    const CheckPosition& c = d.checks[k];
    if (p.station != c.station || p.set_inc_deg != c.set_inc_deg || p.set_tf_deg != c.set_tf_deg ||
        p.set_azi_deg != c.set_azi_deg)
      throw DataError(d.positions_file, 0,
                      fmt::format("position {} is station '{}' set at {}, {}, {} deg; the check file {} has '{}' at "
                                  "{}, {}, {} deg there: not an evaluation of it",
                                  k + 1, p.station, p.set_inc_deg, p.set_tf_deg, p.set_azi_deg, d.check_file, c.station,
                                  c.set_inc_deg, c.set_tf_deg, c.set_azi_deg));
  }
}

/// The evaluation evaluate wrote, when the files name one: the evaluation
/// file's bands with the positions file's positions.
void load_evaluation(const CalibrationReportFiles& files, CalibrationReportData& d) {
  if (files.evaluation_path.empty() && files.positions_path.empty()) return;
  if (files.positions_path.empty())
    throw ParameterError("positions_path", "an evaluation file needs the positions file evaluate -o wrote with it");
  if (files.evaluation_path.empty())
    throw ParameterError("evaluation_path", "a positions file needs the evaluation file evaluate --json wrote");
  d.evaluation_file = files.evaluation_path;
  d.evaluation = read_evaluation_file(files.evaluation_path).evaluation;
  Input in(files.positions_path);
  d.positions_file = in.name();
  d.evaluation->positions = read_check_results(in.stream(), in.name());
  check_positions_of(d.evaluation->positions, d);
  std::size_t in_bands = 0;
  for (const BandStats& b : d.evaluation->bands) in_bands += b.n;
  if (in_bands != d.evaluation->positions.size())
    throw DataError(d.evaluation_file, 0,
                    fmt::format("its bands hold {} positions, {} has {}: not the same evaluation", in_bands,
                                d.positions_file, d.evaluation->positions.size()));
}

}  // namespace

CalibrationReportData load_calibration_report_data(const CalibrationReportFiles& files) {
  CalibrationReportData d;
  TableFile table = read_table_file(files.table_path, TableReadOptions{files.accept_edited_table});
  d.table = std::move(table.table);
  d.table_warning = std::move(table.warning);
  d.table_file = files.table_path;
  d.noise = read_noise_file(files.noise_path);
  d.noise_file = files.noise_path;
  {
    naming_input_on_bad_alloc(files.stand_path, [&] {
      const std::string bytes = read_whole(files.stand_path);
      check_table_source(d.table, files.table_path, files.stand_path, bytes);
      std::istringstream stand(bytes);
      d.stand = read_stand_spreads(stand, files.stand_path, files.axes);
    });
  }
  {
    Input check(files.check_path);
    d.checks = read_check_positions(check.stream(), check.name(), files.axes);
    d.check_file = check.name();
  }
  if (!files.model_path.empty()) {
    d.model = read_model_file(files.model_path);
    d.model_file = files.model_path;
  }
  load_evaluation(files, d);
  return d;
}

// ---------------------------------------------------------------- noise section

double NoiseCurves::sigma_tf_at(double inc) const {
  const auto it = std::lower_bound(inc_deg.begin(), inc_deg.end(), inc);
  if (it == inc_deg.begin()) return sigma_tf_deg.front();
  if (it == inc_deg.end()) return sigma_tf_deg.back();
  const std::size_t k = static_cast<std::size_t>(it - inc_deg.begin());
  const double t = std::log(inc / inc_deg[k - 1]) / std::log(inc_deg[k] / inc_deg[k - 1]);
  return std::exp(std::log(sigma_tf_deg[k - 1]) + t * (std::log(sigma_tf_deg[k]) - std::log(sigma_tf_deg[k - 1])));
}

NoiseCurves noise_curves(const ModelRun& run, const ModelOptions& model, const std::string& file, std::string source) {
  if (run.rows.size() < 2) throw DataError(file, 0, "the model has fewer than two inclinations");
  NoiseCurves c;
  c.source = std::move(source);
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const ModelRunRow& row = run.rows[k];
    const auto field = [&](const char* key) { return fmt::format("field 'rows[{}].{}'", k, key); };
    if (!(row.inc_deg > 0) || (k > 0 && !(row.inc_deg > run.rows[k - 1].inc_deg)))
      throw DataError(file, 0,
                      fmt::format("{}: {} deg; the report needs inclinations > 0 in increasing order", field("inc_deg"),
                                  row.inc_deg));
    if (!row.sigma_tf_deg || !(*row.sigma_tf_deg > 0))
      throw DataError(file, 0, field("sigma_tf_deg") + ": the report draws it on a log axis and needs a number > 0");
    if (!row.sigma_inc_deg) throw DataError(file, 0, field("sigma_inc_deg") + ": the report needs a number");
    c.inc_deg.push_back(row.inc_deg);
    c.sigma_tf_deg.push_back(*row.sigma_tf_deg);
    c.sigma_inc_deg.push_back(*row.sigma_inc_deg);
  }
  const Vec3<double>& sigma = model.sigma;
  const auto tf_grid = toolface_grid_rad(model);
  const double n_tf = static_cast<double>(tf_grid.size());
  const double sigma_max = std::max({sigma.x, sigma.y, sigma.z});
  for (std::size_t k = 0; k < c.inc_deg.size(); ++k) {
    c.mean_sigma_inc_deg += c.sigma_inc_deg[k];
    const double inc_rad = deg_to_rad(c.inc_deg[k]);
    double ft = 0, fi = 0;
    for (double tf : tf_grid) {
      ft += first_order_sigma_tf_rad(sigma, inc_rad, tf);
      fi += first_order_sigma_inc_rad(sigma, inc_rad, tf);
    }
    c.first_order_tf_deg.push_back(rad_to_deg(ft / n_tf));
    c.first_order_inc_deg.push_back(rad_to_deg(fi / n_tf));
    // Every fourth inclination of a dense grid is plenty for a curve.
    if (std::sin(inc_rad) / sigma_max < kFirstOrderGamma && (c.inc_deg.size() < 80 || k % 4 == 0)) {
      const double one[] = {inc_rad};
      c.exact_tf_deg.push_back(rad_to_deg(run_analytic(model, one).front().sigma_tf_rad));
      c.exact_inc_deg.push_back(c.inc_deg[k]);
    }
  }
  c.mean_sigma_inc_deg /= static_cast<double>(c.inc_deg.size());
  return c;
}

Figure toolface_noise_figure(const NoiseCurves& c) {
  std::vector<Series> series = {Series{"Monte Carlo", c.inc_deg, c.sigma_tf_deg, Style::points},
                                Series{"first-order sigma/sin(theta)", c.inc_deg, c.first_order_tf_deg, Style::lines}};
  // The closed form is drawn where first order fails; a model whose
  // inclinations all lie where it holds (--inc 10:20:1) has no such points.
  if (!c.exact_inc_deg.empty())
    series.push_back(Series{"exact projected normal", c.exact_inc_deg, c.exact_tf_deg, Style::lines});
  Panel p = panel("", axis("inclination (deg)", true), axis("<sigma_tf> (deg)", true), std::move(series));
  return figure("fig1", "Toolface noise against inclination (paper Fig. 1)",
                "Mean over toolface of the RMS toolface deviation caused by the accelerometer "
                "noise. First order fails as the inclination goes to 0; the projected-normal "
                "closed form does not.",
                {p});
}

Figure inclination_noise_figure(const NoiseCurves& c) {
  Panel p = panel("", axis("inclination (deg)"), axis("<sigma_inc> (deg)"),
                  {Series{"Monte Carlo", c.inc_deg, c.sigma_inc_deg, Style::linespoints},
                   Series{"first order", c.inc_deg, c.first_order_inc_deg, Style::lines}});
  // The paper's model <sigma_theta> (Fig. 2), drawn for comparison.
  p.y_marks.push_back(
      {paper::mean_sigma_inc_deg, fmt::format("paper: {} deg", paper_notation(paper::mean_sigma_inc_deg))});
  return figure("fig2", "Inclination noise against inclination (paper Fig. 2)",
                fmt::format("Flat in inclination; mean of the Monte Carlo curve {:.3e} deg.", c.mean_sigma_inc_deg),
                {p});
}

StandSpreadComparison compare_stand_spreads(const StandSpreads& stand, const NoiseReport& noise,
                                            const ModelOptions& model, const std::string& noise_file) {
  // The stand's rows are frames of N raw samples: N from the rows' time
  // step and the record's sample period (else the noise file's own N).
  StandSpreadComparison c;
  c.rows_average = noise.average;
  if (stand.row_step_s && *stand.row_step_s > 0)
    c.rows_average = std::max<std::size_t>(1, std::lround(*stand.row_step_s / noise.period_s));
  const auto entry = std::find_if(noise.accel.sweep.begin(), noise.accel.sweep.end(),
                                  [&](const SweepPoint& p) { return p.average == c.rows_average; });
  if (entry == noise.accel.sweep.end())
    throw DataError(noise_file, 0, fmt::format("the noise sweep has no entry for N = {}", c.rows_average));
  c.sigma = {entry->sigma[0], entry->sigma[1], entry->sigma[2]};
  ModelOptions raw = model;
  raw.sigma = c.sigma;
  for (std::size_t i = 0; i < stand.positions.size(); ++i) {
    const StandSpread& s = stand.positions[i];
    c.inc_deg.push_back(s.inc_deg);
    c.measured_deg.push_back(s.sigma_tf_deg);
    c.model_deg.push_back(
        rad_to_deg(monte_carlo_point(raw, deg_to_rad(s.inc_deg), deg_to_rad(s.tf_deg), i).sigma_tf_rad));
    c.mean_ratio += c.measured_deg.back() / c.model_deg.back();
  }
  c.mean_ratio /= static_cast<double>(std::max<std::size_t>(1, stand.positions.size()));
  return c;
}

Figure stand_spread_figure(const StandSpreadComparison& c) {
  Panel p = panel("", axis("inclination of the stand position (deg)", true), axis("sigma_tf of the rows (deg)", true),
                  {Series{"measured (stand positions)", c.inc_deg, c.measured_deg, Style::points},
                   Series{"model at the same inclination and toolface", c.inc_deg, c.model_deg, Style::points}});
  return figure(
      "fig3", "Model against measured toolface spread (paper Fig. 3)",
      fmt::format("Spread of the toolface of the rows (frames of N = {} samples) at each of the {} stand positions "
                  "against the Monte Carlo model with the sigmas the noise record gives for N = {} ({:.3g}, {:.3g}, "
                  "{:.3g}); mean measured/model = {:.3f}. Within a position the slow (Gauss-Markov) part of the noise "
                  "hardly changes, so the measured spread runs a little under the model.",
                  c.rows_average, c.inc_deg.size(), c.rows_average, c.sigma.x, c.sigma.y, c.sigma.z, c.mean_ratio),
      {p});
}

report::Table noise_table(const TriadNoise& accelerometer) {
  report::Table t;
  t.id = "tab-noise";
  t.title = "Noise figures of the accelerometer (normalised units)";
  t.header = {"axis", "mean", "sigma", "sigma 95% CI", "A*^2", "normal at 5%", "Allan floor"};
  for (const AxisNoise& a : accelerometer.axes) {
    const AllanFloor& fl = a.floor;
    t.rows.push_back(
        {a.name, num(a.mean, 8), num(a.sigma), num(a.sigma_lo95) + " - " + num(a.sigma_hi95), num(a.ad.a2_star, 3),
         a.ad.normal_at_5pct ? "yes" : "no",
         fl.low_frequency && fl.departs_at_s
             ? fmt::format("departs from white noise at {:.3g} s, min {:.3g}", *fl.departs_at_s, fl.min_adev)
             : "white throughout"});
  }
  t.note = "Allan deviation of the raw normalised samples; the floor is where averaging stops helping.";
  return t;
}

// ---------------------------------------------------------------- table section

Figure pmax_figure(const CalibrationTable& table, const NoiseCurves& curves) {
  const PmaxCurve pmax(table);
  std::vector<double> rx, ry, cx, cy, sx, sy;
  for (const auto& row : table.rows)
    if (row.p_max_deg > 0) {
      rx.push_back(row.inc_deg);
      ry.push_back(row.p_max_deg);
    }
  const double lo = std::max(0.02, curves.inc_deg.front());
  for (double g : log_grid(lo, table.reference_inc_deg * 0.98, 60)) {
    const double p = pmax(g);
    if (p > 0) {
      cx.push_back(g);
      cy.push_back(p);
    }
    sx.push_back(g);
    sy.push_back(4.0 * curves.sigma_tf_at(g));
  }
  Panel p = panel("", axis("inclination (deg)", true), axis("toolface error (deg)", true),
                  {Series{"P_max of the table rows", rx, ry, Style::points},
                   Series{"P_max interpolated / extrapolated", cx, cy, Style::lines},
                   Series{"4 sigma_tf (model)", sx, sy, Style::lines}});
  if (const auto& lim = table.limits) {
    p.x_marks.push_back({lim->inc_lim_deg, "theta_lim"});
    if (lim->inc_min_deg && *lim->inc_min_deg >= lo) p.x_marks.push_back({*lim->inc_min_deg, "theta_min"});
  }
  return figure("fig4", "Largest table error against four noise sigmas (paper Fig. 4)",
                "The correction is meaningful where P_max >= 4 sigma_tf (eq. 8); theta_min "
                "solves equality (eq. 9); theta_lim is the dead zone (eq. 7).",
                {p});
}

report::SurfaceFigure error_surface_figure(const CalibrationTable& table, const Corrector& corrector,
                                           InterpolationMethod method) {
  report::SurfaceFigure s;
  s.id = "fig5";
  s.title = "Toolface error surface dphi(inc, tf) (paper Fig. 5)";
  s.caption = fmt::format("The {} interpolant of the table, exact at the nodes (dots).", method_name(method));
  s.x_axis = axis("inclination (deg)", true);
  s.y_axis = axis("toolface (deg)");
  s.y_axis.tick_step = 60;
  s.z_label = "dphi (deg)";
  double lo_all = 1e9, hi_all = 0;
  for (const auto& row : table.rows)
    for (const auto& n : row.nodes) {
      lo_all = std::min(lo_all, n.inc_deg);
      hi_all = std::max(hi_all, n.inc_deg);
      s.node_x.push_back(n.inc_deg);
      s.node_y.push_back(n.tf_deg);
    }
  s.x = log_grid(lo_all, hi_all, 60);
  for (int k = 0; k <= 36; ++k) s.y.push_back(10.0 * k);
  for (double tf : s.y) {
    std::vector<double> zr;
    for (double inc : s.x) zr.push_back(corrector.dphi_deg(deg_to_rad(inc), deg_to_rad(tf)).value);
    s.z.push_back(zr);
  }
  return s;
}

report::Table limits_table(const std::optional<MethodLimits>& lim) {
  report::Table t;
  t.id = "tab-limits";
  t.title = "Limits of the method";
  t.header = {"quantity", "value", "how"};
  if (lim) {
    t.rows.push_back(
        {"permitted inclination error", fmt::format("{} deg", lim->inc_accuracy_deg), "the tool's spec sheet"});
    t.rows.push_back({"sigma_inc", fmt::format("{:.4e} deg", lim->sigma_inc_deg), "noise model, first order"});
    t.rows.push_back({"theta_lim", fmt::format("{:.4f} deg", lim->inc_lim_deg), "eq. (7)"});
    t.rows.push_back(
        {"theta_min", lim->inc_min_deg ? fmt::format("{:.4f} deg", *lim->inc_min_deg) : "none", lim->inc_min_note});
    t.rows.push_back(
        {"eq. (8) fails again above",
         lim->inc_upper_deg ? fmt::format("{:.3f} deg", *lim->inc_upper_deg) : "- (holds up to the reference row)",
         "P_max < 4 sigma_tf of one frame: the table's largest error is within the frame noise there; "
         "the check positions show what the correction still gains"});
  } else {
    t.rows.push_back({"limits", "not known", "run plumb limits -o to store them in the table"});
  }
  return t;
}

report::Table table_table(const CalibrationTable& table) {
  report::Table t;
  t.id = "tab-table";
  t.title = "The table: dphi per roll position (deg)";
  t.header = {"tilt", "inc (deg)", "P_max (deg)"};
  for (const auto& n : table.rows.front().nodes) t.header.push_back(fmt::format("roll {}", n.roll));
  for (const auto& row : table.rows) {
    std::vector<std::string> cells{std::to_string(row.tilt), fmt::format("{:.4f}", row.inc_deg),
                                   fmt::format("{:.4f}", row.p_max_deg)};
    for (const auto& n : row.nodes) cells.push_back(fmt::format("{:.4f}", n.dphi_deg));
    t.rows.push_back(cells);
  }
  return t;
}

report::Table cross_validation_table(const MethodComparison& cmp, const std::string& default_method) {
  report::Table t;
  t.id = "tab-cv";
  t.title = "Leave-out cross-validation of every method (deg)";
  t.header = {"method", "each roll left out: rms", "max", "each row left out: rms", "max", "score", "default"};
  const auto row = [&](const std::string& name, const CrossValidation& cv, bool is_default) {
    t.rows.push_back({name, num(cv.roll_out.rms_deg), num(cv.roll_out.max_abs_deg), num(cv.row_out.rms_deg),
                      num(cv.row_out.max_abs_deg), num(cv.score_deg()), is_default ? "yes" : ""});
  };
  for (const auto& [m, cv] : cmp.methods) row(method_name(m), cv, default_method == method_name(m));
  if (cmp.model_only) row("model alone", *cmp.model_only, false);
  t.note =
      "Roll out: every roll position left out in turn and predicted from the others (twice the spacing); row "
      "out: every interior row. The model and the model alone are refitted to the kept nodes. Score: rms of the "
      "prediction error times sin(theta) over both schemes, which ranks the methods (a node's noise goes as "
      "1/sin(theta)).";
  if (!cmp.model_only && !cmp.model_note.empty()) t.note += " The model alone: " + cmp.model_note + ".";
  return t;
}

// ---------------------------------------------------------------- model section

namespace {

/// e_model of the reading at computed (inc, tf), deg; empty where the model has no toolface.
std::optional<double> model_error_deg(const ResidualModel& model, double inc_deg, double tf_deg) {
  const auto e = model.toolface_error_rad(node_reading(deg_to_rad(inc_deg), deg_to_rad(tf_deg)));
  return e ? std::optional<double>(rad_to_deg(*e)) : std::nullopt;
}

/// The model's dphi at computed toolface tf_deg of a row at inc_deg:
/// e_model(ref) - e_model(row), the reference reading at the same true
/// toolface psi = phi_model(row reading), i.e. its computed toolface solves
/// phi_ref = psi + e_model(ref reading at phi_ref) (a fixed point: e_model
/// varies slowly with toolface at the reference inclination).
std::optional<double> model_dphi_deg(const ResidualModel& model, double inc_deg, double ref_inc_deg, double tf_deg) {
  const auto psi = model.true_toolface_rad(node_reading(deg_to_rad(inc_deg), deg_to_rad(tf_deg)));
  if (!psi) return std::nullopt;
  double phi_ref = *psi;
  for (int k = 0; k < 30; ++k) {
    const auto e = model.toolface_error_rad(node_reading(deg_to_rad(ref_inc_deg), phi_ref));
    if (!e) return std::nullopt;
    const double next = *psi + *e;
    const bool done = std::abs(next - phi_ref) < 1e-12;
    phi_ref = next;
    if (done) break;
  }
  return rad_to_deg(wrap_pi(phi_ref - deg_to_rad(tf_deg)));
}

}  // namespace

ReferenceError reference_row_error(const CalibrationTable& table, const ResidualModel& model) {
  ReferenceError r;
  std::size_t n = 0;
  for (int k = 0; k < 360; ++k)
    if (const auto e = model_error_deg(model, table.reference_inc_deg, k)) {
      r.mean_deg += std::abs(*e);
      r.max_deg = std::max(r.max_deg, std::abs(*e));
      ++n;
    }
  if (n > 0) r.mean_deg /= static_cast<double>(n);
  return r;
}

Figure model_rows_figure(const CalibrationTable& table, const ResidualModel& model) {
  std::vector<Panel> panels;
  const double ref_inc = table.reference_inc_deg;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const TableRow& row = table.rows[i];
    const bool reference = i + 1 == table.rows.size();
    Series nodes{"table dphi (nodes)", {}, {}, Style::points};
    for (const auto& n : row.nodes) {
      nodes.x.push_back(wrap_360(n.tf_deg));
      nodes.y.push_back(n.dphi_deg);
    }
    Series curve{"model", {}, {}, Style::lines};
    for (int k = 0; k <= 360; k += 2) {
      const auto v =
          reference ? model_error_deg(model, row.inc_deg, k) : model_dphi_deg(model, row.inc_deg, ref_inc, k);
      if (!v) continue;
      curve.x.push_back(k);
      curve.y.push_back(*v);
    }
    Axis xa = axis("toolface (deg)");
    xa.min = 0;
    xa.max = 360;
    xa.tick_step = 90;
    std::vector<Series> series{nodes};
    if (!curve.x.empty()) series.push_back(curve);
    const std::string title =
        i < model.rows.size()
            ? fmt::format("tilt {}, {:.3g} deg{}: residual rms {:.3g} deg", row.tilt, row.inc_deg,
                          reference ? " (reference)" : "", model.rows[i].residual_rms_deg)
            : fmt::format("tilt {}, {:.3g} deg{}", row.tilt, row.inc_deg, reference ? " (reference)" : "");
    Panel p = panel(title, xa, axis("dphi (deg)"), series);
    if (!panels.empty()) p.legend = report::Legend::none;
    panels.push_back(p);
  }
  return figure(
      "fig-model", "The fitted residual-error model against the table, row by row",
      fmt::format("Each panel is one table row: the nodes' dphi (eq. 5, toolface read at the reference "
                  "{:.2f} deg minus the row's) against their toolface, and the model's prediction "
                  "e_model(ref) - e_model(row) over toolface at the row's inclination (curve). The last panel is "
                  "the reference row, whose dphi is 0 by construction: its curve is the reference row's own "
                  "error that eq. (5) copies into every row and the model's correction removes.",
                  ref_inc),
      panels, 2);
}

report::Table model_rows_table(const CalibrationTable& table, const ResidualModel& model) {
  report::Table t;
  t.id = "tab-model-rows";
  t.title = "The model row by row (deg)";
  t.header = {"tilt",
              "inc (deg)",
              "dphi rms",
              "residual rms after the model",
              "roll left out rms",
              "row left out rms",
              "residual added",
              "fit rms",
              "sigma"};
  for (std::size_t i = 0; i < table.rows.size() && i < model.rows.size(); ++i) {
    const TableRow& row = table.rows[i];
    const ResidualModelRow& m = model.rows[i];
    double ss = 0;
    for (const auto& n : row.nodes) ss += n.dphi_deg * n.dphi_deg;
    const double dphi_rms = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(1, row.nodes.size())));
    t.rows.push_back({std::to_string(row.tilt), fmt::format("{:.4f}", row.inc_deg), num(dphi_rms),
                      num(m.residual_rms_deg), num(m.roll_out_rms_deg), num(m.row_out_rms_deg),
                      m.gate > 0 ? fmt::format("{:g} (added)", m.gate) : "0", num(m.fit_rms_deg), num(m.sigma_deg)});
  }
  t.note =
      "dphi rms: the table's own; residual: dphi minus the model's prediction, what the model misses; roll / "
      "row left out: the residual minus its prediction with the roll or the row left out; residual added: whether "
      "`correct "
      "--method model` adds the interpolated residual in the row (only where it has structure); fit rms: of the "
      "fit's toolface residuals; sigma: the toolface sd the fit's weights assume (both over all of the row's nodes, "
      "the reference row's included).";
  return t;
}

report::Table model_parameters_table(const CalibrationTable& table, const ResidualModel& model) {
  report::Table t;
  t.id = "tab-model-params";
  t.title = "The model's parameters with standard uncertainties";
  t.header = {"parameter", "value", "sd", fmt::format("toolface error at {:.3g} deg (deg)", table.reference_inc_deg),
              "its sd (deg)"};
  const double inc = deg_to_rad(table.reference_inc_deg);
  // The first-harmonic amplitude each term makes at the reference inclination:
  // an offset d of (x, y) turns the toolface by d / sin(theta) (eq. 1), and
  // delta(z) = d0 + mu (z - 1) gives mu the offset mu (cos(theta) - 1).
  const double per_d0 = rad_to_deg(1.0 / std::sin(inc)), per_mu = rad_to_deg((std::cos(inc) - 1.0) / std::sin(inc));
  const auto b = model.bias();
  const auto b_sd = model.bias_sd();
  const char* axes[] = {"x", "y"};
  for (int k = 0; k < 2; ++k)
    t.rows.push_back({fmt::format("d0_{}", axes[k]), fmt::format("{:.4e}", model.d0[k]),
                      fmt::format("{:.2e}", model.sd(k)), fmt::format("{:.4f}", model.d0[k] * per_d0),
                      fmt::format("{:.4f}", model.sd(k) * per_d0)});
  for (int k = 0; k < 2; ++k)
    t.rows.push_back(
        model.tilt_fitted
            ? std::vector<std::string>{fmt::format("mu_{} (rad)", axes[k]), fmt::format("{:.4e}", model.mu[k]),
                                       fmt::format("{:.2e}", model.sd(2 + k)),
                                       fmt::format("{:.4f}", model.mu[k] * per_mu),
                                       fmt::format("{:.4f}", std::abs(model.sd(2 + k) * per_mu))}
            : std::vector<std::string>{fmt::format("mu_{} (rad)", axes[k]), "0 (not kept)", "-", "0", "-"});
  for (int k = 0; k < 2; ++k)
    t.rows.push_back({fmt::format("b_{} = d0_{} - mu_{}", axes[k], axes[k], axes[k]), fmt::format("{:.4e}", b[k]),
                      fmt::format("{:.2e}", b_sd[k]), fmt::format("{:.4f}", b[k] * per_d0),
                      fmt::format("{:.4f}", b_sd[k] * per_d0)});
  t.note = fmt::format(
      "Normalized units (fractions of |g|) for d0 and b; mu in rad. d0 = delta(1), the transverse offset at "
      "vertical; mu the axial tilt of the x, y axes; b the transverse bias. The toolface column is the "
      "amplitude of the first harmonic in toolface the term makes at the reference inclination: d / sin(theta) for "
      "d0 and b, mu (cos(theta) - 1) / sin(theta) = -mu tan(theta/2) for mu in delta(z) = d0 + mu (z - 1). "
      "Uncertainties from the fit's covariance (scaled by its residual variance, sigma scale {:.3g}).",
      model.sigma_scale);
  return t;
}

report::Table model_fit_table(const CalibrationTable& table, const ResidualModel& model) {
  report::Table t;
  t.id = "tab-model-fit";
  t.title = "The model's fit";
  t.header = {"quantity", "value"};
  const ReferenceError ref = reference_row_error(table, model);
  t.rows.push_back({"correlation d0_x / mu_x, d0_y / mu_y",
                    model.tilt_fitted ? fmt::format("{:.3f}, {:.3f}", model.correlation(0, 2), model.correlation(1, 3))
                                      : std::string("- (mu not kept)")});
  t.rows.push_back({"condition number (d0, mu, psi) / (b, mu, psi)",
                    fmt::format("{:.3g} / {:.3g}", model.condition, model.condition_b_mu)});
  t.rows.push_back({"nodes fitted, degrees of freedom", fmt::format("{}, {}", model.nodes, model.dof)});
  t.rows.push_back({"weighting", model.weighting});
  t.rows.push_back({"Gauss-Newton steps, sigma scale", fmt::format("{}, {:.3g}", model.iterations, model.sigma_scale)});
  t.rows.push_back(
      {"tilt mu",
       model.tilt_fitted
           ? fmt::format("kept (test statistic {:.3g}; mu = 0 rejected at 5 %, or the fit was told to keep it)",
                         model.tilt_wald)
           : (model.tilt_wald > 0
                  ? fmt::format("not kept: its test does not reject mu = 0 at 5 % (statistic {:.3g}; fitted mu "
                                "= {:.3e} +- {:.2e}, {:.3e} +- {:.2e} rad)",
                                model.tilt_wald, model.mu_full[0], model.mu_full_sd[0], model.mu_full[1],
                                model.mu_full_sd[1])
                  : std::string("not fitted (mu = 0)"))});
  t.rows.push_back({fmt::format("the reference row's own error at {:.3g} deg, mean / max |e_model| over toolface",
                                table.reference_inc_deg),
                    fmt::format("{:.4f} / {:.4f} deg", ref.mean_deg, ref.max_deg)});
  t.note =
      "Eq. (5) takes the toolface read at the reference inclination as true; the model estimates that row's own "
      "error from the 1/sin(theta) shape across the rows, and `correct --method model` removes it. Harmonics "
      "that do not vary with inclination (scale, non-orthogonality) cancel in dphi and are not in the model "
      "(docs/model.md).";
  return t;
}

// ---------------------------------------------------------------- validation section

Figure toolface_gain_figure(const Evaluation& ev) {
  std::vector<Panel> panels;
  for (const auto& b : ev.bands) {
    struct Point {
      double tf, raw, corr;
      std::optional<double> clean;
    };
    std::vector<Point> pts;
    for (const auto& p : ev.positions)
      if (std::abs(std::log(p.inc_deg / b.inc_mean_deg)) < 0.2)
        pts.push_back({p.set_tf_deg, std::abs(p.dtf_raw_deg), std::abs(p.first().dtf_corr_deg),
                       p.dtf_clean_deg ? std::optional<double>(std::abs(*p.dtf_clean_deg)) : std::nullopt});
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& c) { return a.tf < c.tf; });
    Series raw{"raw", {}, {}, Style::points}, cor{"corrected", {}, {}, Style::points},
        lim{"noise limit (clean readings)", {}, {}, Style::points};
    for (const auto& q : pts) {
      raw.x.push_back(q.tf);
      raw.y.push_back(q.raw);
      cor.x.push_back(q.tf);
      cor.y.push_back(q.corr);
      if (q.clean) {
        lim.x.push_back(q.tf);
        lim.y.push_back(*q.clean);
      }
    }
    Axis xa = axis("set toolface (deg)");
    xa.min = 0;
    xa.max = 360;
    xa.tick_step = 90;
    std::vector<Series> series{raw, cor};
    if (!lim.x.empty()) series.push_back(lim);
    const MethodBand& m0 = b.first();
    const std::string title = m0.tf_to_limit ? fmt::format("<inc> = {:.2f} deg: {:.2f}x, {:.2f}x the noise limit",
                                                           b.inc_mean_deg, m0.tf_ratio, *m0.tf_to_limit)
                                             : fmt::format("<inc> = {:.2f} deg: {:.2f}x", b.inc_mean_deg, m0.tf_ratio);
    Panel p = panel(title, xa, axis("|dphi| (deg)"), series);
    if (b.tf_limit_model_mean) p.y_marks.push_back({*b.tf_limit_model_mean, "noise limit, model mean"});
    if (!panels.empty()) p.legend = report::Legend::none;
    panels.push_back(p);
  }
  return figure("fig6", "Toolface error raw and corrected per band (paper Fig. 6)",
                (ev.methods.empty() ? std::string() : "Corrected by " + ev.methods.front() + ". ") +
                    "Absolute toolface error against the set toolface, before and after the correction, beside the "
                    "noise limit - the error a perfect correction would leave: per position from the clean "
                    "(noise-free) readings when the check file has them, and the noise model's expected mean "
                    "(horizontal line). The panel title gives the mean gain and the corrected mean over the limit.",
                panels, 2);
}

Figure azimuth_gain_figure(const Evaluation& ev) {
  std::map<long, std::vector<const CheckResult*>> by_azi;
  for (const auto& p : ev.positions) by_azi[std::lround(wrap_360(p.set_azi_deg) / 45.0)].push_back(&p);
  std::vector<Panel> panels;
  for (const auto& [key, list] : by_azi) {
    // nearest band -> sum inc, raw, corr, n, clean, n clean, model, n model
    std::map<std::size_t, std::array<double, 8>> band;
    for (const auto* p : list) {
      std::size_t k = 0;
      for (std::size_t j = 1; j < ev.bands.size(); ++j)
        if (std::abs(std::log(p->inc_deg / ev.bands[j].inc_mean_deg)) <
            std::abs(std::log(p->inc_deg / ev.bands[k].inc_mean_deg)))
          k = j;
      if (!ev.bands.empty()) k = ev.bands.size() - 1 - k;  // bands descend; the panel's x ascends
      auto& a = band[k];
      a[0] += p->inc_deg;
      a[1] += std::abs(p->dazi_raw_deg);
      a[2] += std::abs(p->first().dazi_corr_deg);
      a[3] += 1;
      if (p->dazi_clean_deg) {
        a[4] += std::abs(*p->dazi_clean_deg);
        a[5] += 1;
      }
      if (p->azi_limit_model_deg) {
        a[6] += *p->azi_limit_model_deg;
        a[7] += 1;
      }
    }
    Series raw{"raw", {}, {}, Style::linespoints}, cor{"corrected", {}, {}, Style::linespoints},
        clean{"noise limit (clean readings)", {}, {}, Style::linespoints},
        model{"noise limit (model)", {}, {}, Style::lines};
    for (const auto& [k, a] : band) {
      const double x = a[0] / a[3];
      raw.x.push_back(x);
      raw.y.push_back(a[1] / a[3]);
      cor.x.push_back(x);
      cor.y.push_back(a[2] / a[3]);
      if (a[5] > 0 && a[4] > 0) {
        clean.x.push_back(x);
        clean.y.push_back(a[4] / a[5]);
      }
      if (a[7] > 0 && a[6] > 0) {
        model.x.push_back(x);
        model.y.push_back(a[6] / a[7]);
      }
    }
    std::vector<Series> series{raw, cor};
    if (!clean.x.empty()) series.push_back(clean);
    if (!model.x.empty()) series.push_back(model);
    Panel p = panel(fmt::format("azimuth {} deg", key * 45), axis("inclination (deg)", true),
                    axis("mean |dalpha| (deg)", true), series);
    if (!panels.empty()) p.legend = report::Legend::none;
    panels.push_back(p);
  }
  return figure("fig7", "Azimuth error raw and corrected per band and azimuth (paper Fig. 7)",
                "Mean absolute azimuth error of the check positions of each band at each set azimuth, azimuth "
                "recomputed from the corrected gravity vector (corrected toolface and inclination), beside the "
                "noise limit (clean readings; noise model). The stand's correction does not reach the "
                "magnetometer: its own systematic errors stay in the corrected azimuth.",
                panels, 2);
}

report::Table band_table(const Evaluation& ev, InterpolationMethod method, const EvaluatedAngle& angle) {
  report::Table t;
  t.id = fmt::format("tab-eval-{}", angle.prefix);
  t.title = fmt::format("Errors of the {} per band ({}) and the noise limit, deg", angle.name, method_name(method));
  const std::string p = angle.prefix;
  t.header = {"band",
              "n",
              "<inc>",
              p + " raw mean",
              p + " raw max",
              p + " corr mean",
              p + " corr max",
              p + " gain",
              p + " limit clean",
              p + " limit model",
              p + " corr/limit"};
  const auto opt = [](const std::optional<double>& v) { return v ? num(*v) : std::string("-"); };
  const auto times = [](const std::optional<double>& v) { return v ? fmt::format("{:.2f}", *v) : std::string("-"); };
  const auto mean = [](const std::optional<ErrorStats>& s) { return s ? num(s->mean) : std::string("-"); };
  for (const auto& b : ev.bands) {
    const MethodBand& m0 = b.first();
    const ErrorStats& corrected = m0.*angle.corrected;
    t.rows.push_back({b.band, std::to_string(b.n), fmt::format("{:.3f}", b.inc_mean_deg), num(b.*angle.raw_mean),
                      num(b.*angle.raw_max), num(corrected.mean), num(corrected.max),
                      fmt::format("{:.2f}", m0.*angle.ratio), mean(b.*angle.limit_clean),
                      opt(b.*angle.limit_model_mean), times(m0.*angle.to_limit)});
  }
  t.note = fmt::format(
      "Mean and largest |{}| against the set {}. Noise limit: the mean |error| a perfect correction would leave "
      "(the check readings' own noise): 'clean' from the check file's noise-free readings (simulated files), "
      "'model' from the noise model at each position's inclination and toolface. gain: raw mean over corrected "
      "mean (> 1: the correction helps). corr/limit: corrected mean over the {} limit (1 = perfect).{}",
      angle.error, angle.name, ev.has_clean ? "clean" : "model",
      ev.noise_model_note.empty() ? "" : " Model noise: " + ev.noise_model_note + ".");
  return t;
}

report::Table methods_table(const Evaluation& ev, const std::string& default_method, const EvaluatedAngle& angle) {
  report::Table t;
  t.id = fmt::format("tab-methods-{}", angle.prefix);
  t.title = fmt::format("Every method against the noise limit: corrected mean |{}| per band, deg", angle.error);
  t.header = {"band", "<inc>", "raw mean", "noise limit"};
  for (const auto& m : ev.methods) {
    const std::string name = m == default_method ? m + " (default)" : m;
    t.header.push_back(name);
    t.header.push_back(name + " / limit");
  }
  t.header.push_back("best");
  for (const auto& b : ev.bands) {
    const std::optional<double>& limit = b.*angle.limit_mean;
    std::vector<std::string> cells{b.band, fmt::format("{:.3f}", b.inc_mean_deg), num(b.*angle.raw_mean),
                                   limit ? num(*limit) : std::string("-")};
    const MethodBand* best = nullptr;
    for (const auto& name : ev.methods) {
      const auto it =
          std::find_if(b.methods.begin(), b.methods.end(), [&](const MethodBand& m) { return m.method == name; });
      if (it == b.methods.end()) {
        cells.insert(cells.end(), {"-", "-"});
        continue;
      }
      const std::optional<double>& to_limit = (*it).*angle.to_limit;
      cells.push_back(num(((*it).*angle.corrected).mean));
      cells.push_back(to_limit ? fmt::format("{:.2f}", *to_limit) : std::string("-"));
      if (!best || ((*it).*angle.corrected).mean < ((*best).*angle.corrected).mean) best = &*it;
    }
    cells.push_back(best ? best->method : std::string("-"));
    t.rows.push_back(cells);
  }
  t.note = fmt::format(
      "The {} of the same check positions corrected by each method (Figs. 6-7 and the band tables show the {}). "
      "Noise limit: the mean |error| a perfect correction would leave, {}; / limit: 1 = perfect. The default is "
      "the method the table records (calibrate's cross-validation) unless the report was told another.",
      angle.name, ev.methods.empty() ? std::string("first") : ev.methods.front(),
      ev.has_clean ? "from the check file's clean readings" : "from the noise model");
  return t;
}

Figure methods_figure(const Evaluation& ev, const std::string& default_method) {
  std::vector<Panel> panels;
  for (const EvaluatedAngle& angle : evaluated_angles) {
    std::vector<Series> series;
    Series raw{"raw", {}, {}, Style::linespoints}, lim{"noise limit", {}, {}, Style::linespoints};
    // Bands descend in inclination: draw them ascending.
    for (auto b = ev.bands.rbegin(); b != ev.bands.rend(); ++b) {
      if (!(b->inc_mean_deg > 0)) continue;
      if ((*b).*angle.raw_mean > 0) {
        raw.x.push_back(b->inc_mean_deg);
        raw.y.push_back((*b).*angle.raw_mean);
      }
      const std::optional<double>& limit = (*b).*angle.limit_mean;
      if (limit && *limit > 0) {
        lim.x.push_back(b->inc_mean_deg);
        lim.y.push_back(*limit);
      }
    }
    // The methods first, so that they keep their colours in the ratio panel.
    for (const auto& name : ev.methods) {
      Series s{name == default_method ? name + " (default)" : name, {}, {}, Style::linespoints};
      for (auto b = ev.bands.rbegin(); b != ev.bands.rend(); ++b)
        for (const auto& m : b->methods)
          if (m.method == name && b->inc_mean_deg > 0 && (m.*angle.corrected).mean > 0) {
            s.x.push_back(b->inc_mean_deg);
            s.y.push_back((m.*angle.corrected).mean);
          }
      if (!s.x.empty()) series.push_back(s);
    }
    if (!raw.x.empty()) series.push_back(raw);
    if (!lim.x.empty()) series.push_back(lim);
    if (series.empty()) series.push_back(Series{"no band", {1.0}, {1.0}, Style::points});
    const std::string error = fmt::format("mean |{}| (deg)", angle.error);
    Panel p = panel(fmt::format("{}: mean |{}|", angle.name, angle.error), axis("inclination (deg)", true),
                    axis(error, true), series);
    p.legend = panels.empty() ? report::Legend::below : report::Legend::none;
    panels.push_back(p);
    // Corrected / limit, where the limit is known: 1 is a perfect correction.
    std::vector<Series> ratios;
    for (const auto& name : ev.methods) {
      Series s{name == default_method ? name + " (default)" : name, {}, {}, Style::linespoints};
      for (auto b = ev.bands.rbegin(); b != ev.bands.rend(); ++b)
        for (const auto& m : b->methods)
          if (m.method == name && b->inc_mean_deg > 0 && m.*angle.to_limit) {
            s.x.push_back(b->inc_mean_deg);
            s.y.push_back(*(m.*angle.to_limit));
          }
      if (!s.x.empty()) ratios.push_back(s);
    }
    if (!ratios.empty()) {
      Panel q = panel(fmt::format("{}: corrected / noise limit", angle.name), axis("inclination (deg)", true),
                      axis("corrected / limit"), ratios);
      q.y_marks.push_back({1.0, "the noise limit"});
      q.legend = report::Legend::none;
      panels.push_back(q);
    }
  }
  return figure("fig-methods", "Every method against the noise limit per band: inclination, toolface, azimuth",
                "For each angle, left: the mean absolute error of each band's check positions, raw, corrected by "
                "each method, and the noise limit (the error a perfect correction would leave); right: each "
                "method's corrected mean over the limit (1: nothing of the tool's systematic error is left).",
                panels, panels.size() > 3 ? 2 : static_cast<int>(panels.size()));
}

// ---------------------------------------------------------------- the report

namespace {

// The steps of build_calibration_report: the evaluation it shows, the
// model curves, the facts and the four sections.

/// The evaluation shown and the methods that could not be built for it.
struct ShownEvaluation {
  Evaluation evaluation;
  std::string not_built;  ///< " Method M could not be built: why." per method left out
};

/// The report's method first, then every other method that can be built (a
/// table the model cannot be fitted to has no model method), evaluated here.
ShownEvaluation evaluate_here(const CalibrationReportData& data, const CalibrationReportOptions& options,
                              InterpolationMethod method) {
  std::vector<InterpolationMethod> compared{method};
  for (const MethodInfo& info : methods)
    if (info.method != method) compared.push_back(info.method);
  MethodEvaluationOptions eval_options;
  eval_options.below = options.below;
  eval_options.table_file = data.table_file;
  eval_options.check_file = data.check_file;
  eval_options.noise = CheckNoiseModel{};
  eval_options.noise->record = data.noise;
  eval_options.noise->seed = options.seed;
  eval_options.skip_unbuildable = true;
  MethodEvaluation evaluated = evaluate_methods(data.table, compared, data.checks, eval_options);
  ShownEvaluation out{std::move(evaluated.evaluation), {}};
  for (const UnbuiltMethod& u : evaluated.not_built)
    out.not_built += fmt::format(" Method {} could not be built: {}.", u.method, u.why);
  return out;
}

/// The evaluation read from evaluate's files with the report's method moved
/// first (the others keep their order); its positions must be that method's:
/// their mean |corrected toolface error| that of its bands.
Evaluation read_evaluation_first(const CalibrationReportData& data, InterpolationMethod method) {
  Evaluation ev = *data.evaluation;
  const std::string name = method_name(method);
  const auto it = std::find(ev.methods.begin(), ev.methods.end(), name);
  if (it == ev.methods.end()) {
    std::string has;
    for (const auto& m : ev.methods) has += (has.empty() ? "" : ", ") + m;
    throw DataError(data.evaluation_file, 0,
                    fmt::format("the evaluation has no method '{}', the report's (it has {})", name, has));
  }
  const auto k = it - ev.methods.begin();
  std::rotate(ev.methods.begin(), it, it + 1);
  for (BandStats& b : ev.bands) {
    if (b.methods.size() != ev.methods.size())
      throw DataError(
          data.evaluation_file, 0,
          fmt::format("band '{}' has {} methods, the evaluation {}", b.band, b.methods.size(), ev.methods.size()));
    std::rotate(b.methods.begin(), b.methods.begin() + k, b.methods.begin() + k + 1);
  }
  // The positions' mean |corrected error| of each angle must be that of the method's bands.
  const double n = static_cast<double>(std::max<std::size_t>(1, ev.positions.size()));
  for (const EvaluatedAngle& a : evaluated_angles) {
    double of_positions = 0, of_bands = 0;
    for (const CheckResult& p : ev.positions) of_positions += std::abs(p.first().*a.d_corr_deg);
    for (const BandStats& b : ev.bands) of_bands += static_cast<double>(b.n) * (b.first().*a.corrected).mean;
    of_positions /= n;
    of_bands /= n;
    if (!(std::abs(of_positions - of_bands) <= 1e-9 * std::max(of_positions, of_bands) + 1e-12))
      throw DataError(data.positions_file, 0,
                      fmt::format("the positions' mean |corrected {} error| {:.6g} deg is not that of method '{}' "
                                  "in {} ({:.6g} deg): give the positions evaluate -o wrote by the report's method",
                                  a.name, of_positions, name, data.evaluation_file, of_bands));
  }
  return ev;
}

/// The model curves: from plumb model's output when given, else run here.
NoiseCurves model_curves(const CalibrationReportData& data, const ModelOptions& mo,
                         const CalibrationReportOptions& options) {
  if (data.model) return noise_curves(*data.model, mo, data.model_file, "plumb model output " + data.model_file);
  return noise_curves(
      run_model(mo, ModelMethod::monte_carlo, log_grid(0.05, 20.0, 36)), mo, "",
      fmt::format("Monte Carlo run here, {} draws per point, seed {}", options.mc_samples, options.seed));
}

/// Where the report's method comes from, for the text.
const char* method_source(const CalibrationTable& table, const CalibrationReportOptions& options, const char* asked) {
  return options.method
             ? asked
             : (table.default_method ? "the table's recorded default" : "spline: the table records no default");
}

void add_facts(report::Report& r, const CalibrationReportData& data, const CalibrationReportOptions& options,
               const NoiseCurves& curves, const std::string& method_text, const Evaluation& ev) {
  const CalibrationTable& table = data.table;
  const Vec3<double> sigma = accel_sigma(data.noise);
  const auto& lim = table.limits;
  r.facts.push_back({"dead zone theta_lim", lim ? fmt::format("{:.4f} deg", lim->inc_lim_deg) : "not known"});
  r.facts.push_back({"correction above the noise from theta_min",
                     lim && lim->inc_min_deg ? fmt::format("{:.4f} deg", *lim->inc_min_deg) : "none"});
  r.facts.push_back({"noise sigma x, y, z (N = " + std::to_string(data.noise.average) + ")",
                     fmt::format("{:.4g}, {:.4g}, {:.4g}", sigma.x, sigma.y, sigma.z)});
  r.facts.push_back({"model <sigma_inc>", fmt::format("{:.3e} deg", curves.mean_sigma_inc_deg)});
  r.facts.push_back({"correction method (figures)",
                     fmt::format("{}{}", method_text,
                                 options.method ? ""
                                                : (table.default_method ? " (the table's recorded default)"
                                                                        : " (spline: the table records no default)"))});
  for (const auto& b : ev.bands) {
    const MethodBand& m0 = b.first();
    const auto limit = [](const std::optional<double>& v) { return v ? fmt::format("{:.2f}x", *v) : std::string("-"); };
    r.facts.push_back(
        {fmt::format("gain at {:.2f} deg (inclination / toolface / azimuth)", b.inc_mean_deg),
         m0.tf_to_limit
             ? fmt::format("{:.2f}x / {:.2f}x / {:.2f}x; {} / {} / {} the noise limit", m0.inc_ratio, m0.tf_ratio,
                           m0.azi_ratio, limit(m0.inc_to_limit), limit(m0.tf_to_limit), limit(m0.azi_to_limit))
             : fmt::format("{:.2f}x / {:.2f}x / {:.2f}x", m0.inc_ratio, m0.tf_ratio, m0.azi_ratio)});
  }
}

report::Section noise_section(const CalibrationReportData& data, const NoiseCurves& curves, const ModelOptions& mo) {
  const NoiseReport& noise = data.noise;
  report::Section sec;
  sec.heading = "Noise of the sensors and its propagation";
  sec.blocks.push_back(report::Paragraph{
      fmt::format("Stationary record {} ({} samples, period {:.6g} s), frames of N = {} samples. Noise model: {}.",
                  noise.source, noise.samples, noise.period_s, noise.average, curves.source)});
  sec.blocks.push_back(toolface_noise_figure(curves));
  sec.blocks.push_back(inclination_noise_figure(curves));
  sec.blocks.push_back(stand_spread_figure(compare_stand_spreads(data.stand, noise, mo, data.noise_file)));
  sec.blocks.push_back(noise_table(noise.accel));
  return sec;
}

report::Section table_section(const CalibrationReportData& data, const CalibrationReportOptions& options,
                              InterpolationMethod method, const Corrector& corrector, const NoiseCurves& curves) {
  const CalibrationTable& table = data.table;
  report::Section sec;
  sec.heading = "Calibration table and limits of the method";
  sec.blocks.push_back(report::Paragraph{fmt::format(
      "Table from {} (sha256 {}), {} rows x {} roll positions, reference tilt {} at {:.4f} deg. Correction method "
      "of Figs. 5-7: {} ({}); below the lowest row: {}.",
      table.source_file, table.source_sha256, table.rows.size(), table.rows.front().nodes.size(), table.reference_tilt,
      table.reference_inc_deg, method_name(method), method_source(table, options, "as asked"),
      extrapolation_name(options.below))});
  if (!table.accepted_edit.empty()) sec.blocks.push_back(report::Paragraph{"Warning: " + table.accepted_edit + "."});
  sec.blocks.push_back(pmax_figure(table, curves));
  sec.blocks.push_back(error_surface_figure(table, corrector, method));
  sec.blocks.push_back(limits_table(table.limits));
  sec.blocks.push_back(table_table(table));
  return sec;
}

/// The stored model against the table, or the sentence that there is none.
void add_model_blocks(report::Section& sec, const CalibrationTable& table) {
  const auto& model = table.model;
  if (!model) {
    sec.blocks.push_back(report::Paragraph{
        "No model in this table: it was made before calibrate fitted the residual-error model, or the table "
        "cannot determine it (re-run plumb calibrate to fit it). The fitted model against the table, its parameters "
        "and their uncertainties are not shown."});
    return;
  }
  const ReferenceError ref = reference_row_error(table, *model);
  sec.blocks.push_back(report::Paragraph{fmt::format(
      "The physical model of the toolface error near vertical (docs/model.md): a transverse offset d0 and an "
      "axial tilt mu of the accelerometer's x, y axes, fitted to every node of the table by weighted least "
      "squares ({} weighting, {} nodes, {} degrees of freedom). By it the reference row's own error - which eq. "
      "(5) takes as 0 and copies into every corrected reading - is {:.4f} deg mean, {:.4f} deg at most over "
      "toolface.",
      model->weighting, model->nodes, model->dof, ref.mean_deg, ref.max_deg)});
  sec.blocks.push_back(model_rows_figure(table, *model));
  sec.blocks.push_back(model_rows_table(table, *model));
  sec.blocks.push_back(model_parameters_table(table, *model));
  sec.blocks.push_back(model_fit_table(table, *model));
}

/// Every method's cross-validation and the default method: recorded, and
/// what this cross-validation would choose.
void add_default_method_blocks(report::Section& sec, const CalibrationTable& table,
                               const CalibrationReportOptions& options) {
  const MethodComparison cmp = compare_methods(table, options.below);  // every method, and the default
  const std::string recorded = table.default_method ? table.default_method->method : std::string();
  sec.blocks.push_back(cross_validation_table(cmp, recorded.empty() ? cmp.default_method.method : recorded));
  if (table.default_method) {
    std::string text = fmt::format("Default method recorded by calibrate: {}. {}", table.default_method->method,
                                   table.default_method->reason);
    if (cmp.default_method.method != table.default_method->method)
      text += fmt::format("\n\nThis cross-validation (extrapolation {}) would choose {}: {}",
                          extrapolation_name(options.below), cmp.default_method.method, cmp.default_method.reason);
    sec.blocks.push_back(report::Paragraph{text});
  } else {
    sec.blocks.push_back(report::Paragraph{fmt::format(
        "This table records no default method (made before calibrate chose one; correct and evaluate then use the "
        "spline). This cross-validation would choose {}. {}",
        cmp.default_method.method, cmp.default_method.reason)});
  }
}

report::Section model_section(const CalibrationTable& table, const CalibrationReportOptions& options) {
  report::Section sec;
  sec.heading = "The residual-error model and the choice of method";
  add_model_blocks(sec, table);
  add_default_method_blocks(sec, table, options);
  return sec;
}

report::Section validation_section(const CalibrationReportData& data, InterpolationMethod method,
                                   const ShownEvaluation& shown) {
  const Evaluation& ev = shown.evaluation;
  report::Section sec;
  sec.heading = "Validation on check positions between the nodes";
  sec.blocks.push_back(report::Paragraph{fmt::format(
      "Check file {}: {} positions between the nodes in inclination and toolface, corrected by {} (Figs. 6-7, the "
      "band table) and by every other method (the last figure and table). Errors are against the set values. "
      "The noise limit is the error a perfect correction would leave - the check readings' own noise: {}.",
      data.check_file, ev.positions.size(), method_name(method),
      ev.has_clean ? "exactly, from the check file's clean (noise-free) readings, and as the noise model expects it"
                   : "as the noise model expects it (the check file has no clean readings)")});
  sec.blocks.push_back(toolface_gain_figure(ev));
  sec.blocks.push_back(azimuth_gain_figure(ev));
  for (const EvaluatedAngle& angle : evaluated_angles) sec.blocks.push_back(band_table(ev, method, angle));
  const std::string default_text = method_name(recorded_default_method(data.table));  // what correct uses unless told
  sec.blocks.push_back(methods_figure(ev, default_text));
  for (const EvaluatedAngle& angle : evaluated_angles) sec.blocks.push_back(methods_table(ev, default_text, angle));
  if (!shown.not_built.empty()) sec.blocks.push_back(report::Paragraph{shown.not_built.substr(1)});
  return sec;
}

}  // namespace

CalibrationReport build_calibration_report(const CalibrationReportData& data, const CalibrationReportOptions& options) {
  const CalibrationTable& table = data.table;
  const ModelOptions mo = report_model(data.noise, options);
  CalibrationReport out;
  const InterpolationMethod method = options.method ? *options.method : recorded_default_method(table);
  out.method = method;
  const Corrector corrector(table, CorrectorOptions{method, options.below, std::nullopt}, data.table_file);
  ShownEvaluation shown =
      data.evaluation ? ShownEvaluation{read_evaluation_first(data, method), {}} : evaluate_here(data, options, method);
  const NoiseCurves curves = model_curves(data, mo, options);

  report::Report& r = out.report;
  r.title = "plumb calibration report";
  r.subtitle = fmt::format("sensor '{}' - table {} - made by {}", table.sensor_id, data.table_file,
                           options.made_by.empty() ? fmt::format("plumb {}", version_string) : options.made_by);
  CertificateFacts cert;
  cert.table = &table;
  cert.table_file = data.table_file;
  cert.table_sha256 = sha256_hex(table_to_json(table));
  cert.lab = merged_lab_facts(table.lab, options.lab);
  cert.method = method_name(method);
  cert.check_file = data.check_file;
  cert.spec = check_spec(shown.evaluation, options.spec);
  r.certificate = certificate_section(cert);
  add_facts(r, data, options, curves, method_name(method), shown.evaluation);
  r.sections.push_back(noise_section(data, curves, mo));
  r.sections.push_back(table_section(data, options, method, corrector, curves));
  r.sections.push_back(model_section(table, options));
  r.sections.push_back(validation_section(data, method, shown));
  r.footer = fmt::format(
      "plumb {} - Grinev, Korolev, Sitnikov, \"Increasing the accuracy of inclinometric "
      "measurements in subvertical wells\"",
      version_string);
  out.evaluation = std::move(shown.evaluation);
  return out;
}

}  // namespace plumb
