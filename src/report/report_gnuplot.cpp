// report_gnuplot.cpp - the gnuplot scripts of the report's figures (see
// plumb/report/report.hpp): the data inline as datablocks ($name << EOD ... EOD),
// the house style (colours, dashes, point shapes), axes and their ticks, and
// the checks of a figure's data before anything is drawn. Ticks of log axes
// are placed here (1-2-5 steps over short spans, decades over long ones)
// because gnuplot's default puts only decades, which leaves an inclination
// axis from 0.25 to 16 deg with two labels. Running gnuplot and inlining its
// SVG: report_svg.cpp; the page: report_html.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/report/report.hpp>

#include "report/report_detail.hpp"

namespace plumb::report {

namespace detail {

bool valid_id(const std::string& id) {
  if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) return false;
  return std::all_of(id.begin(), id.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; });
}

std::string where(const std::string& id) { return "figure " + (id.empty() ? std::string("(no id)") : id); }

}  // namespace detail

namespace {

using detail::figure_height;
using detail::valid_id;
using detail::validate_figure;
using detail::validate_surface;
using detail::where;

// ---------------------------------------------------------------- text

/// A gnuplot single-quoted string: no escapes are processed inside, '' is a
/// quote. Control characters (newlines) become spaces.
std::string gp_quote(std::string_view text) {
  std::string s = "'";
  for (char c : text) {
    if (c == '\'')
      s += "''";
    else if (static_cast<unsigned char>(c) < 0x20)
      s += ' ';
    else
      s += c;
  }
  return s + "'";
}

// ---------------------------------------------------------------- styles

// Okabe & Ito (2008) colour-blind-safe colours; dash patterns and point
// shapes differ too, so series stay apart in grey print.
constexpr std::array<const char*, 8> kColours = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                 "#E69F00", "#56B4E9", "#000000", "#8C564B"};
constexpr std::array<const char*, 8> kDashes = {"1",      "(8,4)", "(2,3)", "(8,3,2,3)",
                                                "(12,4)", "(4,4)", "(2,6)", "(12,3,2,3,2,3)"};
constexpr std::array<int, 8> kPoints = {7, 5, 9, 13, 6, 4, 8, 12};

std::string preamble(int width_px, int height_px) {
  std::string s;
  s += fmt::format("set terminal svg size {},{} dynamic enhanced font 'sans-serif,11' background '#ffffff'\n", width_px,
                   height_px);
  s += "set encoding utf8\n";
  for (std::size_t i = 0; i < kColours.size(); ++i)
    s += fmt::format("set linetype {} lc rgb '{}' lw 1.6 dt {} pt {} ps 0.75\n", i + 1, kColours[i], kDashes[i],
                     kPoints[i]);
  return s;
}

// ---------------------------------------------------------------- axes

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

void check_value(double v, bool log, const std::string& who, const std::string& what) {
  if (!std::isfinite(v)) throw DataError(who, 0, fmt::format("{}: value {} is not finite", what, v));
  if (log && !(v > 0)) throw DataError(who, 0, fmt::format("{}: value {} is not > 0 on a log axis", what, v));
}

std::string tick_label(int mantissa, int exponent) {
  if (exponent >= -3 && exponent <= 4) return fmt::format("{:g}", mantissa * std::pow(10.0, exponent));
  if (mantissa == 1) return fmt::format("10^{{{}}}", exponent);
  return fmt::format("{}·10^{{{}}}", mantissa, exponent);
}

/// Tick commands for a log axis over [lo, hi] (lo > 0): majors at 1-2-5 (or
/// every mantissa over a very short span, decades over a long one), minors
/// at the remaining integer mantissas.
std::string log_tics(const std::string& axis, double lo, double hi) {
  const double span = std::log10(hi / lo);
  std::vector<int> majors;
  if (span > 3.5)
    majors = {1};
  else if (span > 0.9)
    majors = {1, 2, 5};
  else
    majors = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const bool minors = span <= 8.0;
  const int k0 = static_cast<int>(std::floor(std::log10(lo))) - 1;
  const int k1 = static_cast<int>(std::ceil(std::log10(hi))) + 1;
  const int stride = span > 12 ? static_cast<int>(std::ceil(span / 8)) : 1;
  std::vector<std::string> items;
  const double tol = 1e-9;
  for (int k = k0; k <= k1; ++k) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, k);
      if (v < lo * (1 - tol) || v > hi * (1 + tol)) continue;
      const bool major = std::find(majors.begin(), majors.end(), m) != majors.end() && (k % stride == 0);
      if (major)
        items.push_back(fmt::format("{} {}", gp_quote(tick_label(m, k)), csv::format_number(v)));
      else if (minors)
        items.push_back(fmt::format("'' {} 1", csv::format_number(v)));
    }
  }
  std::string s = fmt::format("set {}tics ({})\n", axis, fmt::join(items, ", "));
  return s;
}

