// Tests of the report renderer (plumb/report/report.hpp): structure of the HTML,
// escaping, ids, whole-or-nothing output, and that gnuplot really drew each
// figure (SVG <path> elements). Truth here is the input data and HTML's
// rules; the browser test (test_report_browser.cpp) checks the page renders.
// At the end, the calibration report's figure and table builders
// (plumb/report/calibration_report.hpp) on hand-made data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <plumb/core/axes.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/residual_fit.hpp>
#include <plumb/core/residual_model.hpp>
#include <plumb/io/table_file.hpp>
#include <plumb/report/calibration_report.hpp>
#include <plumb/report/report.hpp>

#include "cli_runner.hpp"
#include "report_fixture.hpp"

namespace {

using namespace plumb::report;
using plumb::DataError;

/// The text of <figure id="ID"> ... </figure>, or "" when absent.
std::string figure_html(const std::string& html, const std::string& id) {
  const auto begin = html.find("<figure id=\"" + id + "\">");
  if (begin == std::string::npos) return {};
  const auto end = html.find("</figure>", begin);
  return end == std::string::npos ? std::string{} : html.substr(begin, end - begin);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

class RenderedReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { html_ = new std::string(html_document(plumb::test::synthetic_report())); }
  static void TearDownTestSuite() {
    delete html_;
    html_ = nullptr;
  }
  static const std::string& html() { return *html_; }

 private:
  static std::string* html_;
};
std::string* RenderedReport::html_ = nullptr;

TEST_F(RenderedReport, SevenFiguresEachHoldAnSvgDrawnWithPaths) {
  for (int n = 1; n <= 7; ++n) {
    const std::string id = "fig" + std::to_string(n);
    const std::string fig = figure_html(html(), id);
    ASSERT_FALSE(fig.empty()) << id << " missing";
    const auto svg = fig.find("<svg");
    const auto svg_end = fig.find("</svg>");
    ASSERT_NE(svg, std::string::npos) << id;
    ASSERT_NE(svg_end, std::string::npos) << id;
    const std::string body = fig.substr(svg, svg_end - svg);
    EXPECT_GE(count(body, "<path"), 10u) << id;
    EXPECT_NE(fig.find("<figcaption><span class=\"label\">Fig. " + std::to_string(n) + ".</span>"), std::string::npos)
        << id;
  }
  EXPECT_EQ(count(html(), "<figure id="), 7u);
}

TEST_F(RenderedReport, IsOneHtml5DocumentWithoutPrologScriptsOrExternalResources) {
  EXPECT_EQ(html().rfind("<!DOCTYPE html>\n", 0), 0u);
  EXPECT_EQ(html().find("<?xml"), std::string::npos);
  EXPECT_EQ(html().find("<!DOCTYPE svg"), std::string::npos);
  EXPECT_EQ(html().find("<script"), std::string::npos);
  EXPECT_EQ(html().find("<link"), std::string::npos);
  EXPECT_EQ(html().find("<img"), std::string::npos);
  EXPECT_EQ(html().find("@import"), std::string::npos);
  EXPECT_EQ(html().find("@font-face"), std::string::npos);
  // The only absolute URLs are XML namespace names, which are never fetched.
  const std::regex url(R"((https?:)?//[A-Za-z0-9.-]+\.[a-z]{2,}[^\s"'<>)]*)");
  for (auto it = std::sregex_iterator(html().begin(), html().end(), url); it != std::sregex_iterator(); ++it) {
    const std::string u = it->str();
    EXPECT_TRUE(u == "http://www.w3.org/2000/svg" || u == "http://www.w3.org/1999/xlink") << u;
  }
}

TEST_F(RenderedReport, TextWithMarkupCharactersIsEscapedInHtmlAndSvg) {
  EXPECT_NE(html().find("<h1>Calibration report: synthetic tool &lt;S/N 0042&gt; &amp; friends</h1>"),
            std::string::npos);
  EXPECT_NE(html().find("<dd>a&lt;b &amp; c&gt;d</dd>"), std::string::npos);
  EXPECT_NE(html().find("<p>Second paragraph with &lt;tags&gt; &amp; ampersands.</p>"), std::string::npos);
  EXPECT_NE(html().find("<td>z &lt;&amp;&gt;</td>"), std::string::npos);
  // The legend entry "measured <&> stand" inside gnuplot's SVG.
  const std::string fig3 = figure_html(html(), "fig3");
  EXPECT_NE(fig3.find("measured &lt;&amp;"), std::string::npos);
  EXPECT_EQ(html().find("<&>"), std::string::npos);
  EXPECT_EQ(html().find("<S/N"), std::string::npos);
  EXPECT_EQ(html().find("<tags>"), std::string::npos);
}

TEST_F(RenderedReport, LabelsAreDrawnLiterallyNotAsGnuplotMarkup) {
  // "θ_min" would lose its underscore to a subscript in gnuplot's enhanced mode.
  EXPECT_NE(figure_html(html(), "fig4").find("θ_min = 0.106 deg"), std::string::npos);
  EXPECT_NE(figure_html(html(), "fig1").find("σ_tf (deg)"), std::string::npos);
  EXPECT_NE(figure_html(html(), "fig1").find("inclination θ (deg)"), std::string::npos);
}

TEST_F(RenderedReport, EveryIdInThePageIsUnique) {
  const std::regex id_attr(R"re(\sid=["']([^"']+)["'])re");
  std::set<std::string> seen;
  for (auto it = std::sregex_iterator(html().begin(), html().end(), id_attr); it != std::sregex_iterator(); ++it)
    EXPECT_TRUE(seen.insert((*it)[1].str()).second) << "duplicate id " << (*it)[1].str();
  EXPECT_TRUE(seen.count("fig1-gnuplot_canvas"));
  EXPECT_TRUE(seen.count("fig7-gnuplot_canvas"));
}

TEST_F(RenderedReport, SvgReferencesPointAtTheirOwnFiguresIds) {
  const std::regex ref(R"re(href=["']#([^"']+)["'])re");
  for (int n = 1; n <= 7; ++n) {
    const std::string id = "fig" + std::to_string(n);
    const std::string fig = figure_html(html(), id);
    const std::string svg = fig.substr(fig.find("<svg"));
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), ref); it != std::sregex_iterator(); ++it) {
      const std::string target = (*it)[1].str();
      EXPECT_EQ(target.rfind(id + "-", 0), 0u) << target;
      EXPECT_NE(svg.find("id='" + target + "'"), std::string::npos) << target;
    }
  }
}

TEST_F(RenderedReport, TableOfContentsListsSectionsFiguresAndTables) {
  EXPECT_NE(html().find("<li><a href=\"#sec1\">Noise</a>"), std::string::npos);
  EXPECT_NE(html().find("<a href=\"#fig5\">Fig. 5. Table surface"), std::string::npos);
  EXPECT_NE(html().find("<a href=\"#tab1\">Table 1. Noise of the primary converters</a>"), std::string::npos);
  EXPECT_NE(html().find("<section id=\"sec3\">\n<h2>3. Check</h2>"), std::string::npos);
}

