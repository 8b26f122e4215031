#include "reports/html.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace maglev::reports {
namespace {

constexpr const char* kStyle = R"(
body{font-family:sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.4}
h1{border-bottom:2px solid #345;padding-bottom:.2em}
h2{border-bottom:1px solid #bbb;margin-top:2em}
svg image{image-rendering:pixelated}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#eef1f5}
td.num{text-align:right;font-family:monospace}
td.pass{background:#dff3df;font-weight:bold}
td.fail{background:#f8d4d4;font-weight:bold}
td.warn{background:#fff2c8}
td.c0{background:#fff}td.c1{background:#f3f6fb}td.c2{background:#dfe8f6}
td.c3{background:#c4d4f0}td.c4{background:#f6d7b8}td.c5{background:#f0a98a}
.note{color:#666;font-style:italic}
.warning{background:#fff2c8;border-left:4px solid #e0a800;padding:.3em .6em;margin:.5em 0}
figure{margin:1em 0}figcaption{color:#444;font-size:.9em}
nav ul{columns:2}
code{font-size:.9em}
)";

}  // namespace

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string FormatNumber(std::optional<double> value, int digits) {
  if (!value || !std::isfinite(*value)) return "—";
  std::ostringstream os;
  os.precision(digits);
  os << *value;
  return os.str();
}

HtmlDocument::HtmlDocument(std::string title) : title_(std::move(title)) {}

void HtmlDocument::BeginSection(const std::string& id, const std::string& heading) {
  if (in_section_) throw std::logic_error("HtmlDocument: nested section " + id);
  in_section_ = true;
  toc_.emplace_back(id, heading);
  body_ += "<section id=\"" + EscapeHtml(id) + "\">\n<h2>" + EscapeHtml(heading) + "</h2>\n";
}

void HtmlDocument::EndSection() {
  in_section_ = false;
  body_ += "</section>\n";
}

void HtmlDocument::Subheading(const std::string& text) { body_ += "<h3>" + EscapeHtml(text) + "</h3>\n"; }
void HtmlDocument::Paragraph(const std::string& text) { body_ += "<p>" + EscapeHtml(text) + "</p>\n"; }
void HtmlDocument::Note(const std::string& text) {
  body_ += "<p class=\"note\">" + EscapeHtml(text) + "</p>\n";
}
void HtmlDocument::Warning(const std::string& text) {
  body_ += "<div class=\"warning\">" + EscapeHtml(text) + "</div>\n";
}

void HtmlDocument::Table(const std::vector<std::string>& head, const std::vector<Row>& rows,
                         const std::string& id) {
  body_ += id.empty() ? "<table>\n<tr>" : "<table id=\"" + EscapeHtml(id) + "\">\n<tr>";
  for (const std::string& h : head) body_ += "<th>" + EscapeHtml(h) + "</th>";
  body_ += "</tr>\n";
  for (const Row& r : rows) {
    body_ += "<tr>";
    for (const Cell& c : r)
      body_ += (c.css_class.empty() ? "<td>" : "<td class=\"" + c.css_class + "\">") +
               EscapeHtml(c.text) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlDocument::Figure(const std::string& svg, const std::string& caption) {
  body_ += "<figure>\n" + svg + "\n<figcaption>" + EscapeHtml(caption) + "</figcaption>\n</figure>\n";
}

std::string HtmlDocument::Finish() const {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                    EscapeHtml(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" +
                    EscapeHtml(title_) + "</h1>\n<nav id=\"contents\"><ul>\n";
  for (const auto& [id, heading] : toc_)
    out += "<li><a href=\"#" + EscapeHtml(id) + "\">" + EscapeHtml(heading) + "</a></li>\n";
  out += "</ul></nav>\n" + body_ + "</body>\n</html>\n";
  return out;
}

}  // namespace maglev::reports