/// Range and tick commands for one axis. `data` is the extent of everything
/// drawn on it (values, bar edges, marks).
std::string explicit_tics(const std::string& name, const std::vector<double>& ticks) {
  std::vector<std::string> items;
  for (double t : ticks) items.push_back(fmt::format("{} {}", gp_quote(fmt::format("{:g}", t)), csv::format_number(t)));
  return fmt::format("set {}tics ({})\nunset m{}tics\n", name, fmt::join(items, ", "), name);
}

/// Factor by which a log axis is widened beyond its data at each end.
double log_pad(double lo, double hi) { return hi > lo ? std::max(1.05, std::pow(hi / lo, 0.03)) : 2.0; }

/// Half-width of the range drawn around a single value.
double spread_around(double v) { return v == 0.0 ? 1.0 : 0.1 * std::abs(v); }

/// Range and tick commands for one axis. `data` is the extent of the drawn
/// values (and bar edges), `marks` of the reference lines on this axis.
/// gnuplot autoscales linear axes (to whole ticks) unless a mark lies outside
/// the data or the data are a single value (gnuplot would warn "empty range").
std::string axis_commands(const std::string& name, const Axis& axis, Extent data, Extent marks = {}) {
  std::string s;
  Extent all = data;
  if (!marks.empty()) {
    all.add(marks.lo);
    all.add(marks.hi);
  }
  if (axis.log) {
    double lo = axis.min.value_or(all.lo);
    double hi = axis.max.value_or(all.hi);
    if (!axis.min || !axis.max) {
      const double pad = log_pad(lo, hi);
      if (!axis.min) lo /= pad;
      if (!axis.max) hi *= pad;
    }
    s += fmt::format("set logscale {} 10\nset {}range [{}:{}]\n", name, name, csv::format_number(lo),
                     csv::format_number(hi));
    s += axis.ticks.empty() ? log_tics(name, lo, hi) : explicit_tics(name, axis.ticks);
    return s;
  }
  if (!axis.ticks.empty())
    s += explicit_tics(name, axis.ticks);
  else if (axis.tick_step)
    s += fmt::format("set {}tics {}\nset m{}tics default\n", name, csv::format_number(*axis.tick_step), name);
  else
    s += fmt::format("set {}tics autofreq\nset m{}tics default\n", name, name);
  std::optional<double> lo = axis.min, hi = axis.max;
  if (lo && !hi && !(all.hi > *lo)) hi = *lo + spread_around(*lo);
  if (hi && !lo && !(all.lo < *hi)) lo = *hi - spread_around(*hi);
  if (!lo && !hi) {
    if (!(all.hi > all.lo)) {
      lo = all.lo - spread_around(all.lo);
      hi = all.hi + spread_around(all.hi);
    } else if (!marks.empty() && (marks.lo < data.lo || marks.hi > data.hi)) {
      const double pad = 0.04 * (all.hi - all.lo);
      lo = all.lo - pad;
      hi = all.hi + pad;
    }
  }
  if (lo || hi)
    s += fmt::format("set {}range [{}:{}]\n", name, lo ? csv::format_number(*lo) : "*",
                     hi ? csv::format_number(*hi) : "*");
  else
    s += fmt::format("set autoscale {}\n", name);
  return s;
}

// ---------------------------------------------------------------- figure

struct BarGeometry {
  double x, x_lo, x_hi;
};

std::string legend_command(Legend legend) {
  switch (legend) {
    case Legend::below:
      return "set key outside below center horizontal reverse Left samplen 3 spacing 1.1 width 1 maxrows 3\n";
    case Legend::right:
      return "set key outside right top vertical Left reverse samplen 3\n";
    case Legend::top_left:
      return "set key inside left top vertical Left reverse box opaque samplen 3\n";
    case Legend::top_right:
      return "set key inside right top vertical Left reverse box opaque samplen 3\n";
    case Legend::bottom_left:
      return "set key inside left bottom vertical Left reverse box opaque samplen 3\n";
    case Legend::bottom_right:
      return "set key inside right bottom vertical Left reverse box opaque samplen 3\n";
    case Legend::none:
      return "unset key\n";
  }
  return "unset key\n";
}

