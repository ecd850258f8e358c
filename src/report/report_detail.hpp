// Internal: what the report's three parts share (plumb/report/report.hpp is the
// interface). report_gnuplot.cpp writes the scripts and checks the figures,
// report_svg.cpp runs gnuplot and inlines its SVG, report_html.cpp writes
// the page.
#pragma once

#include <string>
#include <string_view>

#include <plumb/report/report.hpp>

namespace plumb::report::detail {

/// [A-Za-z][A-Za-z0-9_-]*: an id that is an HTML anchor and an SVG id prefix.
bool valid_id(const std::string& id);
/// "figure ID": how errors name a figure.
std::string where(const std::string& id);

/// DataError naming the figure when its data cannot be drawn as given
/// (sizes that disagree, values that are not finite, <= 0 on a log axis, ...).
void validate_figure(const Figure& figure);
void validate_surface(const SurfaceFigure& figure);
/// The SVG height of a figure: its own, or 430 px for one row of panels and
/// 300 px per row otherwise.
int figure_height(const Figure& figure);

/// Makes gnuplot's SVG fit to inline: drops the prolog, prefixes every id and
/// local reference inside tags with `prefix`, sets the size, titles it.
/// DataError naming `who` when there is no SVG in `svg`.
std::string inline_svg(std::string_view svg, const std::string& prefix, int width_px, int height_px,
                       const std::string& title, const std::string& who);

}  // namespace plumb::report::detail
