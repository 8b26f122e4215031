// A self-contained HTML document built section by section: inline CSS, inline SVG figures,
// no external references. All text passed in is escaped here; only SVG from gnuplot is raw.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace maglev::reports {

std::string EscapeHtml(std::string_view text);
// 6 significant digits, or "—" for nullopt/non-finite.
std::string FormatNumber(std::optional<double> value, int digits = 6);

struct Cell {
  Cell(std::string text_in = "", std::string css = "")  // implicit: a plain string is a plain cell
      : text(std::move(text_in)), css_class(std::move(css)) {}
  Cell(const char* text_in) : text(text_in) {}
  std::string text;
  std::string css_class;  // "", "pass", "fail", "warn", "num", or a correlation shade "c0".."c5"
};
using Row = std::vector<Cell>;

class HtmlDocument {
 public:
  explicit HtmlDocument(std::string title);

  void BeginSection(const std::string& id, const std::string& heading);
  void EndSection();
  void Subheading(const std::string& text);
  void Paragraph(const std::string& text);
  void Note(const std::string& text);     // a muted remark (e.g. "no data for this section")
  void Warning(const std::string& text);  // highlighted
  void Table(const std::vector<std::string>& head, const std::vector<Row>& rows,
             const std::string& id = "");
  // `svg` from RenderPlot, with a caption saying what is drawn and where it comes from.
  void Figure(const std::string& svg, const std::string& caption);

  std::string Finish() const;  // the whole document

 private:
  std::string title_;
  std::string body_;
  std::vector<std::pair<std::string, std::string>> toc_;  // id, heading
  bool in_section_ = false;
};

}  // namespace maglev::reports