void check_axis(const Axis& a, const std::string& who, const std::string& what) {
  if (a.min) check_value(*a.min, a.log, who, what + " axis minimum");
  if (a.max) check_value(*a.max, a.log, who, what + " axis maximum");
  if (a.min && a.max && !(*a.min < *a.max))
    throw DataError(who, 0, fmt::format("{} axis range [{}, {}] is empty", what, *a.min, *a.max));
  if (a.tick_step && !(std::isfinite(*a.tick_step) && *a.tick_step > 0))
    throw DataError(who, 0, fmt::format("{} axis tick step {} is not > 0", what, *a.tick_step));
  for (double t : a.ticks) check_value(t, a.log, who, what + " axis tick");
}

}  // namespace

namespace detail {

void validate_figure(const Figure& f) {
  const std::string who = where(f.id);
  if (!valid_id(f.id)) throw DataError(who, 0, "id must match [A-Za-z][A-Za-z0-9_-]*");
  if (f.panels.empty()) throw DataError(who, 0, "has no panels");
  if (f.columns < 1) throw DataError(who, 0, fmt::format("columns {} is not >= 1", f.columns));
  if (f.width_px < 100 || f.width_px > 10000 || f.height_px < 0 || f.height_px > 20000)
    throw DataError(who, 0, fmt::format("size {}x{} px is out of range", f.width_px, f.height_px));
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    const Panel& panel = f.panels[p];
    const std::string pname = fmt::format("panel {}", p + 1);
    if (panel.series.empty()) throw DataError(who, 0, pname + " has no series");
    check_axis(panel.x_axis, who, pname + " x");
    check_axis(panel.y_axis, who, pname + " y");
    for (const Series& s : panel.series) {
      const std::string sname = fmt::format("{} series '{}'", pname, s.label);
      if (s.x.size() != s.y.size())
        throw DataError(who, 0, fmt::format("{} has {} x values and {} y values", sname, s.x.size(), s.y.size()));
      if (s.x.empty()) throw DataError(who, 0, sname + " has no points");
      for (double v : s.x) check_value(v, panel.x_axis.log, who, sname + " x");
      for (double v : s.y) check_value(v, panel.y_axis.log, who, sname + " y");
    }
    for (const Mark& m : panel.x_marks) check_value(m.at, panel.x_axis.log, who, pname + " x mark '" + m.label + "'");
    for (const Mark& m : panel.y_marks) check_value(m.at, panel.y_axis.log, who, pname + " y mark '" + m.label + "'");
  }
}

int figure_height(const Figure& f) {
  if (f.height_px > 0) return f.height_px;
  const int rows = static_cast<int>((f.panels.size() + static_cast<std::size_t>(f.columns) - 1) /
                                    static_cast<std::size_t>(f.columns));
  return rows == 1 ? 430 : 300 * rows;
}

void validate_surface(const SurfaceFigure& f) {
  const std::string who = where(f.id);
  if (!valid_id(f.id)) throw DataError(who, 0, "id must match [A-Za-z][A-Za-z0-9_-]*");
  if (f.width_px < 100 || f.width_px > 10000 || f.height_px < 100 || f.height_px > 20000)
    throw DataError(who, 0, fmt::format("size {}x{} px is out of range", f.width_px, f.height_px));
  if (f.x.size() < 2 || f.y.size() < 2)
    throw DataError(who, 0, fmt::format("grid {}x{} is smaller than 2x2", f.x.size(), f.y.size()));
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    check_value(f.x[i], f.x_axis.log, who, "grid x");
    if (i > 0 && !(f.x[i] > f.x[i - 1])) throw DataError(who, 0, fmt::format("grid x is not increasing at {}", f.x[i]));
  }
  for (std::size_t i = 0; i < f.y.size(); ++i) {
    check_value(f.y[i], f.y_axis.log, who, "grid y");
    if (i > 0 && !(f.y[i] > f.y[i - 1])) throw DataError(who, 0, fmt::format("grid y is not increasing at {}", f.y[i]));
  }
  if (f.z.size() != f.y.size())
    throw DataError(who, 0, fmt::format("z has {} rows, grid y has {} values", f.z.size(), f.y.size()));
  for (std::size_t iy = 0; iy < f.z.size(); ++iy) {
    if (f.z[iy].size() != f.x.size())
      throw DataError(who, 0, fmt::format("z row {} has {} values, grid x has {}", iy + 1, f.z[iy].size(), f.x.size()));
    for (double v : f.z[iy]) check_value(v, false, who, fmt::format("z row {}", iy + 1));
  }
  if (f.node_x.size() != f.node_y.size())
    throw DataError(who, 0, fmt::format("{} node x values and {} node y values", f.node_x.size(), f.node_y.size()));
  for (double v : f.node_x) check_value(v, f.x_axis.log, who, "node x");
  for (double v : f.node_y) check_value(v, f.y_axis.log, who, "node y");
  if (f.contours < 0 || f.contours > 100)
    throw DataError(who, 0, fmt::format("contours {} is out of [0, 100]", f.contours));
  check_axis(f.x_axis, who, "x");
  check_axis(f.y_axis, who, "y");
}

}  // namespace detail

