// report_svg.cpp - a figure's SVG (see plumb/report/report.hpp): gnuplot run as a
// child process (src/report/process.hpp) on the script of report_gnuplot.cpp, its
// SVG then made fit to inline into one page: the XML prolog goes, its ids
// get a per-figure prefix (every gnuplot SVG defines the same ids, e.g.
// gpPt0), the size and the title are set.
#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <set>

#include <plumb/core/error.hpp>
#include <plumb/report/report.hpp>

#include "report/process.hpp"
#include "report/report_detail.hpp"

namespace plumb::report {

namespace {

/// Runs `gnuplot -d` (no user init file) on `script` and returns its standard
/// output. Anything on its standard error is an error too: a warning such as
/// "empty y range" means the figure is not what the data say.
std::string run_gnuplot(const std::string& script, const RenderOptions& options, const std::string& who) {
  ProcessResult r;
  try {
    r = run_process({options.gnuplot, "-d"}, script);
  } catch (const ProcessError& e) {
    if (e.error_number() == ENOENT)
      throw DataError(who, 0, fmt::format("{} not found: install gnuplot-nox (or put it on PATH)", options.gnuplot));
    throw DataError(who, 0, fmt::format("cannot run {}: {}", options.gnuplot, e.message()));
  }
  std::string message = r.err;
  while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) message.pop_back();
  std::size_t start = message.find_first_not_of(" \t\r\n");
  message = start == std::string::npos ? "" : message.substr(start);
  for (auto& ch : message)
    if (ch == '\n') ch = ' ';
  if (r.exit_code != 0)
    throw DataError(
        who, 0,
        fmt::format("{} failed (exit {}){}{}", options.gnuplot, r.exit_code, message.empty() ? "" : ": ", message));
  if (!message.empty()) throw DataError(who, 0, fmt::format("{} warned: {}", options.gnuplot, message));
  return r.out;
}

bool starts_with_at(std::string_view s, std::size_t i, std::string_view what) {
  return s.size() >= i + what.size() && s.substr(i, what.size()) == what;
}

}  // namespace

namespace detail {

std::string inline_svg(std::string_view svg, const std::string& prefix, int width_px, int height_px,
                       const std::string& title, const std::string& who) {
  const auto begin = svg.find("<svg");
  const auto end = svg.rfind("</svg>");
  if (begin == std::string_view::npos || end == std::string_view::npos || end < begin)
    throw DataError(who, 0, "gnuplot produced no SVG");
  svg = svg.substr(begin, end + 6 - begin);

  std::string out;
  out.reserve(svg.size() + svg.size() / 16);
  bool in_tag = false;
  std::set<std::string> ids;  // gnuplot repeats some ids (a key drawn twice): number the repeats
  for (std::size_t i = 0; i < svg.size(); ++i) {
    const char c = svg[i];
    if (c == '<')
      in_tag = true;
    else if (c == '>')
      in_tag = false;
    out += c;
    if (!in_tag) continue;
    if ((c == ' ' || c == '\t' || c == '\n') &&
        (starts_with_at(svg, i + 1, "id='") || starts_with_at(svg, i + 1, "id=\""))) {
      const char quote = svg[i + 4];
      const auto close = svg.find(quote, i + 5);
      if (close == std::string_view::npos) throw DataError(who, 0, "gnuplot produced a malformed SVG");
      const std::string id(svg.substr(i + 5, close - i - 5));
      std::string unique = id;
      for (int k = 2; !ids.insert(unique).second; ++k) unique = fmt::format("{}-{}", id, k);
      out.append(svg.substr(i + 1, 4));
      out += prefix + unique;
      i = close - 1;
    } else if (starts_with_at(svg, i + 1, "href='#") || starts_with_at(svg, i + 1, "href=\"#")) {
      out.append(svg.substr(i + 1, 7));
      out += prefix;
      i += 7;
    } else if (starts_with_at(svg, i + 1, "url(#")) {
      out.append(svg.substr(i + 1, 5));
      out += prefix;
      i += 5;
    }
  }
  // Title (accessible name, tooltip) instead of "Gnuplot"; no desc.
  const std::string gp_title = "<title>Gnuplot</title>";
  if (auto t = out.find(gp_title); t != std::string::npos)
    out.replace(t, gp_title.size(), "<title>" + escape_html(title) + "</title>");
  if (auto d0 = out.find("<desc>"); d0 != std::string::npos)
    if (auto d1 = out.find("</desc>", d0); d1 != std::string::npos) out.erase(d0, d1 + 7 - d0);
  out.insert(4, fmt::format(" class=\"plot\" width=\"{}\" height=\"{}\" role=\"img\"", width_px, height_px));
  return out;
}

}  // namespace detail

std::string render_svg(const Figure& figure, const RenderOptions& options) {
  const std::string script = gnuplot_script(figure);
  const std::string who = detail::where(figure.id);
  return detail::inline_svg(run_gnuplot(script, options, who), figure.id + "-", figure.width_px,
                            detail::figure_height(figure), figure.title, who);
}

std::string render_svg(const SurfaceFigure& figure, const RenderOptions& options) {
  const std::string script = gnuplot_script(figure);
  const std::string who = detail::where(figure.id);
  return detail::inline_svg(run_gnuplot(script, options, who), figure.id + "-", figure.width_px, figure.height_px,
                            figure.title, who);
}

}  // namespace plumb::report