TEST_F(RenderedReport, NumericTableCellsAreRightAlignedAndTextCellsAreNot) {
  EXPECT_NE(html().find("<td class=\"num\">1.274e-4</td>"), std::string::npos);
  EXPECT_NE(html().find("<td class=\"num\">-2.0e-6</td>"), std::string::npos);
  EXPECT_NE(html().find("<td>yes</td>"), std::string::npos);
  EXPECT_NE(html().find("<p class=\"note\">After averaging 100 samples; normalized units.</p>"), std::string::npos);
}

TEST_F(RenderedReport, MultiPanelFiguresDrawEveryPanelTitle) {
  const std::string fig6 = figure_html(html(), "fig6");
  for (const char* band : {"7.03", "3.13", "1.56", "0.77", "0.40", "0.23"})
    EXPECT_NE(fig6.find(std::string("⟨θ⟩ = ") + band + " deg"), std::string::npos) << band;
  const std::string fig7 = figure_html(html(), "fig7");
  for (const char* azi : {"45", "135", "225", "315"})
    EXPECT_NE(fig7.find(std::string("azimuth ") + azi + " deg"), std::string::npos) << azi;
}

TEST_F(RenderedReport, SurfaceIsAColourMapWithNodesInItsLegend) {
  const std::string fig5 = figure_html(html(), "fig5");
  // pm3d draws one filled quadrangle per grid cell: 72 x 39 cells.
  EXPECT_GE(count(fig5, "<polygon"), 72u * 39u);
  EXPECT_NE(fig5.find("table nodes"), std::string::npos);
  EXPECT_NE(fig5.find("Δφ (deg)"), std::string::npos);
}

TEST(ReportFigures, DataReachTheDrawing) {
  // Fig. 2's curve sits at 7.07e-3 * scale: its y ticks and drawn path differ.
  const auto a = plumb::test::synthetic_report(1.0);
  const auto b = plumb::test::synthetic_report(3.0);
  const auto& fig_a = std::get<Figure>(a.sections[0].blocks[3]);
  const auto& fig_b = std::get<Figure>(b.sections[0].blocks[3]);
  ASSERT_EQ(fig_a.id, "fig2");
  EXPECT_NE(render_svg(fig_a), render_svg(fig_b));
}

TEST(ReportFigures, QuotesBackslashesAndNewlinesInLabelsAreDrawnLiterally) {
  Figure f{"f", "t", "", {Panel{"it's \\n a \"test\"", Axis{"x"}, Axis{"y"}, {Series{"a\nb", {1, 2}, {1, 2}}}}}};
  const std::string svg = render_svg(f);
  EXPECT_NE(svg.find("it's \\n a \"test\""), std::string::npos);
  EXPECT_NE(svg.find("a b"), std::string::npos);  // a newline becomes a space
}

TEST(ReportFigures, ShortLogAxisGetsOneTwoFiveTicks) {
  Figure f{"f", "t", "", {Panel{"", Axis{"θ (deg)", true}, Axis{"y"}, {Series{"s", {0.25, 16.0}, {1.0, 2.0}}}}}};
  const std::string script = gnuplot_script(f);
  for (const char* tic : {"'0.5' 0.5", "'1' 1", "'2' 2", "'5' 5", "'10' 10", "'' 3 1"})
    EXPECT_NE(script.find(tic), std::string::npos) << tic;
  EXPECT_EQ(script.find("'20' 20"), std::string::npos);  // beyond the padded range
}

TEST(ReportFigures, LongLogAxisGetsDecadesInPowerNotation) {
  Figure f{"f", "t", "", {Panel{"", Axis{"x"}, Axis{"σ", true}, {Series{"s", {1.0, 2.0}, {1e-7, 1e-1}}}}}};
  const std::string script = gnuplot_script(f);
  EXPECT_NE(script.find("'10^{-6}' 1e-06"), std::string::npos);
  EXPECT_NE(script.find("'0.01' 0.01"), std::string::npos);
  EXPECT_EQ(script.find("'2' "), std::string::npos);
}

TEST(ReportFigures, DegenerateDataDrawWithoutGnuplotWarnings) {
  // render_svg turns any gnuplot warning (e.g. "empty y range") into an error.
  auto one_panel = [](Series s, Axis x = Axis{"x"}, Axis y = Axis{"y"}) {
    return Figure{"f", "t", "", {Panel{"", x, y, {std::move(s)}}}};
  };
  EXPECT_NO_THROW(render_svg(one_panel(Series{"one point", {1.0}, {2.0}})));
  EXPECT_NO_THROW(render_svg(one_panel(Series{"flat", {1, 2, 3}, {0.5, 0.5, 0.5}})));
  EXPECT_NO_THROW(render_svg(one_panel(Series{"zeros", {1, 2, 3}, {0, 0, 0}})));
  EXPECT_NO_THROW(render_svg(one_panel(Series{"vertical", {2, 2}, {1, 3}})));
  EXPECT_NO_THROW(render_svg(one_panel(Series{"flat log", {1, 2}, {1e-3, 1e-3}}, Axis{"x", true}, Axis{"y", true})));
  EXPECT_NO_THROW(render_svg(one_panel(Series{"one bar", {5.0}, {1.0}, Style::bars})));
  EXPECT_NO_THROW(render_svg(
      one_panel(Series{"log bars", {0.25, 1, 4}, {0.1, 1, 10}, Style::bars}, Axis{"x", true}, Axis{"y", true})));
  Axis fixed_min{"y"};
  fixed_min.min = 0.0;
  EXPECT_NO_THROW(render_svg(one_panel(Series{"at the minimum", {1, 2}, {0, 0}}, Axis{"x"}, fixed_min)));
  Figure marked = one_panel(Series{"s", {1, 2}, {1, 2}});
  marked.panels[0].x_marks.push_back(Mark{10.0, "far mark"});
  const std::string svg = render_svg(marked);
  EXPECT_NE(svg.find("far mark"), std::string::npos);  // the range was widened to show it
  EXPECT_NE(gnuplot_script(marked).find("set xrange [0.64:10.36]"), std::string::npos);

  SurfaceFigure flat;
  flat.id = "s";
  flat.x = {0, 1};
  flat.y = {0, 1};
  flat.z = {{0, 0}, {0, 0}};
  EXPECT_NO_THROW(render_svg(flat));
  flat.diverging = false;
  flat.z = {{2, 2}, {2, 2}};
  EXPECT_NO_THROW(render_svg(flat));
}