namespace {

/// Side-by-side bars: the bar series of a panel share each x slot.
std::vector<std::vector<BarGeometry>> bar_geometry(const Panel& panel) {
  std::vector<const Series*> bars;
  for (const Series& s : panel.series)
    if (s.style == Style::bars) bars.push_back(&s);
  std::vector<std::vector<BarGeometry>> out;
  if (bars.empty()) return out;
  const bool log = panel.x_axis.log;
  auto to_u = [log](double x) { return log ? std::log10(x) : x; };
  auto from_u = [log](double u) { return log ? std::pow(10.0, u) : u; };
  std::vector<double> slots;
  for (const Series* s : bars)
    for (double x : s->x) slots.push_back(to_u(x));
  std::sort(slots.begin(), slots.end());
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < slots.size(); ++i)
    if (slots[i] - slots[i - 1] > 1e-12 * std::max(1.0, std::abs(slots[i])))
      spacing = std::min(spacing, slots[i] - slots[i - 1]);
  if (!std::isfinite(spacing)) spacing = log ? 0.3 : std::max(1.0, 0.2 * std::abs(slots.front()));
  const double k = static_cast<double>(bars.size());
  const double width = 0.8 * spacing / k;
  for (std::size_t j = 0; j < bars.size(); ++j) {
    const double offset = (static_cast<double>(j) - (k - 1) / 2) * width;
    std::vector<BarGeometry> g;
    for (double x : bars[j]->x) {
      const double u = to_u(x) + offset;
      g.push_back({from_u(u), from_u(u - width / 2), from_u(u + width / 2)});
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::string panel_script(const Panel& panel, std::size_t p) {
  std::string data, cmd;
  const auto bars = bar_geometry(panel);

  Extent ex, ey;
  for (const Series& s : panel.series) {
    for (double v : s.x) ex.add(v);
    for (double v : s.y) ey.add(v);
  }
  for (const auto& g : bars)
    for (const BarGeometry& b : g) {
      ex.add(b.x_lo);
      ex.add(b.x_hi);
    }
  Extent mx, my;
  for (const Mark& m : panel.x_marks) mx.add(m.at);
  for (const Mark& m : panel.y_marks) my.add(m.at);
  const bool has_bars = !bars.empty();
  if (has_bars && !panel.y_axis.log) ey.add(0.0);

  std::string axes = axis_commands("x", panel.x_axis, ex, mx) + axis_commands("y", panel.y_axis, ey, my);
  // The base of bars on a log y axis is the bottom of the axis (as axis_commands pads it).
  double bar_base = 0.0;
  if (has_bars && panel.y_axis.log) {
    Extent all = ey;
    if (!my.empty()) {
      all.add(my.lo);
      all.add(my.hi);
    }
    bar_base = panel.y_axis.min.value_or(all.lo /
                                         log_pad(panel.y_axis.min.value_or(all.lo), panel.y_axis.max.value_or(all.hi)));
  }

  cmd += "unset title\nunset arrow\nunset label\nunset logscale\nset autoscale\n";
  cmd += "set grid xtics ytics mxtics mytics back lw 0.8 lc rgb '#d4d4d4', lw 0.5 lc rgb '#ececec'\n";
  cmd += "set border 15 back lw 1 lc rgb '#333333'\nset tics nomirror out scale 0.6,0.3 textcolor rgb '#222222'\n";
  cmd += "set format x '% h'\nset format y '% h'\n";
  cmd += "set offsets 0, 0, 0, 0\nset style textbox opaque noborder margins 1, 1\n";
  if (!panel.title.empty()) cmd += fmt::format("set title {} noenhanced font ',12'\n", gp_quote(panel.title));
  cmd += fmt::format("set xlabel {} noenhanced\nset ylabel {} noenhanced\n", gp_quote(panel.x_axis.label),
                     gp_quote(panel.y_axis.label));
  cmd += legend_command(panel.legend);
  cmd += axes;

  int tag = 1;
  for (const Mark& m : panel.x_marks) {
    cmd += fmt::format("set arrow {} from {}, graph 0 to {}, graph 1 nohead front lw 1.2 lc rgb '#444444' dt (6,3)\n",
                       tag, csv::format_number(m.at), csv::format_number(m.at));
    if (!m.label.empty())
      cmd += fmt::format(
          "set label {} {} at {}, graph 0.97 right rotate by 90 offset character -0.7, 0 front boxed noenhanced "
          "textcolor rgb '#222222'\n",
          tag, gp_quote(m.label), csv::format_number(m.at));
    ++tag;
  }
  for (const Mark& m : panel.y_marks) {
    cmd += fmt::format(
        "set arrow {} from graph 0, first {} to graph 1, first {} nohead front lw 1.2 lc rgb '#444444' dt (6,3)\n", tag,
        csv::format_number(m.at), csv::format_number(m.at));
    if (!m.label.empty())
      cmd += fmt::format(
          "set label {} {} at graph 0.985, first {} right offset 0, character 0.7 front boxed noenhanced textcolor rgb "
          "'#222222'\n",
          tag, gp_quote(m.label), csv::format_number(m.at));
    ++tag;
  }

  std::vector<std::string> plots;
  std::size_t bar_index = 0;
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    const Series& s = panel.series[i];
    const std::string block = fmt::format("$p{}s{}", p + 1, i + 1);
    data += block + " << EOD\n";
    const std::size_t lt = i % kColours.size() + 1;
    const std::string title = s.label.empty() ? "notitle" : "title " + gp_quote(s.label) + " noenhanced";
    if (s.style == Style::bars) {
      const auto& g = bars[bar_index];
      for (std::size_t k = 0; k < s.x.size(); ++k)
        data += fmt::format("{} {} {} {} {} {}\n", csv::format_number(g[k].x), csv::format_number(s.y[k]),
                            csv::format_number(g[k].x_lo), csv::format_number(g[k].x_hi), csv::format_number(bar_base),
                            csv::format_number(s.y[k]));
      const std::string fill = bar_index % 2 == 0 ? "fs solid 0.55 border" : "fs pattern 4 border";
      plots.push_back(fmt::format("{} using 1:2:3:4:5:6 with boxxyerror lt {} dt 1 {} {}", block, lt, fill, title));
      ++bar_index;
    } else {
      for (std::size_t k = 0; k < s.x.size(); ++k)
        data += fmt::format("{} {}\n", csv::format_number(s.x[k]), csv::format_number(s.y[k]));
      const char* with = s.style == Style::lines ? "lines" : s.style == Style::points ? "points" : "linespoints";
      plots.push_back(fmt::format("{} using 1:2 with {} lt {} {}", block, with, lt, title));
    }
    data += "EOD\n";
  }
  return data + cmd + "plot " + fmt::format("{}", fmt::join(plots, ", \\\n     ")) + "\n";
}

/// A surface axis spans the grid exactly unless fixed by the caller.
std::string surface_axis(const std::string& name, const Axis& axis, double lo, double hi) {
  Axis fixed = axis;
  if (!fixed.min) fixed.min = lo;
  if (!fixed.max) fixed.max = hi;
  return axis_commands(name, fixed, Extent{lo, hi});
}

}  // namespace

// ---------------------------------------------------------------- public

std::string gnuplot_script(const Figure& figure) {
  validate_figure(figure);
  std::string s = preamble(figure.width_px, figure_height(figure));
  const bool multi = figure.panels.size() > 1;
  if (multi) {
    const std::size_t cols = static_cast<std::size_t>(figure.columns);
    const std::size_t rows = (figure.panels.size() + cols - 1) / cols;
    // Without fixed margins each panel makes room for its own title, labels and legend.
    s += fmt::format("set multiplot layout {},{} rowsfirst\n", rows, cols);
  }
  for (std::size_t p = 0; p < figure.panels.size(); ++p) s += panel_script(figure.panels[p], p);
  if (multi) s += "unset multiplot\n";
  return s;
}

std::string gnuplot_script(const SurfaceFigure& f) {
  validate_surface(f);
  std::string s = preamble(f.width_px, f.height_px);
  s += "$grid << EOD\n";
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (std::size_t iy = 0; iy < f.y.size(); ++iy) {
    for (std::size_t ix = 0; ix < f.x.size(); ++ix) {
      s += fmt::format("{} {} {}\n", csv::format_number(f.x[ix]), csv::format_number(f.y[iy]),
                       csv::format_number(f.z[iy][ix]));
      zmin = std::min(zmin, f.z[iy][ix]);
      zmax = std::max(zmax, f.z[iy][ix]);
    }
    s += "\n";
  }
  s += "EOD\n";
  const bool nodes = !f.node_x.empty();
  if (nodes) {
    s += "$nodes << EOD\n";
    for (std::size_t i = 0; i < f.node_x.size(); ++i)
      s += fmt::format("{} {}\n", csv::format_number(f.node_x[i]), csv::format_number(f.node_y[i]));
    s += "EOD\n";
  }
  s += "set view map\nset pm3d at b corners2color mean\nset border 15 front lw 1 lc rgb '#333333'\n";
  s += "set tics nomirror out scale 0.6,0.3 front textcolor rgb '#222222'\nset grid noxtics noytics\n";
  s += fmt::format("set xlabel {} noenhanced\nset ylabel {} noenhanced\nset cblabel {} noenhanced\n",
                   gp_quote(f.x_axis.label), gp_quote(f.y_axis.label), gp_quote(f.z_label));
  s += surface_axis("x", f.x_axis, f.x.front(), f.x.back());
  s += surface_axis("y", f.y_axis, f.y.front(), f.y.back());
  if (f.diverging) {
    double m = std::max(std::abs(zmin), std::abs(zmax));
    if (!(m > 0)) m = 1.0;
    s += fmt::format("set cbrange [{}:{}]\n", csv::format_number(-m), csv::format_number(m));
    // ColorBrewer RdBu (Brewer 2003), reversed: negative blue, positive red.
    s += "set palette defined (0 '#2166ac', 0.25 '#92c5de', 0.5 '#f7f7f7', 0.75 '#f4a582', 1 '#b2182b')\n";
  } else {
    if (!(zmax > zmin)) {
      zmin -= 0.5;
      zmax += 0.5;
    }
    s += fmt::format("set cbrange [{}:{}]\n", csv::format_number(zmin), csv::format_number(zmax));
    // viridis (van der Walt & Smith 2015), sampled at five points.
    s += "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n";
  }
  s += "set colorbox vertical user origin graph 1.03, graph 0 size graph 0.03, graph 1\nset cbtics out nomirror\n";
  // In map view gnuplot would put a "below" key inside the plot: place it at the bottom of the canvas.
  s +=
      "set tmargin 1.5\nset bmargin 4.5\nset key at screen 0.5, 0.03 center bottom horizontal reverse Left samplen 1\n";
  std::vector<std::string> plots;
  plots.push_back("$grid using 1:2:3 with pm3d nocontour notitle");
  if (f.contours > 0 && zmax > zmin) {
    // Levels at multiples of a 1-2-2.5-5 step that gives about `contours` levels over the range.
    const double lo = f.diverging ? -std::max(std::abs(zmin), std::abs(zmax)) : zmin;
    const double hi = f.diverging ? -lo : zmax;
    const double raw = (hi - lo) / f.contours;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10 * decade;
    for (double m : {1.0, 2.0, 2.5, 5.0})
      if (m * decade >= raw) {
        step = m * decade;
        break;
      }
    const double first = std::ceil(lo / step) * step;
    s += fmt::format("set contour base\nset cntrparam linear levels incremental {}, {}, {}\nset cntrlabel onecolor\n",
                     csv::format_number(first), csv::format_number(step), csv::format_number(hi));
    plots.push_back("$grid using 1:2:3 nosurface with lines lc rgb '#303030' lw 0.7 dt 1 notitle");
  }
  if (nodes)
    plots.push_back(
        fmt::format("$nodes using 1:2:({}) nocontour with points pt 7 ps 0.55 lc rgb '#000000' title {} noenhanced",
                    csv::format_number(zmin), gp_quote(f.node_label)));
  s += "splot " + fmt::format("{}", fmt::join(plots, ", \\\n      ")) + "\n";
  return s;
}

}  // namespace plumb::report
