// tests/report_fixture.hpp - a synthetic calibration report with the seven
// figures of the paper (docs/report.md), built from closed forms (not from plumb's method code),
// for the renderer's unit test and its browser test.
//   Fig. 1: sigma_tf = sigma / sin(inc) (first-order propagation), log-log;
//   Fig. 2: sigma_inc flat at the paper's <sigma_theta> (7.07e-3 deg), log x;
//   Fig. 3: "measured" = model * (1 + small ripple), points against y = x;
//   Fig. 4: P_max(inc) = 0.05 / inc^0.5 + 0.02 against 4 sigma_tf, theta_min marked (log x, x_mark);
//   Fig. 5: dphi(inc, tf) = 0.3 sin(tf) / sqrt(inc) surface with the paper's 7 x 12 stand nodes;
//   Fig. 6: |dphi| raw vs corrected per band, six panels of bars;
//   Fig. 7: |dalpha| raw vs corrected per band and azimuth, four panels.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <plumb/core/paper.hpp>
#include <plumb/report/report.hpp>

namespace plumb::test {

inline std::vector<double> geometric(double from, double to, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(from * std::pow(to / from, static_cast<double>(i) / (n - 1)));
  return v;
}

/// `scale` multiplies every data value, so two reports built with different
/// scales differ in their figures' numbers.
inline report::Report synthetic_report(double scale = 1.0) {
  using namespace plumb::report;
  constexpr double kPi = std::numbers::pi;
  constexpr double kSigma = paper::sigma_mean;  // normalized units
  const double deg = 180.0 / kPi;
  const std::vector<double> inc = geometric(0.05, 20.0, 60);

  Report r;
  r.title = "Calibration report: synthetic tool <S/N 0042> & friends";
  r.subtitle = "Rendered by the report test from closed forms";
  r.facts = {{"θ_lim", fmt::format("{} deg", paper::inc_lim_deg)},
             {"θ_min", fmt::format("{} deg", paper::inc_min_deg)},
             {"gain 0.2–1 deg", "2.1×"},
             {"note", "a<b & c>d"}};
  r.footer = "plumb report test";

  Series analytic{"first order σ/sin θ", {}, {}, Style::lines};
  Series mc{"Monte Carlo", {}, {}, Style::points};
  Series flat{"Monte Carlo", {}, {}, Style::linespoints};
  for (double i : inc) {
    const double s_tf = scale * kSigma / std::sin(i / deg) * deg;
    analytic.x.push_back(i);
    analytic.y.push_back(s_tf);
    mc.x.push_back(i);
    mc.y.push_back(s_tf * (1.0 + 0.03 * std::sin(7 * i)));
    flat.x.push_back(i);
    flat.y.push_back(scale * paper::mean_sigma_inc_deg * (1.0 + 0.01 * std::cos(5 * i)));
  }

  Figure f1{"fig1",
            "Model σ_tf versus inclination",
            fmt::format("Averaged over toolface; {} draws per point.", paper::model_draws),
            {},
            1};
  f1.panels.push_back(Panel{"", Axis{"inclination θ (deg)", true}, Axis{"σ_tf (deg)", true}, {analytic, mc}});
  f1.panels[0].legend = Legend::top_right;

  Figure f2{"fig2",
            "Model σ_inc versus inclination",
            fmt::format("Flat, as the paper finds ({} deg).", paper::mean_sigma_inc_deg),
            {},
            1};
  f2.panels.push_back(Panel{"", Axis{"inclination θ (deg)", true}, Axis{"σ_inc (deg)"}, {flat}});
  f2.panels[0].y_marks.push_back(
      Mark{scale * paper::mean_sigma_inc_deg, fmt::format("paper: {} deg", paper::mean_sigma_inc_deg)});

  Series measured{"measured <&> stand", {}, {}, Style::points};
  Series diagonal{"model = measured", {}, {}, Style::lines};
  for (std::size_t k = 0; k < inc.size(); k += 6) {
    measured.x.push_back(mc.y[k]);
    measured.y.push_back(mc.y[k] * (1.0 + 0.08 * std::sin(3.0 * static_cast<double>(k))));
  }
  diagonal.x = {mc.y.back(), mc.y.front()};
  diagonal.y = diagonal.x;
  Figure f3{"fig3", "Model versus measured σ_tf", "Each point is one (θ, φ) position.", {}, 1};
  f3.panels.push_back(
      Panel{"", Axis{"model σ_tf (deg)", true}, Axis{"measured σ_tf (deg)", true}, {measured, diagonal}});
  f3.panels[0].legend = Legend::top_left;

  Series pmax{"P_max (stand)", {}, {}, Style::linespoints};
  Series four{"4 σ_tf (model)", {}, {}, Style::lines};
  for (double i : paper::stand_incs_deg) {
    pmax.x.push_back(i);
    pmax.y.push_back(scale * (0.05 / std::sqrt(i) + 0.02));
  }
  for (double i : inc) {
    four.x.push_back(i);
    four.y.push_back(4 * scale * kSigma / std::sin(i / deg) * deg);
  }
  Figure f4{"fig4", "P_max versus 4 σ_tf", "The correction is meaningful where P_max ≥ 4 σ_tf.", {}, 1};
  f4.panels.push_back(Panel{"", Axis{"inclination θ (deg)", true}, Axis{"toolface error (deg)", true}, {pmax, four}});
  f4.panels[0].x_marks.push_back(Mark{paper::inc_min_deg, fmt::format("θ_min = {} deg", paper::inc_min_deg)});

  SurfaceFigure f5;
  f5.id = "fig5";
  f5.title = "Table surface Δφ(θ, φ), modified Akima";
  f5.caption = "Colour: Δφ; lines: contours; dots: table nodes.";
  f5.x_axis = Axis{"toolface φ (deg)", false, {}, {}, 45.0};
  f5.y_axis = Axis{"inclination θ (deg)",
                   true,
                   {},
                   {},
                   {},
                   std::vector<double>(paper::stand_incs_deg.begin(), paper::stand_incs_deg.end())};
  f5.z_label = "Δφ (deg)";
  for (int k = 0; k <= 72; ++k) f5.x.push_back(5.0 * k);
  f5.y = geometric(paper::stand_incs_deg.front(), paper::stand_incs_deg.back(), 40);
  for (double y : f5.y) {
    std::vector<double> row;
    for (double x : f5.x) row.push_back(scale * 0.3 * std::sin(x / deg) / std::sqrt(y));
    f5.z.push_back(row);
  }
  for (double y : paper::stand_incs_deg)
    for (int j = 0; j < paper::stand_rolls; ++j) {
      f5.node_x.push_back(paper::roll_step_deg * j);
      f5.node_y.push_back(y);
    }

  const std::vector<double> bands(paper::check_incs_deg.begin(), paper::check_incs_deg.end());
  Figure f6{"fig6", "Toolface error raw and corrected per band", "Mean |Δφ| over the check positions.", {}, 3};
  for (double band : bands) {
    Series raw{"raw", {}, {}, Style::bars}, corr{"corrected", {}, {}, Style::bars};
    for (int j = 0; j < 12; ++j) {
      const double tf = 15.0 + 30.0 * j;
      raw.x.push_back(tf);
      raw.y.push_back(scale * (0.05 + 0.3 * std::abs(std::sin(tf / deg)) / std::sqrt(band)));
      corr.x.push_back(tf);
      corr.y.push_back(raw.y.back() * 0.45);
    }
    Panel p{"⟨θ⟩ = " + std::to_string(band).substr(0, 4) + " deg",
            Axis{"set toolface (deg)", false, 0.0, 360.0, 90.0},
            Axis{"|Δφ| (deg)"},
            {raw, corr}};
    f6.panels.push_back(p);
  }

  Figure f7{"fig7", "Azimuth error raw and corrected per band and azimuth", "Mean |Δα| per band.", {}, 2};
  for (double azi : paper::check_azimuths_deg) {
    Series raw{"raw", {}, {}, Style::linespoints}, corr{"corrected", {}, {}, Style::linespoints};
    for (double band : bands) {
      raw.x.push_back(band);
      raw.y.push_back(scale * (0.1 + 0.4 / band) * (1 + 0.1 * std::sin(azi / deg)));
      corr.x.push_back(band);
      corr.y.push_back(raw.y.back() * (band > 6 ? 0.95 : 0.5));
    }
    f7.panels.push_back(Panel{"azimuth " + std::to_string(static_cast<int>(azi)) + " deg",
                              Axis{"inclination θ (deg)", true},
                              Axis{"|Δα| (deg)", true},
                              {raw, corr}});
  }

  Table noise{"tab1", "Noise of the primary converters", {"axis", "mean", "σ", "A-D normal?"}, {}, ""};
  noise.rows = {
      {"x", "1.0e-6", "1.274e-4", "yes"}, {"y", "-2.0e-6", "1.223e-4", "yes"}, {"z <&>", "3e-7", "1.211e-4", "yes"}};
  noise.note = fmt::format("After averaging {} samples; normalized units.", paper::samples_per_frame);

  r.sections.push_back(
      Section{"Noise",
              {Paragraph{"Stationary record, 2 h.\n\nSecond paragraph with <tags> & ampersands."}, noise, f1, f2, f3}});
  r.sections.push_back(
      Section{"Calibration table and limits", {f4, f5, Code{"plumb limits table.json --noise n.json"}}});
  r.sections.push_back(Section{"Check", {f6, f7}});
  return r;
}

}  // namespace plumb::test