TEST(ReportValidation, SeriesOfUnequalLengthIsRefusedNamingTheFigure) {
  Figure f{"fig9", "t", "", {Panel{"", Axis{"x"}, Axis{"y"}, {Series{"raw", {1, 2, 3}, {1, 2}}}}}};
  try {
    gnuplot_script(f);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "figure fig9: panel 1 series 'raw' has 3 x values and 2 y values");
  }
}

TEST(ReportValidation, NonPositiveValueOnLogAxisIsRefused) {
  Figure f{"fig9", "t", "", {Panel{"", Axis{"x", true}, Axis{"y"}, {Series{"raw", {0.0, 1.0}, {1, 2}}}}}};
  EXPECT_THROW(gnuplot_script(f), DataError);
}

TEST(ReportValidation, NonFiniteValueIsRefused) {
  Figure f{"fig9", "t", "", {Panel{"", Axis{"x"}, Axis{"y"}, {Series{"raw", {0.0, 1.0}, {1, NAN}}}}}};
  EXPECT_THROW(gnuplot_script(f), DataError);
  SurfaceFigure s;
  s.id = "s";
  s.x = {0, 1};
  s.y = {0, 1};
  s.z = {{0, 1}, {INFINITY, 0}};
  EXPECT_THROW(gnuplot_script(s), DataError);
}

TEST(ReportValidation, SurfaceGridMustMatchItsValues) {
  SurfaceFigure s;
  s.id = "s";
  s.x = {0, 1, 2};
  s.y = {0, 1};
  s.z = {{0, 1, 2}, {0, 1}};
  EXPECT_THROW(gnuplot_script(s), DataError);
  s.z = {{0, 1, 2}, {0, 1, 2}};
  s.x = {0, 2, 1};
  EXPECT_THROW(gnuplot_script(s), DataError);
}

TEST(ReportValidation, DuplicateIdIsRefused) {
  Report r;
  Figure f{"fig1", "t", "", {Panel{"", Axis{"x"}, Axis{"y"}, {Series{"s", {1, 2}, {1, 2}}}}}};
  r.sections.push_back(Section{"a", {f, Table{"fig1", "t", {"h"}, {}, ""}}});
  EXPECT_THROW(html_document(r), DataError);
}

TEST(ReportValidation, TableRowOfWrongWidthIsRefused) {
  Report r;
  r.sections.push_back(Section{"a", {Table{"tab1", "t", {"h1", "h2"}, {{"1", "2"}, {"3"}}, ""}}});
  EXPECT_THROW(html_document(r), DataError);
}

TEST(ReportOutput, WritesTheFileWholeWithNothingElseLeft) {
  plumb::test::TempDir dir;
  Report r;
  r.title = "t";
  r.sections.push_back(Section{"a", {Paragraph{"hello"}}});
  render_html(r, dir.file("report.html"));
  EXPECT_EQ(plumb::test::list_dir(dir.path()), std::vector<std::string>{"report.html"});
  EXPECT_NE(plumb::test::read_file(dir.file("report.html")).find("<p>hello</p>"), std::string::npos);
}

