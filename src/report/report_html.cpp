// report_html.cpp - the report as one HTML5 page (see plumb/report/report.hpp):
// inline CSS, figures and tables numbered in order, a table of contents, the
// figures' SVG from report_svg.cpp; every text HTML-escaped.
#include <fmt/format.h>

#include <algorithm>

#include <set>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/core/version.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/report/report.hpp>

#include "io/output_file.hpp"
#include "report/report_detail.hpp"

namespace plumb::report {

std::string escape_html(std::string_view text) {
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        s += "&amp;";
        break;
      case '<':
        s += "&lt;";
        break;
      case '>':
        s += "&gt;";
        break;
      case '"':
        s += "&quot;";
        break;
      case '\'':
        s += "&#39;";
        break;
      default:
        // A control character other than a blank or a line break is no
        // character of an HTML or SVG document: shown as \xNN.
        if ((static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
          s += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
        else
          s += c;
    }
  }
  return s;
}

namespace {

constexpr const char* kStyle = R"css(
:root { color-scheme: light; }
* { box-sizing: border-box; }
body { margin: 0 auto; max-width: 52rem; padding: 1.5rem 1.25rem 3rem; color: #1a1a1a; background: #fff;
  font: 16px/1.5 "DejaVu Sans", "Liberation Sans", Helvetica, Arial, sans-serif; }
h1 { font-size: 1.7rem; line-height: 1.25; margin: 0 0 .25rem; }
h2 { font-size: 1.3rem; margin: 2.2rem 0 .6rem; padding-bottom: .2rem; border-bottom: 1px solid #ccc; }
.subtitle { margin: 0 0 1rem; color: #444; }
.facts dl { display: grid; grid-template-columns: repeat(auto-fill, minmax(11rem, 1fr)); gap: .6rem; margin: 0; }
.facts dl > div { border: 1px solid #ccc; border-radius: 4px; padding: .45rem .65rem; break-inside: avoid; }
.facts dt { font-size: .8rem; color: #555; }
.facts dd { margin: 0; font-size: 1.15rem; font-weight: 600; font-variant-numeric: tabular-nums; }
nav.toc ol { padding-left: 1.4rem; margin: .3rem 0; }
nav.toc ul { padding-left: 1.2rem; margin: .1rem 0 .3rem; list-style: none; font-size: .92rem; }
nav.toc a { color: #0b4f8a; text-decoration: none; }
nav.toc a:hover { text-decoration: underline; }
figure { margin: 1.4rem 0; break-inside: avoid; page-break-inside: avoid; }
figure svg.plot { display: block; width: 100%; max-width: 100%; height: auto; border: 1px solid #e3e3e3; }
figcaption, table caption { font-size: .92rem; color: #333; margin-top: .4rem; text-align: left; }
.label { font-weight: 700; }
.table-wrap { overflow-x: auto; margin: 1.4rem 0 .3rem; break-inside: avoid; }
table { border-collapse: collapse; font-size: .88rem; font-variant-numeric: tabular-nums; }
table caption { caption-side: top; margin: 0 0 .35rem; }
th, td { border: 1px solid #bbb; padding: .22rem .5rem; vertical-align: top; }
th { background: #f1f1f1; text-align: left; }
td.num { text-align: right; white-space: nowrap; }
p.note { font-size: .85rem; color: #444; margin: .2rem 0 1.2rem; }
pre { background: #f6f6f6; border: 1px solid #ddd; padding: .6rem .8rem; overflow-x: auto; font-size: .85rem; }
section.certificate { border: 2px solid #1a1a1a; padding: 1rem 1.25rem; margin-bottom: 2rem; }
section.certificate h1 { font-size: 1.5rem; }
section.certificate .verdict { font-size: 1.2rem; font-weight: 700; }
section.certificate td { overflow-wrap: anywhere; }
table.signature { width: 100%; }
table.signature td { height: 3.2rem; }
footer { margin-top: 3rem; padding-top: .5rem; border-top: 1px solid #ccc; font-size: .8rem; color: #555; }
@media print {
  @page { size: A4; margin: 12mm; }
  body { max-width: none; padding: 0; font-size: 11pt; }
  section.certificate { break-after: page; border: none; padding: 0; margin: 0; font-size: 8.5pt; }
  section.certificate h1 { margin-top: 0; }
  section.certificate .table-wrap { margin: .6rem 0 .2rem; }
  section.certificate table { width: 100%; font-size: 7.5pt; }
  section.certificate th, section.certificate td { padding: .1rem .3rem; overflow-wrap: anywhere; }
  section.certificate p.note { font-size: 7.5pt; margin: .1rem 0 .4rem; }
  section.certificate h1 { font-size: 16pt; }
  table.signature td { height: 2rem; }
  nav.toc { break-after: page; }
  nav.toc a { color: inherit; }
  h2 { break-after: avoid; }
  figure svg.plot { border: none; }
  pre { white-space: pre-wrap; }
}
)css";

/// "Fig. 1." / "Table 1." numbering and the ids a report uses, in order.
struct Numbering {
  std::vector<std::string> section_ids;
  std::vector<int> block_number;  // flat over all blocks: figure or table number, 0 otherwise
};

std::string block_id(const Block& b) {
  if (auto* f = std::get_if<Figure>(&b)) return f->id;
  if (auto* f = std::get_if<SurfaceFigure>(&b)) return f->id;
  if (auto* t = std::get_if<Table>(&b)) return t->id;
  return {};
}

std::string block_title(const Block& b) {
  if (auto* f = std::get_if<Figure>(&b)) return f->title;
  if (auto* f = std::get_if<SurfaceFigure>(&b)) return f->title;
  if (auto* t = std::get_if<Table>(&b)) return t->title;
  return {};
}

bool is_figure(const Block& b) { return std::holds_alternative<Figure>(b) || std::holds_alternative<SurfaceFigure>(b); }

Numbering number_blocks(const Report& report, const std::string& who) {
  Numbering n;
  std::set<std::string> ids;
  int figures = 0, tables = 0;
  for (std::size_t i = 0; i < report.sections.size(); ++i) {
    n.section_ids.push_back(fmt::format("sec{}", i + 1));
    ids.insert(n.section_ids.back());
  }
  for (const Section& sec : report.sections) {
    for (const Block& b : sec.blocks) {
      const std::string id = block_id(b);
      int number = 0;
      if (is_figure(b))
        number = ++figures;
      else if (std::holds_alternative<Table>(b))
        number = ++tables;
      if (number > 0) {
        if (!detail::valid_id(id))
          throw DataError(who, 0, fmt::format("id '{}' must match [A-Za-z][A-Za-z0-9_-]*", id));
        if (!ids.insert(id).second) throw DataError(who, 0, fmt::format("id '{}' is used twice", id));
      }
      n.block_number.push_back(number);
    }
  }
  return n;
}

std::string with_stop(const std::string& text) {
  if (text.empty()) return text;
  const char last = text.back();
  return (last == '.' || last == '?' || last == '!' || last == ':') ? text : text + ".";
}

void write_paragraphs(std::string& out, const std::string& text) {
  // A blank line (only whitespace between two newlines) separates paragraphs.
  std::vector<std::string> paragraphs(1);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      if (!paragraphs.back().empty()) paragraphs.emplace_back();
      continue;
    }
    if (!paragraphs.back().empty()) paragraphs.back() += '\n';
    paragraphs.back() += line;
  }
  for (const auto& p : paragraphs)
    if (!p.empty()) out += "<p>" + escape_html(p) + "</p>\n";
}

void check_table(const Table& t, const std::string& who) {
  if (t.header.empty()) throw DataError(who, 0, fmt::format("table {} has no header", t.id));
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (t.rows[r].size() != t.header.size())
      throw DataError(who, 0,
                      fmt::format("table {} row {} has {} cells, the header has {}", t.id, r + 1, t.rows[r].size(),
                                  t.header.size()));
}

// A table; number 0: not numbered (the certificate's).
void write_table(std::string& out, const Table& t, int number) {
  out += fmt::format("<div class=\"table-wrap\">\n<table id=\"{}\"{}>\n<caption>{}{}</caption>\n", t.id,
                     t.style.empty() ? "" : " class=\"" + escape_html(t.style) + "\"",
                     number ? fmt::format("<span class=\"label\">Table {}.</span> ", number) : std::string(),
                     escape_html(t.title));
  if (std::any_of(t.header.begin(), t.header.end(), [](const std::string& h) { return !h.empty(); })) {
    out += "<thead><tr>";
    for (const auto& h : t.header) out += "<th scope=\"col\">" + escape_html(h) + "</th>";
    out += "</tr></thead>\n";
  }
  out += "<tbody>\n";
  for (const auto& row : t.rows) {
    out += "<tr>";
    for (const auto& cell : row) {
      const bool numeric = csv::parse_number(cell).has_value();
      out += (numeric ? "<td class=\"num\">" : "<td>") + escape_html(cell) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n</div>\n";
  if (!t.note.empty()) out += "<p class=\"note\">" + escape_html(t.note) + "</p>\n";
}

// The certificate: its heading, paragraphs (a paragraph starting "Result:"
// set as the verdict) and unnumbered tables.
void write_certificate(std::string& out, const Section& c) {
  out += "<section class=\"certificate\" id=\"certificate\">\n<h1>" + escape_html(c.heading) + "</h1>\n";
  for (const Block& b : c.blocks) {
    if (const auto* p = std::get_if<Paragraph>(&b)) {
      if (p->text.rfind("Result:", 0) == 0)
        out += "<p class=\"verdict\">" + escape_html(p->text) + "</p>\n";
      else
        write_paragraphs(out, p->text);
    } else if (const auto* t = std::get_if<Table>(&b)) {
      write_table(out, *t, 0);
    }
  }
  out += "</section>\n";
}

void write_figure(std::string& out, const std::string& id, const std::string& svg, int number, const std::string& title,
                  const std::string& caption) {
  out += fmt::format("<figure id=\"{}\">\n", id);
  out += svg;
  out += fmt::format(
      "\n<figcaption><span class=\"label\">Fig. {}.</span> <strong>{}</strong>{}{}</figcaption>\n</figure>\n", number,
      escape_html(with_stop(title)), caption.empty() ? "" : " ", escape_html(caption));
}

}  // namespace

std::string html_document(const Report& report, const RenderOptions& options) {
  const std::string who = "report";
  const Numbering numbering = number_blocks(report, who);
  // Check all data before the first (slow) gnuplot run.
  for (const Section& sec : report.sections)
    for (const Block& b : sec.blocks) {
      if (auto* f = std::get_if<Figure>(&b))
        detail::validate_figure(*f);
      else if (auto* sf = std::get_if<SurfaceFigure>(&b))
        detail::validate_surface(*sf);
      else if (auto* t = std::get_if<Table>(&b))
        check_table(*t, who);
    }

  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += fmt::format("<meta name=\"generator\" content=\"plumb {}\">\n", version_string);
  out += "<title>" + escape_html(report.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  if (report.certificate) write_certificate(out, *report.certificate);
  out += "<header>\n<h1>" + escape_html(report.title) + "</h1>\n";
  if (!report.subtitle.empty()) out += "<p class=\"subtitle\">" + escape_html(report.subtitle) + "</p>\n";
  out += "</header>\n";

  if (!report.facts.empty()) {
    out += "<section class=\"facts\" id=\"facts\">\n<h2>Headline numbers</h2>\n<dl>\n";
    for (const Fact& f : report.facts)
      out += "<div><dt>" + escape_html(f.label) + "</dt><dd>" + escape_html(f.value) + "</dd></div>\n";
    out += "</dl>\n</section>\n";
  }

  // Table of contents: sections, and under each its figures and tables.
  if (!report.sections.empty()) {
    out += "<nav class=\"toc\" aria-label=\"Contents\">\n<h2>Contents</h2>\n<ol>\n";
    std::size_t flat = 0;
    for (std::size_t i = 0; i < report.sections.size(); ++i) {
      const Section& sec = report.sections[i];
      out += fmt::format("<li><a href=\"#{}\">{}</a>", numbering.section_ids[i], escape_html(sec.heading));
      std::string items;
      for (const Block& b : sec.blocks) {
        const int number = numbering.block_number[flat++];
        if (number == 0) continue;
        items += fmt::format("<li><a href=\"#{}\">{} {}. {}</a></li>\n", block_id(b), is_figure(b) ? "Fig." : "Table",
                             number, escape_html(block_title(b)));
      }
      if (!items.empty()) out += "\n<ul>\n" + items + "</ul>\n";
      out += "</li>\n";
    }
    out += "</ol>\n</nav>\n";
  }

  out += "<main>\n";
  std::size_t flat = 0;
  for (std::size_t i = 0; i < report.sections.size(); ++i) {
    const Section& sec = report.sections[i];
    out += fmt::format("<section id=\"{}\">\n<h2>{}. {}</h2>\n", numbering.section_ids[i], i + 1,
                       escape_html(sec.heading));
    for (const Block& b : sec.blocks) {
      const int number = numbering.block_number[flat++];
      if (auto* p = std::get_if<Paragraph>(&b)) {
        write_paragraphs(out, p->text);
      } else if (auto* c = std::get_if<Code>(&b)) {
        out += "<pre><code>" + escape_html(c->text) + "</code></pre>\n";
      } else if (auto* f = std::get_if<Figure>(&b)) {
        write_figure(out, f->id, render_svg(*f, options), number, f->title, f->caption);
      } else if (auto* sf = std::get_if<SurfaceFigure>(&b)) {
        write_figure(out, sf->id, render_svg(*sf, options), number, sf->title, sf->caption);
      } else if (auto* t = std::get_if<Table>(&b)) {
        write_table(out, *t, number);
      }
    }
    out += "</section>\n";
  }
  out += "</main>\n";
  out += "<footer>" + escape_html(report.footer.empty() ? fmt::format("plumb {}", version_string) : report.footer) +
         "</footer>\n</body>\n</html>\n";
  return out;
}

namespace {
/// html_document(report), everything that can fail, before the output opens.
std::string document_for(const Report& report, const std::string& path, const RenderOptions& options) {
  try {
    return html_document(report, options);
  } catch (const DataError& e) {
    // "figure fig1: gnuplot failed ...": said of the report it stopped.
    throw DataError(path, 0, e.what());
  }
}
}  // namespace

void render_html(const Report& report, const std::string& path, const RenderOptions& options) {
  const std::string text = document_for(report, path, options);
  AtomicOutput output(path);
  output.stream() << text;
  output.commit();
}

void render_html(const Report& report, const std::string& path, const RenderOptions& options, OutputScope& outputs) {
  const std::string text = document_for(report, path, options);
  AtomicOutput output(path, outputs);
  output.stream() << text;
  output.commit();
}

}  // namespace plumb::report
