// plumb/report/report.hpp - the calibration report: plain data in, one self-contained
// HTML file out (`plumb demo`, `plumb report`; docs/report.md).
//
// A Report is plain data: a title, headline facts, and sections holding
// paragraphs, figures, surface figures and tables, in order. Nothing here
// computes anything about the method; callers fill the structures from their
// own run. The renderer is generic and data driven:
//   - every figure is drawn by gnuplot (Debian's gnuplot-nox, SVG terminal),
//     run as a child process found on PATH (src/report/process.hpp), with the
//     script and the data (inline datablocks) on its standard input and the
//     SVG read from its standard output: no temporary files;
//   - the SVG is inlined into one HTML5 file with inline CSS: no scripts, no
//     fonts, images or style sheets from anywhere else; readable in print;
//   - all text given here is plain text: it is HTML-escaped in the page and
//     drawn literally by gnuplot (no enhanced-text markup is interpreted);
//     UTF-8 (e.g. "σ", "θ") is fine.
// Bad data (sizes that disagree, non-finite values, values <= 0 on a log
// axis, duplicate ids) and gnuplot failures throw plumb::DataError naming the
// figure (or output file) and what is wrong.
// The code: src/report/report_gnuplot.cpp (scripts, checks), src/report/report_svg.cpp
// (running gnuplot, inlining its SVG), src/report/report_html.cpp (the page).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace plumb {
class OutputScope;  // src/io/output_file.hpp
}  // namespace plumb