TEST(ReportOutput, GnuplotFailureLeavesNoFileAndKeepsAnOldOne) {
  plumb::test::TempDir dir;
  RenderOptions failing;
  failing.gnuplot = "false";  // exits 1 without output
  try {
    render_html(plumb::test::synthetic_report(), dir.file("report.html"), failing);
    FAIL() << "no error";
  } catch (const DataError& e) {
    // The report it stopped, then the figure and what failed.
    EXPECT_EQ(std::string(e.what()).rfind(dir.file("report.html") + ": figure fig", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("false failed (exit 1)"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(plumb::test::list_dir(dir.path()).empty());

  const std::string old = dir.write("report.html", "old report");
  EXPECT_THROW(render_html(plumb::test::synthetic_report(), old, failing), DataError);
  EXPECT_EQ(plumb::test::list_dir(dir.path()), std::vector<std::string>{"report.html"});
  EXPECT_EQ(plumb::test::read_file(old), "old report");
}

TEST(ReportOutput, BadDataLeavesNoFile) {
  plumb::test::TempDir dir;
  auto r = plumb::test::synthetic_report();
  std::get<Figure>(r.sections[2].blocks[1]).panels[3].series[0].y.pop_back();  // fig7, the last figure
  EXPECT_THROW(render_html(r, dir.file("report.html")), DataError);
  EXPECT_TRUE(plumb::test::list_dir(dir.path()).empty());
}

TEST(ReportOutput, MissingGnuplotSaysWhatToInstall) {
  RenderOptions missing;
  missing.gnuplot = "plumb-test-no-such-gnuplot";
  Figure f{"fig1", "t", "", {Panel{"", Axis{"x"}, Axis{"y"}, {Series{"s", {1, 2}, {1, 2}}}}}};
  try {
    render_svg(f, missing);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()),
              "figure fig1: plumb-test-no-such-gnuplot not found: install gnuplot-nox (or put it on PATH)");
  }
}

TEST(ReportOutput, GnuplotErrorMessageIsQuoted) {
  // A gnuplot that rejects its input: `gnuplot` given a nonsense option reads no script.
  RenderOptions odd;
  odd.gnuplot = "sh";  // runs `sh -d`, which fails: an error with a message
  Figure f{"fig1", "t", "", {Panel{"", Axis{"x"}, Axis{"y"}, {Series{"s", {1, 2}, {1, 2}}}}}};
  try {
    render_svg(f, odd);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("figure fig1: sh failed (exit 2): "), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- the calibration report's parts
// Each builder of plumb/report/calibration_report.hpp gets what its figure or table
// shows; the truth here is hand-made data and hand-computed means.

namespace parts {

using plumb::CheckResult;
using plumb::Evaluation;

CheckResult check(double inc, double set_tf, double set_azi, double dtf_raw, double dtf_corr, double dazi_raw,
                  double dazi_corr) {
  CheckResult r;
  r.inc_deg = inc;
  r.set_tf_deg = set_tf;
  r.set_azi_deg = set_azi;
  r.dtf_raw_deg = dtf_raw;
  r.dazi_raw_deg = dazi_raw;
  plumb::MethodResult m;
  m.dtf_corr_deg = dtf_corr;
  m.dazi_corr_deg = dazi_corr;
  r.methods.push_back(m);
  return r;
}

Evaluation two_bands() {
  Evaluation ev;
  // Band at ~4 deg, two azimuths; band at ~0.5 deg, one azimuth (set as 360 + 45: the same as 45).
  ev.positions = {check(4.0, 200, 45, -0.4, 0.1, 0.8, -0.2), check(4.2, 20, 45, 0.2, -0.05, -0.6, 0.1),
                  check(3.9, 110, 135, 0.3, 0.1, 0.5, 0.25), check(0.5, 300, 405, -1.0, 0.5, 2.0, -1.0),
                  check(0.52, 10, 45, 1.2, 0.3, -3.0, 1.0)};
  plumb::BandStats a, b;
  a.band = "tilt 4";
  a.inc_mean_deg = 4.03;
  a.methods.resize(1);
  a.methods[0].tf_ratio = 2.5;
  b.band = "tilt 1";
  b.inc_mean_deg = 0.51;
  b.methods.resize(1);
  b.methods[0].tf_ratio = 2.75;
  ev.bands = {a, b};
  return ev;
}

TEST(CalibrationReportParts, ToolfaceGainHasOnePanelPerBandSortedBySetToolface) {
  const Figure f = plumb::toolface_gain_figure(two_bands());
  EXPECT_EQ(f.id, "fig6");
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_EQ(f.panels[0].title, "<inc> = 4.03 deg: 2.50x");
  EXPECT_EQ(f.panels[1].title, "<inc> = 0.51 deg: 2.75x");
  EXPECT_EQ(f.panels[0].legend, Legend::below);
  EXPECT_EQ(f.panels[1].legend, Legend::none);  // one legend for the figure
  EXPECT_EQ(f.panels[0].series[0].x, (std::vector<double>{20, 110, 200}));
  EXPECT_EQ(f.panels[0].series[0].y, (std::vector<double>{0.2, 0.3, 0.4}));   // |raw|
  EXPECT_EQ(f.panels[0].series[1].y, (std::vector<double>{0.05, 0.1, 0.1}));  // |corrected|
  EXPECT_EQ(f.panels[1].series[0].x, (std::vector<double>{10, 300}));
}

TEST(CalibrationReportParts, AzimuthGainHasOnePanelPerSetAzimuthWithBandMeans) {
  const Figure f = plumb::azimuth_gain_figure(two_bands());
  EXPECT_EQ(f.id, "fig7");
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_EQ(f.panels[0].title, "azimuth 45 deg");
  EXPECT_EQ(f.panels[1].title, "azimuth 135 deg");
  // Azimuth 45: the ~0.5 deg band (0.5 and 0.52) and the ~4 deg band (4.0 and 4.2), ascending.
  const Series& raw = f.panels[0].series[0];
  const Series& corr = f.panels[0].series[1];
  ASSERT_EQ(raw.x.size(), 2u);
  EXPECT_DOUBLE_EQ(raw.x[0], 0.51);
  EXPECT_DOUBLE_EQ(raw.y[0], 2.5);
  EXPECT_DOUBLE_EQ(corr.y[0], 1.0);
  EXPECT_DOUBLE_EQ(raw.x[1], 4.1);
  EXPECT_DOUBLE_EQ(raw.y[1], 0.7);
  EXPECT_DOUBLE_EQ(corr.y[1], 0.15);
}

/// two_bands() with the noise limit: clean-reading noise per position, the
/// model's expectation per position and per band, the ratios.
Evaluation two_bands_with_limit() {
  Evaluation ev = two_bands();
  ev.has_clean = true;
  const double clean[] = {0.05, -0.02, 0.04, 0.3, -0.2};
  for (std::size_t i = 0; i < ev.positions.size(); ++i) {
    ev.positions[i].dtf_clean_deg = clean[i];
    ev.positions[i].dazi_clean_deg = 2 * clean[i];
    ev.positions[i].tf_limit_model_deg = 0.04;
    ev.positions[i].azi_limit_model_deg = 0.08;
  }
  ev.bands[0].tf_limit_clean = plumb::ErrorStats{0.11 / 3, 0.05};
  ev.bands[0].tf_limit_model_mean = 0.04;
  ev.bands[0].methods[0].tf_to_limit = 2.0;
  ev.bands[1].tf_limit_clean = plumb::ErrorStats{0.25, 0.3};
  ev.bands[1].tf_limit_model_mean = 0.3;
  ev.bands[1].methods[0].tf_to_limit = 1.6;
  return ev;
}

TEST(CalibrationReportParts, ToolfaceGainShowsTheNoiseLimitBesideRawAndCorrected) {
  const Figure f = plumb::toolface_gain_figure(two_bands_with_limit());
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_EQ(f.panels[0].title, "<inc> = 4.03 deg: 2.50x, 2.00x the noise limit");
  ASSERT_EQ(f.panels[0].series.size(), 3u);
  EXPECT_EQ(f.panels[0].series[2].label, "noise limit (clean readings)");
  EXPECT_EQ(f.panels[0].series[2].x, (std::vector<double>{20, 110, 200}));      // sorted by set toolface
  EXPECT_EQ(f.panels[0].series[2].y, (std::vector<double>{0.02, 0.04, 0.05}));  // |clean|
  ASSERT_EQ(f.panels[1].y_marks.size(), 1u);
  EXPECT_DOUBLE_EQ(f.panels[1].y_marks[0].at, 0.3);  // the model's band mean
  // Without a limit: raw and corrected only, the title as before.
  EXPECT_EQ(plumb::toolface_gain_figure(two_bands()).panels[0].series.size(), 2u);
}

TEST(CalibrationReportParts, AzimuthGainAddsTheNoiseLimitsPerBand) {
  const Figure f = plumb::azimuth_gain_figure(two_bands_with_limit());
  const auto& s = f.panels[0].series;  // azimuth 45: bands ~0.5 and ~4 deg
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[2].label, "noise limit (clean readings)");
  EXPECT_EQ(s[3].label, "noise limit (model)");
  ASSERT_EQ(s[2].y.size(), 2u);
  EXPECT_DOUBLE_EQ(s[2].y[0], (0.6 + 0.4) / 2);   // mean |dazi_clean| of the 0.5 and 0.52 deg positions
  EXPECT_DOUBLE_EQ(s[2].y[1], (0.1 + 0.04) / 2);  // of the 4.0 and 4.2 deg positions
  EXPECT_DOUBLE_EQ(s[3].y[1], 0.08);
}

TEST(CalibrationReportParts, BandTableHasTheNoiseLimitColumnsAndADashWhenUnknown) {
  using plumb::evaluated_angles;
  const Table t = plumb::band_table(two_bands_with_limit(), plumb::InterpolationMethod::spline, evaluated_angles[1]);
  const Table azi = plumb::band_table(two_bands_with_limit(), plumb::InterpolationMethod::spline, evaluated_angles[2]);
  const auto col = [](const Table& table, const std::string& name) {
    return static_cast<std::size_t>(std::find(table.header.begin(), table.header.end(), name) - table.header.begin());
  };
  EXPECT_EQ(t.id, "tab-eval-tf");
  ASSERT_LT(col(t, "tf limit clean"), t.header.size());
  ASSERT_LT(col(t, "tf corr/limit"), t.header.size());
  EXPECT_EQ(t.rows[1][col(t, "tf limit clean")], "0.25");
  EXPECT_EQ(t.rows[1][col(t, "tf limit model")], "0.3");
  EXPECT_EQ(t.rows[1][col(t, "tf corr/limit")], "1.60");
  ASSERT_LT(col(azi, "azi corr/limit"), azi.header.size());
  EXPECT_EQ(azi.rows[1][col(azi, "azi corr/limit")], "-");
  const Table bare = plumb::band_table(two_bands(), plumb::InterpolationMethod::spline, evaluated_angles[1]);
  EXPECT_EQ(bare.rows[0][col(bare, "tf limit clean")], "-");
  EXPECT_EQ(bare.rows[0][col(bare, "tf limit model")], "-");
}

TEST(CalibrationReportParts, LimitsTableSaysWhenTheLimitsAreNotKnown) {
  const Table t = plumb::limits_table(std::nullopt);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][1], "not known");
  plumb::MethodLimits l{0.15, 7.07e-3, 0.16414, 0.106, std::nullopt, "crossing", {}};
  const Table k = plumb::limits_table(l);
  ASSERT_EQ(k.rows.size(), 5u);
  EXPECT_EQ(k.rows[2][1], "0.1641 deg");
  EXPECT_EQ(k.rows[3][1], "0.1060 deg");
  EXPECT_EQ(k.rows[4][1], "- (holds up to the reference row)");
}

plumb::ModelRun power_law_run() {
  // sigma_tf = 0.4 / inc: a straight line in log-log, which log-log interpolation reproduces exactly.
  plumb::ModelRun run;
  for (double inc : {0.1, 0.4, 1.6, 6.4}) {
    plumb::ModelRunRow row;
    row.inc_deg = inc;
    row.sigma_tf_deg = 0.4 / inc;
    row.sigma_inc_deg = 7e-3;
    run.rows.push_back(row);
  }
  return run;
}

plumb::ModelOptions paper_noise() {
  plumb::ModelOptions o;
  o.sigma = {1.274e-4, 1.223e-4, 1.211e-4};
  return o;
}

TEST(CalibrationReportParts, NoiseCurvesInterpolateLogLogAndHoldBeyondTheEnds) {
  const plumb::NoiseCurves c = plumb::noise_curves(power_law_run(), paper_noise(), "m.json", "test");
  EXPECT_NEAR(c.sigma_tf_at(0.2), 2.0, 1e-12);
  EXPECT_NEAR(c.sigma_tf_at(3.0), 0.4 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.sigma_tf_at(0.01), 4.0);
  EXPECT_DOUBLE_EQ(c.sigma_tf_at(100.0), 0.0625);
  EXPECT_DOUBLE_EQ(c.mean_sigma_inc_deg, 7e-3);
  // First order, the mean over toolface of sqrt(sx^2 cos^2 + sy^2 sin^2) / sin(theta):
  // between sy / sin(theta) and sx / sin(theta).
  const double per_sigma = 180 / M_PI / std::sin(6.4 * M_PI / 180);
  EXPECT_GT(c.first_order_tf_deg[3], 1.223e-4 * per_sigma);
  EXPECT_LT(c.first_order_tf_deg[3], 1.274e-4 * per_sigma);
  // The exact curve is drawn only where sin(theta)/sigma < 50: below ~0.35 deg.
  EXPECT_EQ(c.exact_inc_deg, (std::vector<double>{0.1}));
}

TEST(CalibrationReportParts, NoiseCurvesRefuseWhatTheFiguresCannotDraw) {
  auto message = [](plumb::ModelRun run) {
    try {
      (void)plumb::noise_curves(run, paper_noise(), "m.json", "test");
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto run = power_law_run();
  run.rows[2].sigma_tf_deg.reset();
  EXPECT_EQ(message(run),
            "m.json: field 'rows[2].sigma_tf_deg': the report draws it on a log axis and needs a number > 0");
  run = power_law_run();
  run.rows[1].inc_deg = 0.05;
  EXPECT_EQ(message(run),
            "m.json: field 'rows[1].inc_deg': 0.05 deg; the report needs inclinations > 0 in increasing order");
  run.rows.resize(1);
  EXPECT_EQ(message(run), "m.json: the model has fewer than two inclinations");
}

TEST(CalibrationReportParts, StandComparisonNeedsTheSweepEntryOfTheStandRows) {
  plumb::NoiseReport noise;
  noise.average = 100;
  noise.period_s = 0.016;
  noise.accel.sweep = {{1, 1000, {1e-3, 1e-3, 1e-3}}, {100, 10, {1.2e-4, 1.2e-4, 1.2e-4}}};
  plumb::StandSpreads stand;
  stand.positions = {{2.0, 90.0, 0.004, 100}};
  stand.row_step_s = 0.016 * 100;  // rows are frames of 100 samples
  const auto c = plumb::compare_stand_spreads(stand, noise, paper_noise(), "n.json");
  EXPECT_EQ(c.rows_average, 100u);
  EXPECT_EQ(c.sigma.x, 1.2e-4);
  ASSERT_EQ(c.model_deg.size(), 1u);
  // The Monte Carlo at 2 deg (10,000 draws, 0.7 % sd) is first order there: sigma / sin(2 deg), 0.197 deg.
  EXPECT_NEAR(c.model_deg[0], 1.2e-4 / std::sin(2 * M_PI / 180) * 180 / M_PI, 0.03 * 0.197);
  stand.row_step_s = 0.016 * 50;
  try {
    (void)plumb::compare_stand_spreads(stand, noise, paper_noise(), "n.json");
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "n.json: the noise sweep has no entry for N = 50");
  }
}

}  // namespace parts

// ---------------------------------------------------------------- the calibration report of a stand
// The whole report built from a simulated stand made by the plumb tool (as a
// lab would run it), against the table JSON read independently (nlohmann)
// and closed forms; and the same table stripped of its model, as an older
// plumb wrote it.

namespace built {

using plumb::test::run_plumb;
using plumb::test::TempDir;

template <class T>
const T* find_block(const Report& r, const std::string& id) {
  for (const auto& s : r.sections)
    for (const auto& b : s.blocks)
      if (const T* x = std::get_if<T>(&b); x && x->id == id) return x;
  return nullptr;
}

std::string paragraphs(const Report& r) {
  std::string out;
  for (const auto& s : r.sections)
    for (const auto& b : s.blocks)
      if (const auto* p = std::get_if<Paragraph>(&b)) out += p->text + "\n";
  return out;
}

class CalibrationReportOfAStand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto step = [](const std::vector<std::string>& args) {
      const auto r = run_plumb(args);
      ASSERT_EQ(r.exit_code, 0) << r.err;
    };
    step({"simulate", "stationary", "--seed", "1", "--duration", "600", "-o", file("stationary.csv")});
    step({"noise", file("stationary.csv"), "--average", std::to_string(plumb::paper::samples_per_frame), "-o",
          file("noise.json")});
    step({"simulate", "stand", "--seed", "2", "-o", file("stand.csv")});
    step({"calibrate", file("stand.csv"), "-o", file("table.json")});
    step({"simulate", "check", "--seed", "3", "-o", file("check.csv")});
    json_ = new nlohmann::json(nlohmann::json::parse(plumb::test::read_file(file("table.json"))));
    nlohmann::json old = *json_;
    old.erase("model");
    old.erase("default_method");
    old["made"].erase("content_sha256");  // an older plumb sealed no table
    old["made"].erase("stand_g_total");
    dir_->write("old.json", old.dump(2));

    plumb::CalibrationReportOptions o;
    o.mc_samples = 400;
    plumb::CalibrationReportFiles files{file("table.json"), file("noise.json"), file("stand.csv"), file("check.csv"),
                                        ""};
    report_ =
        new plumb::CalibrationReport(plumb::build_calibration_report(plumb::load_calibration_report_data(files), o));
    html_ = new std::string(html_document(report_->report));
    files.table_path = file("old.json");
    old_ = new plumb::CalibrationReport(plumb::build_calibration_report(plumb::load_calibration_report_data(files), o));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete json_;
    delete report_;
    delete old_;
    delete html_;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }
  static const Table& table(const std::string& id) {
    const Table* t = find_block<Table>(report_->report, id);
    if (!t) throw std::runtime_error("no table " + id);
    return *t;
  }
  static TempDir* dir_;
  static nlohmann::json* json_;
  static plumb::CalibrationReport *report_, *old_;
  static std::string* html_;
};
TempDir* CalibrationReportOfAStand::dir_ = nullptr;
nlohmann::json* CalibrationReportOfAStand::json_ = nullptr;
plumb::CalibrationReport* CalibrationReportOfAStand::report_ = nullptr;
plumb::CalibrationReport* CalibrationReportOfAStand::old_ = nullptr;
std::string* CalibrationReportOfAStand::html_ = nullptr;

// Every number of the page's text (the figures' SVG aside) is written for
// its precision: no float noise such as "period 0.016000000000076398 s".
TEST_F(CalibrationReportOfAStand, NumbersInTheTextAreWrittenForTheirPrecision) {
  std::string text = *html_;
  for (std::size_t a; (a = text.find("<svg")) != std::string::npos;) text.erase(a, text.find("</svg>", a) + 6 - a);
  const std::regex noisy("[0-9]\\.[0-9]*(0000000|9999999)[0-9]");
  std::smatch m;
  EXPECT_FALSE(std::regex_search(text, m, noisy))
      << m.str() << " in ..."
      << m.prefix().str().substr(m.prefix().str().size() > 200 ? m.prefix().str().size() - 200 : 0);
  EXPECT_NE(paragraphs(report_->report).find("period 0.016 s"), std::string::npos);
}

TEST_F(CalibrationReportOfAStand, TheTableHasAModelAndARecordedDefault) {
  ASSERT_TRUE(json_->contains("model"));
  ASSERT_TRUE(json_->contains("default_method"));
}

TEST_F(CalibrationReportOfAStand, ModelFigureHasOnePanelPerTableRowWithItsNodesAndIsDrawn) {
  const Figure* f = find_block<Figure>(report_->report, "fig-model");
  ASSERT_NE(f, nullptr);
  const auto& rows = (*json_)["rows"];
  ASSERT_EQ(f->panels.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Panel& p = f->panels[i];
    ASSERT_EQ(p.series.size(), 2u) << i;
    EXPECT_EQ(p.series[0].x.size(), rows[i]["nodes"].size()) << i;
    for (std::size_t j = 0; j < rows[i]["nodes"].size(); ++j)
      EXPECT_DOUBLE_EQ(p.series[0].y[j], rows[i]["nodes"][j]["dphi_deg"].get<double>()) << i << " " << j;
    EXPECT_GE(p.series[1].x.size(), 170u) << "the model's curve over toolface";
    EXPECT_NE(p.title.find("tilt " + std::to_string(rows[i]["tilt"].get<long long>())), std::string::npos) << p.title;
  }
  const std::string fig = figure_html(*html_, "fig-model");
  ASSERT_FALSE(fig.empty());
  EXPECT_GE(count(fig.substr(fig.find("<svg")), "<path"), 10u * rows.size());
  EXPECT_NE(fig.find("<figcaption>"), std::string::npos);
}

TEST_F(CalibrationReportOfAStand, ModelCurvePassesThroughTheNodesLessTheirResidual) {
  // At a node the model predicts dphi - r (r: the table's residual after the
  // model); the curve is drawn at the row's mean inclination on a 2-deg grid,
  // so away from the lowest rows (where dphi changes fastest with inclination)
  // it passes within a few percent of P_max.
  const Figure* f = find_block<Figure>(report_->report, "fig-model");
  ASSERT_NE(f, nullptr);
  const plumb::CalibrationTable t = plumb::read_table_file(file("table.json"));
  const auto r = plumb::table_residuals(t, *t.model);
  for (std::size_t i = 0; i + 1 < t.rows.size(); ++i) {
    if (t.rows[i].inc_deg < 0.9) continue;
    const Series& c = f->panels[i].series[1];
    for (std::size_t j = 0; j < t.rows[i].nodes.size(); ++j) {
      const double tf = t.rows[i].nodes[j].tf_deg;
      const auto k = static_cast<std::size_t>(std::upper_bound(c.x.begin(), c.x.end(), tf) - c.x.begin());
      ASSERT_GT(k, 0u);
      ASSERT_LT(k, c.x.size());
      const double a = (tf - c.x[k - 1]) / (c.x[k] - c.x[k - 1]);
      const double curve = c.y[k - 1] + a * (c.y[k] - c.y[k - 1]);
      EXPECT_NEAR(curve, t.rows[i].nodes[j].dphi_deg - r[i][j], 0.03 * t.rows[i].p_max_deg) << i << " " << j;
    }
  }
  // The reference row's panel: its nodes are 0 and its curve, the row's own
  // error, is as large as the model says (max over toolface).
  const Series& ref = f->panels.back().series[1];
  double max_abs = 0;
  for (double v : ref.y) max_abs = std::max(max_abs, std::abs(v));
  EXPECT_NEAR(max_abs, t.model->max_error_rad(t.reference_inc_deg * M_PI / 180) * 180 / M_PI, 2e-3);
}

TEST_F(CalibrationReportOfAStand, ModelRowsTableHasEveryRowWithTheStoredResidualAndGate) {
  const Table& t = table("tab-model-rows");
  const auto& rows = (*json_)["model"]["rows"];
  ASSERT_EQ(t.rows.size(), rows.size());
  ASSERT_EQ(t.rows.size(), (*json_)["rows"].size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(std::stod(t.rows[i][3]), rows[i]["residual_rms_deg"].get<double>(),
                1e-3 * rows[i]["residual_rms_deg"].get<double>() + 1e-12)
        << i;
    EXPECT_EQ(t.rows[i][6].rfind("0", 0) == 0, rows[i]["gate"].get<double>() == 0) << i;
  }
}

TEST_F(CalibrationReportOfAStand, ParameterTableHoldsTheTablesD0MuAndBWithTheirUncertainties) {
  const Table& t = table("tab-model-params");
  const auto& m = (*json_)["model"];
  ASSERT_EQ(t.rows.size(), 6u);
  const double ref = (*json_)["made"]["reference_inc_deg"].get<double>() * M_PI / 180;
  for (int k = 0; k < 2; ++k) {
    const double d0 = m["d0"][k].get<double>();
    const double sd = std::sqrt(m["covariance"][k][k].get<double>());
    EXPECT_NEAR(std::stod(t.rows[k][1]), d0, 1e-4 * std::abs(d0)) << k;
    EXPECT_NEAR(std::stod(t.rows[k][2]), sd, 1e-2 * sd) << k;
    // The first harmonic an offset d makes at the reference inclination: d / sin(theta) rad.
    EXPECT_NEAR(std::stod(t.rows[k][3]), d0 / std::sin(ref) * 180 / M_PI,
                1e-4 + 1e-4 * std::abs(d0 / std::sin(ref) * 180 / M_PI))
        << k;
    const double mu = m["mu_rad"][k].get<double>();
    if (m["tilt_fitted"].get<bool>()) {
      EXPECT_NEAR(std::stod(t.rows[2 + k][1]), mu, 1e-4 * std::abs(mu)) << k;
    } else {
      EXPECT_EQ(t.rows[2 + k][1], "0 (not kept)");
    }
    EXPECT_NEAR(std::stod(t.rows[4 + k][1]), d0 - mu, 1e-4 * std::abs(d0 - mu) + 1e-12) << k;
  }
}

TEST_F(CalibrationReportOfAStand, FitTableSaysDofWeightingTiltAndTheReferenceRowsError) {
  const Table& t = table("tab-model-fit");
  const auto& m = (*json_)["model"];
  std::map<std::string, std::string> v;
  for (const auto& row : t.rows) v[row[0]] = row[1];
  EXPECT_EQ(v.at("nodes fitted, degrees of freedom"),
            fmt::format("{}, {}", m["nodes"].get<std::size_t>(), m["dof"].get<std::size_t>()));
  EXPECT_EQ(v.at("weighting"), m["weighting"].get<std::string>());
  EXPECT_EQ(v.at("tilt mu").rfind(m["tilt_fitted"].get<bool>() ? "kept" : "not", 0), 0u) << v.at("tilt mu");
  const plumb::CalibrationTable table_ = plumb::read_table_file(file("table.json"));
  const auto e = plumb::reference_row_error(table_, *table_.model);
  EXPECT_GT(e.mean_deg, 0);
  EXPECT_LT(e.mean_deg, e.max_deg);
  // A first harmonic a sin(tf + c) has mean |.| = 2 a / pi over toolface.
  EXPECT_NEAR(e.mean_deg, 2 / M_PI * e.max_deg, 0.03 * e.max_deg);
}

TEST_F(CalibrationReportOfAStand, CrossValidationListsEveryMethodAndTheModelAloneAndTheRecordedDefault) {
  const Table& t = table("tab-cv");
  const auto& d = (*json_)["default_method"];
  std::vector<std::string> names;
  std::string marked;
  for (const auto& row : t.rows) {
    names.push_back(row[0]);
    if (row.back() == "yes") marked = row[0];
  }
  EXPECT_EQ(names, (std::vector<std::string>{"spline", "triangulation", "linear", "model", "model alone"}));
  EXPECT_EQ(marked, d["method"].get<std::string>());
  // The scores are calibrate's (recorded in the table): the report and calibrate agree.
  for (const auto& s : d["scores"]) {
    const std::string name = s["method"] == "model_only" ? "model alone" : s["method"].get<std::string>();
    const auto row = std::find_if(t.rows.begin(), t.rows.end(), [&](const auto& r) { return r[0] == name; });
    ASSERT_NE(row, t.rows.end()) << name;
    EXPECT_NEAR(std::stod((*row)[1]), s["roll_out_rms_deg"].get<double>(), 1e-3 * s["roll_out_rms_deg"].get<double>());
    EXPECT_NEAR(std::stod((*row)[5]), s["score_deg"].get<double>(), 1e-3 * s["score_deg"].get<double>());
  }
  EXPECT_NE(paragraphs(report_->report)
                .find("Default method recorded by calibrate: " + d["method"].get<std::string>() + ". " +
                      d["reason"].get<std::string>()),
            std::string::npos);
}

TEST_F(CalibrationReportOfAStand, FiguresUseTheRecordedDefaultAndEveryMethodIsComparedToTheNoiseLimit) {
  const std::string def = (*json_)["default_method"]["method"].get<std::string>();
  EXPECT_EQ(plumb::method_name(report_->method), def);
  const auto& ev = report_->evaluation;
  ASSERT_EQ(ev.methods.size(), 4u);
  EXPECT_EQ(ev.methods.front(), def);
  for (const plumb::EvaluatedAngle& angle : plumb::evaluated_angles) {
    SCOPED_TRACE(angle.name);
    const Table& t = table(std::string("tab-methods-") + angle.prefix);
    EXPECT_EQ(t.rows.size(), ev.bands.size());
    for (const char* m : {"spline", "triangulation", "linear", "model"}) {
      const std::string h = m == def ? std::string(m) + " (default)" : std::string(m);
      EXPECT_NE(std::find(t.header.begin(), t.header.end(), h), t.header.end()) << h;
    }
    // Every method's corrected mean over the clean-reading limit, as the evaluation gives it.
    for (std::size_t i = 0; i < ev.bands.size(); ++i)
      for (std::size_t k = 0; k < ev.methods.size(); ++k) {
        const auto& mb = ev.bands[i].methods[k];
        ASSERT_TRUE(mb.*angle.to_limit);
        EXPECT_EQ(t.rows[i][5 + 2 * k], fmt::format("{:.2f}", *(mb.*angle.to_limit)));
      }
  }
  const std::string fig = figure_html(*html_, "fig-methods");
  ASSERT_FALSE(fig.empty());
  EXPECT_GE(count(fig.substr(fig.find("<svg")), "<path"), 10u);
  EXPECT_NE(fig.find(def + " (default)"), std::string::npos);
}

TEST_F(CalibrationReportOfAStand, ATableWithoutAModelSaysSoAndStillMakesAReport) {
  const Report& r = old_->report;
  EXPECT_NE(paragraphs(r).find("No model in this table"), std::string::npos);
  EXPECT_EQ(find_block<Figure>(r, "fig-model"), nullptr);
  EXPECT_EQ(find_block<Table>(r, "tab-model-params"), nullptr);
  EXPECT_EQ(find_block<Table>(r, "tab-model-rows"), nullptr);
  EXPECT_NE(find_block<Table>(r, "tab-cv"), nullptr);
  EXPECT_NE(paragraphs(r).find("This table records no default method"), std::string::npos);
  // Without a recorded default the report corrects as correct does: spline.
  EXPECT_EQ(old_->method, plumb::InterpolationMethod::spline);
  EXPECT_EQ(old_->evaluation.methods.front(), "spline");
  EXPECT_NE(find_block<Figure>(r, "fig6"), nullptr);
}

// A stand and a check file whose columns a vendor named Ax..Az, Mx..Mz (Ay
// the negative of gy): calibrate --axes builds the same table rows from
// them, report --axes makes the same figures and tables as from the files
// plumb wrote, and report without --axes names the column it misses.

/// `csv` with its header's columns renamed by `names` and the values of the
/// columns in `negated` (new names) negated as text; comment lines kept.
std::string remapped(const std::string& csv, const std::map<std::string, std::string>& names,
                     const std::set<std::string>& negated) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> flip;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string f; std::getline(cells, f, ',');) fields.push_back(f);
    if (flip.empty()) {
      for (auto& f : fields) {
        if (const auto it = names.find(f); it != names.end()) f = it->second;
        flip.push_back(negated.count(f) > 0);
      }
    } else {
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (flip.at(i)) fields[i] = fields[i][0] == '-' ? fields[i].substr(1) : "-" + fields[i];
    }
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
    out += "\n";
  }
  return out;
}

