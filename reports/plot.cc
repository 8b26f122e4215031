#include "reports/plot.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "reports/gnuplot.h"

namespace maglev::reports {
namespace {

// A gnuplot double-quoted string literal.
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') { out += "\\n"; continue; }
    out += c;
  }
  return out + "\"";
}

const char* StyleSpec(SeriesStyle style) {
  switch (style) {
    case SeriesStyle::kLine: return "with lines lw 1.6";
    case SeriesStyle::kDashed: return "with lines lw 1.6 dt 2";
    case SeriesStyle::kPoints: return "with points pt 7 ps 0.55";
    case SeriesStyle::kOpenPoints: return "with points pt 6 ps 0.9";
    case SeriesStyle::kCrosses: return "with points pt 2 ps 0.9";
  }
  return "with lines";
}

bool Finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

}  // namespace

bool Plot::HasData() const {
  for (const Series& s : series)
    for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
      if (Finite(s.x[k], s.y[k])) return true;
  return false;
}

std::string GnuplotScript(const Plot& plot) {
  std::ostringstream os;
  os.precision(17);
  std::vector<size_t> drawn;
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const Series& s = plot.series[i];
    std::ostringstream block;
    block.precision(17);
    size_t points = 0;
    for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!Finite(s.x[k], s.y[k])) continue;
      block << s.x[k] << " " << s.y[k] << "\n";
      ++points;
    }
    if (points == 0) continue;  // gnuplot refuses an empty datablock
    os << "$d" << i << " << EOD\n" << block.str() << "EOD\n";
    drawn.push_back(i);
  }
  os << "set title " << Quoted(plot.title) << "\n"
     << "set xlabel " << Quoted(plot.xlabel) << "\n"
     << "set ylabel " << Quoted(plot.ylabel) << "\n"
     << "set grid lc rgb '#dddddd'\nset key outside bottom center horizontal\n"
     << "set format y '%g'\nset format x '%g'\nset border lw 0.8\n";
  if (plot.xrange) os << "set xrange [" << plot.xrange->first << ":" << plot.xrange->second << "]\n";
  if (plot.yrange) os << "set yrange [" << plot.yrange->first << ":" << plot.yrange->second << "]\n";
  if (plot.log_x) os << "set logscale x\n";
  if (plot.axes_through_origin) os << "set xzeroaxis lt -1 lw 0.6\nset yzeroaxis lt -1 lw 0.6\n";
  os << "plot ";
  for (size_t n = 0; n < drawn.size(); ++n) {
    const Series& s = plot.series[drawn[n]];
    os << (n ? ", \\\n     " : "") << "$d" << drawn[n] << " using 1:2 " << StyleSpec(s.style)
       << " lc " << (s.color ? static_cast<size_t>(s.color) : drawn[n] + 1) << " title " << Quoted(s.label);
  }
  os << "\n";
  return os.str();
}

std::string RenderPlot(const Plot& plot, const std::string& id_prefix) {
  if (!plot.HasData()) throw std::logic_error("RenderPlot: plot '" + plot.title + "' has no data");
  return RunGnuplotSvg(GnuplotScript(plot), plot.width, plot.height, id_prefix);
}

}  // namespace maglev::reports
