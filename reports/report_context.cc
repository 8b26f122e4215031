#include "reports/report_context.h"

namespace maglev::reports {

std::vector<const ResultFile*> ReportContext::OfKind(ResultKind kind) const {
  std::vector<const ResultFile*> out;
  for (const ResultFile& r : results)
    if (r.kind == kind) out.push_back(&r);
  return out;
}

std::vector<const ResultFile*> ReportContext::FitResults() const {
  std::vector<const ResultFile*> out;
  for (const ResultFile& r : results)
    if (IsFitKind(r.kind)) out.push_back(&r);
  return out;
}

void ReportContext::AddFigure(const Plot& plot, const std::string& caption) {
  if (!plot.HasData()) {
    html.Note("(no data to plot for \"" + plot.title + "\")");
    return;
  }
  const std::string prefix = "fig" + std::to_string(++figures_) + "_";
  html.Figure(RenderPlot(plot, prefix), caption);
}

const std::vector<HeightComparison>& ReportContext::HeightComparisons() {
  if (!height_comparisons_) height_comparisons_ = CompareFittedHeights(results, rigs, ReadMeasuredHeights(results));
  return *height_comparisons_;
}

void ReportContext::Step(const std::string& what) {
  if (progress_) progress_->Update(static_cast<double>(step_) / steps_, what);
  ++step_;
}

}  // namespace maglev::reports