/// The first line of `csv` that is no comment.
std::string header(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line) && line.starts_with("#")) {
  }
  return line;
}

/// The report's figures and tables as text, each file name replaced by its
/// base name (the two reports read files of one name in two directories).
std::string figures_and_tables(const Report& r, const std::vector<std::string>& dirs) {
  std::ostringstream out;
  out.precision(17);
  const auto numbers = [&](const std::vector<double>& v) {
    for (double x : v) out << x << ' ';
    out << '\n';
  };
  for (const auto& s : r.sections)
    for (const auto& b : s.blocks) {
      if (const auto* f = std::get_if<Figure>(&b)) {
        out << "figure " << f->id << ": " << f->title << "\n" << f->caption << "\n";
        for (const auto& p : f->panels)
          for (const auto& series : p.series) {
            out << p.title << " / " << series.label << "\n";
            numbers(series.x);
            numbers(series.y);
          }
      } else if (const auto* f = std::get_if<SurfaceFigure>(&b)) {
        out << "surface " << f->id << "\n";
        numbers(f->x);
        numbers(f->y);
        for (const auto& row : f->z) numbers(row);
        numbers(f->node_x);
        numbers(f->node_y);
      } else if (const auto* t = std::get_if<Table>(&b)) {
        out << "table " << t->id << "\n";
        for (const auto& row : t->rows) {
          for (const auto& cell : row) out << cell << " | ";
          out << "\n";
        }
      }
    }
  std::string text = out.str();
  for (const auto& dir : dirs)
    for (auto pos = text.find(dir); pos != std::string::npos; pos = text.find(dir)) text.erase(pos, dir.size());
  return text;
}