namespace plumb::report {

/// One axis of a plot.
struct Axis {
  std::string label;          ///< with units, e.g. "inclination (deg)"
  bool log = false;           ///< logarithmic (base 10); every value on it must be > 0
  std::optional<double> min;  ///< fixed lower end; unset = from the data
  std::optional<double> max;  ///< fixed upper end; unset = from the data
  /// Linear axes: distance of labelled ticks (e.g. 45 for toolface); unset = automatic.
  std::optional<double> tick_step;
  std::vector<double> ticks;  ///< labelled ticks at exactly these values (e.g. the table's inclinations);
                              ///< empty = automatic (log axes: 1-2-5 steps or decades)
};

/// A labelled reference line across a panel: at x = `at` (x_marks, drawn
/// vertical, e.g. theta_min) or at y = `at` (y_marks, drawn horizontal).
struct Mark {
  double at = 0.0;
  std::string label;  ///< drawn beside the line; may be empty
};

/// How a series is drawn. Series i of a panel always gets colour, dash
/// pattern and point shape number i (colour-blind-safe, distinguishable in
/// grey print), so "raw" and "corrected" look the same in every panel when
/// given in the same order.
enum class Style {
  lines,
  points,
  linespoints,
  bars,  ///< vertical bars from 0 (linear y) or from the bottom of the axis (log y);
         ///< several bar series in one panel stand side by side at each x
};

struct Series {
  std::string label;         ///< legend entry; empty = not in the legend
  std::vector<double> x, y;  ///< same length, >= 1 point, finite
  Style style = Style::linespoints;
};

/// Where a panel's legend goes. `below` and `right` sit outside the plot
/// area and never hide data; the corner placements draw an opaque box inside.
enum class Legend { below, right, top_left, top_right, bottom_left, bottom_right, none };

/// One plot area.
struct Panel {
  std::string title;  ///< drawn above the panel (useful in multi-panel figures); may be empty
  Axis x_axis, y_axis;
  std::vector<Series> series;  ///< >= 1
  std::vector<Mark> x_marks;   ///< vertical reference lines
  std::vector<Mark> y_marks;   ///< horizontal reference lines
  Legend legend = Legend::below;
};

/// A figure of one or more panels, laid out row by row in `columns` columns.
struct Figure {
  std::string id;             ///< anchor in the page, e.g. "fig1"; [A-Za-z][A-Za-z0-9_-]*, unique
  std::string title;          ///< first sentence of the caption
  std::string caption;        ///< rest of the caption; may be empty
  std::vector<Panel> panels;  ///< >= 1
  int columns = 1;            ///< >= 1
  int width_px = 760;         ///< SVG size; the page scales it to its column
  int height_px = 0;          ///< 0 = 430 for one row of panels, 300 per row otherwise
};

/// A surface z(x, y) on a rectangular grid, drawn as a colour map (gnuplot
/// pm3d, seen from above) with contour lines, plus optional scattered nodes
/// (e.g. the calibration table's nodes the surface passes through).
struct SurfaceFigure {
  std::string id, title, caption;          ///< as in Figure
  Axis x_axis, y_axis;                     ///< e.g. toolface (deg) 0..360, inclination (deg) log
  std::string z_label;                     ///< colour-bar label with units, e.g. "Δφ (deg)"
  std::vector<double> x;                   ///< grid, strictly increasing, >= 2 values
  std::vector<double> y;                   ///< grid, strictly increasing, >= 2 values
  std::vector<std::vector<double>> z;      ///< z[iy][ix] is the value at (x[ix], y[iy]); finite
  std::vector<double> node_x, node_y;      ///< optional scatter; same length
  std::string node_label = "table nodes";  ///< legend entry of the scatter
  int contours = 10;                       ///< approximate number of contour levels (a 1-2-2.5-5 step); 0 = none
  /// true: a blue-white-red palette centred on z = 0 (signed errors);
  /// false: a sequential palette over [min z, max z].
  bool diverging = true;
  int width_px = 760, height_px = 520;
};

/// A table of preformatted cells. Cells that read as numbers are right-aligned.
struct Table {
  std::string id;  ///< anchor, e.g. "tab1"; same rule as Figure::id
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< each as long as header
  std::string note;                            ///< printed under the table; may be empty
  /// A class of the page's style sheet for the table: "signature" gives
  /// tall empty cells to sign in; empty: the plain table.
  std::string style;
};

struct Paragraph {
  std::string text;  ///< plain text; a blank line ("\n\n") starts a new paragraph
};

/// Preformatted text, e.g. the commands that reproduce the run.
struct Code {
  std::string text;
};

using Block = std::variant<Paragraph, Code, Figure, SurfaceFigure, Table>;

struct Section {
  std::string heading;
  std::vector<Block> blocks;  ///< rendered in order
};

/// A headline number, e.g. {"θ_min", "0.106 deg"}.
struct Fact {
  std::string label, value;
};

struct Report {
  /// Printed first, on a page of its own (the calibration certificate): its
  /// heading, then its paragraphs and tables (not numbered, not in the
  /// contents); figures are not drawn there. None: the report starts with
  /// its title.
  std::optional<Section> certificate;
  std::string title;
  std::string subtitle;           ///< may be empty
  std::vector<Fact> facts;        ///< shown at the top; may be empty
  std::vector<Section> sections;  ///< figures and tables are numbered in order of appearance
  std::string footer;             ///< e.g. "plumb 0.1.0, plumb demo --seed 1"; may be empty
};

struct RenderOptions {
  /// The gnuplot program: a name searched on PATH, or a path.
  std::string gnuplot = "gnuplot";
};

/// The gnuplot script (data inline) that draws `figure` as SVG on stdout.
/// DataError on bad data.
std::string gnuplot_script(const Figure& figure);
std::string gnuplot_script(const SurfaceFigure& figure);

/// Runs gnuplot on gnuplot_script(figure) and returns the SVG element ready
/// to inline into HTML5: no XML prolog, element ids prefixed with
/// "<figure id>-" so that several figures can share one page, width and
/// height attributes set. DataError when gnuplot is missing ("gnuplot not
/// found: install gnuplot-nox"), fails or warns (its message is quoted).
std::string render_svg(const Figure& figure, const RenderOptions& options = {});
std::string render_svg(const SurfaceFigure& figure, const RenderOptions& options = {});

/// The whole HTML document. Each figure is a <figure id="ID"> holding its
/// <svg> and a <figcaption>; each table a <table id="ID"> with a <caption>.
std::string html_document(const Report& report, const RenderOptions& options = {});

/// Writes html_document(report) to `path` whole or not at all (temporary file
/// and rename; "-" = standard output). On any error no file is left.
void render_html(const Report& report, const std::string& path, const RenderOptions& options = {});
/// The same, the output held by `outputs` (the plumb tool's: src/io/output_file.hpp).
void render_html(const Report& report, const std::string& path, const RenderOptions& options, OutputScope& outputs);

/// Text with & < > " ' replaced by character references.
std::string escape_html(std::string_view text);

}  // namespace plumb::report
