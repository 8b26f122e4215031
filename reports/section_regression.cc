// Section "regression": the verdict of every quantity against the baseline.
#include "reports/report_context.h"

namespace maglev::reports {

void WriteRegressionSection(ReportContext& ctx) {
  ctx.html.BeginSection("regression", "Regression against the baseline");
  const std::string summary = VerdictSummary(ctx.verdicts);
  bool failed = false;
  std::vector<Row> rows;
  for (const Verdict& v : ctx.verdicts) {
    failed = failed || v.failed();
    const char* css = v.status == VerdictStatus::kPass ? "pass" : v.status == VerdictStatus::kNew ? "" : "fail";
    rows.push_back({{v.key}, {v.unit}, {FormatNumber(v.baseline, 10), "num"}, {FormatNumber(v.current, 10), "num"},
                    {FormatNumber(v.difference, 3), "num"}, {v.tolerance}, {StatusName(v.status), css}});
  }
  if (failed) ctx.html.Warning(summary);
  else ctx.html.Paragraph(summary);
  ctx.html.Paragraph("A quantity passes when |current − baseline| <= max(absolute, relative × |baseline|); "
                     "tolerances per quantity are listed in docs/reports.md and can be overridden with "
                     "--tolerances FILE.");
  ctx.html.Table({"quantity", "unit", "baseline", "current", "difference", "tolerance", "verdict"}, rows,
                 "verdicts");
  ctx.html.EndSection();
}

}  // namespace maglev::reports