TEST_F(CalibrationReportOfAStand, AnAxisMappedStandAndCheckGiveTheSameReportWithAxes) {
  const std::map<std::string, std::string> names = {{"gx", "Ax"},
                                                    {"gy", "Ay"},
                                                    {"gz", "Az"},
                                                    {"bx", "Mx"},
                                                    {"by", "My"},
                                                    {"bz", "Mz"},
                                                    {"gx_clean", "Ax_clean"},
                                                    {"gy_clean", "Ay_clean"},
                                                    {"gz_clean", "Az_clean"},
                                                    {"bx_clean", "Mx_clean"},
                                                    {"by_clean", "My_clean"},
                                                    {"bz_clean", "Mz_clean"}};
  const std::string axes = "gx=Ax,gy=-Ay,gz=Az,bx=Mx,by=My,bz=Mz";
  TempDir mapped;
  const std::string stand =
      mapped.write("stand.csv", remapped(plumb::test::read_file(file("stand.csv")), names, {"Ay"}));
  const std::string check =
      mapped.write("check.csv", remapped(plumb::test::read_file(file("check.csv")), names, {"Ay", "Ay_clean"}));
  EXPECT_EQ(header(plumb::test::read_file(check)),
            "station,tilt,roll,t,Ax,Ay,Az,Mx,My,Mz,set_inc,set_tf,set_azi,Ax_clean,Ay_clean,Az_clean,Mx_clean,My_clean,"
            "Mz_clean");
  const std::string table = mapped.file("table.json");
  const auto cal = run_plumb({"calibrate", stand, "--axes", axes, "-o", table});
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  // The same stand read through the mapping: the same rows.
  EXPECT_EQ(nlohmann::json::parse(plumb::test::read_file(table))["rows"], (*json_)["rows"]);

  const std::string html = mapped.file("report.html");
  const auto with = run_plumb(
      {"report", table, "--noise", file("noise.json"), "--stand", stand, "--check", check, "--axes", axes, "-o", html});
  EXPECT_EQ(with.exit_code, 0) << with.err;
  EXPECT_TRUE(std::filesystem::exists(html));
  // The header follows the simulator's comment lines.
  std::size_t header_line = 1;
  std::istringstream lines(plumb::test::read_file(stand));
  for (std::string line; std::getline(lines, line) && line.starts_with("#");) ++header_line;
  ASSERT_EQ(header(plumb::test::read_file(stand)), "station,tilt,roll,t,Ax,Ay,Az,Mx,My,Mz,set_inc,set_tf,set_azi");
  const auto without = run_plumb({"report", table, "--noise", file("noise.json"), "--stand", stand, "--check", check,
                                  "-o", mapped.file("unmapped.html")});
  EXPECT_EQ(without.exit_code, 1);
  EXPECT_EQ(without.err,
            "plumb: error: " + stand + ":" + std::to_string(header_line) + ": missing required column 'gx'\n");
  EXPECT_FALSE(std::filesystem::exists(mapped.file("unmapped.html")));

  plumb::CalibrationReportOptions o;
  o.mc_samples = 400;
  plumb::CalibrationReportFiles files{table, file("noise.json"), stand, check, ""};
  files.axes = plumb::AxisMap::parse(axes);
  const auto rep = plumb::build_calibration_report(plumb::load_calibration_report_data(files), o);
  const std::vector<std::string> dirs = {dir_->path().string() + "/", mapped.path().string() + "/"};
  const std::string expected = figures_and_tables(report_->report, dirs);
  EXPECT_NE(expected.find("figure fig3"), std::string::npos);
  EXPECT_NE(expected.find("figure fig6"), std::string::npos);
  EXPECT_EQ(figures_and_tables(rep.report, dirs), expected);
}

}  // namespace built

}  // namespace
