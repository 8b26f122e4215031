// Section "goodness": for every trace fit and validation, each channel's goodness of fit
// (identify/goodness_of_fit.h: the size of the residuals against the noise, their whiteness,
// their correlation with the input, NRMSE fit %) and the residual autocorrelation over the
// first lags against its 99 % band, as MATLAB's `resid` draws it.
#include <cmath>

#include "reports/report_context.h"

namespace maglev::reports {
namespace {

Cell PCell(std::optional<double> p, double alpha) {
  if (!p) return {"—"};
  return {FormatNumber(*p, 3), *p < alpha ? "fail" : "num"};
}

void ChannelTable(ReportContext& ctx, const FitReport& f) {
  std::vector<Row> rows;
  for (const ChannelStatistics& ch : f.channels) {
    if (!ch.goodness) continue;
    const ChannelGoodness& g = *ch.goodness;
    std::string size = "—";
    if (g.chi2_p_value) size = "chi2/dof " + FormatNumber(ch.chi2_per_sample * static_cast<double>(ch.samples) / g.dof, 4);
    else if (g.noise_ratio) size = "rms/noise " + FormatNumber(*g.noise_ratio, 4) + " (limit " + FormatNumber(g.noise_ratio_limit, 4) + ")";
    rows.push_back({{ch.source}, {ch.channel}, {FormatNumber(static_cast<double>(ch.samples)), "num"},
                    {ch.fit_percent ? FormatNumber(*ch.fit_percent, 4) + " %" : "—", "num"},
                    {size, "num"}, PCell(g.chi2_p_value, g.alpha),
                    {FormatNumber(static_cast<double>(g.lags_outside_band)) + " of " + FormatNumber(static_cast<double>(g.lags)), "num"},
                    PCell(g.whiteness_p, g.alpha), PCell(g.input_p, g.alpha),
                    g.misfit ? Cell{"misfit: " + g.reason, "fail"} : Cell{"consistent with the noise", "pass"}});
  }
  ctx.html.Table({"trace", "channel", "samples", "fit", "residual size", "chi2 p", "lags outside 99 %",
                  "whiteness p", "input p", "verdict"},
                 rows);
}

// One plot per results file: r_k of every channel, and the ±2.576/√N band of the largest N.
void AutocorrelationPlot(ReportContext& ctx, const ResultFile& r) {
  const FitReport& f = r.doc.fit;
  Plot plot;
  plot.title = "residual autocorrelation";
  plot.xlabel = "lag [samples]";
  plot.ylabel = "r_k";
  double band = 0.0;
  int lags = 0;
  for (const ChannelStatistics& ch : f.channels) {
    if (!ch.goodness || ch.goodness->autocorrelation.empty()) continue;
    const ChannelGoodness& g = *ch.goodness;
    Series s{ch.source + " " + ch.channel, {}, g.autocorrelation, SeriesStyle::kPoints};
    for (size_t k = 1; k <= g.autocorrelation.size(); ++k) s.x.push_back(static_cast<double>(k));
    plot.series.push_back(s);
    band = std::max(band, g.band);
    lags = std::max(lags, g.lags);
  }
  if (plot.series.empty()) return;
  Series up{"99 % band (largest)", {0.5, lags + 0.5}, {band, band}, SeriesStyle::kDashed};
  up.color = static_cast<int>(plot.series.size()) + 1;
  Series down = up;
  down.label = "";
  down.y = {-band, -band};
  plot.series.push_back(up);
  plot.series.push_back(down);
  plot.axes_through_origin = true;
  ctx.AddFigure(plot, "Autocorrelation of the normalised residuals of each channel of " + r.path +
                          " at lags 1.." + FormatNumber(static_cast<double>(lags)) +
                          ". White residuals stay inside the band (±2.576/√N: 1 lag in 100 outside by chance); "
                          "a pattern means structure the model does not explain.");
}

}  // namespace

void WriteGoodnessSection(ReportContext& ctx) {
  ctx.html.BeginSection("goodness", "Goodness of fit and validation");
  bool any = false;
  for (const ResultFile* r : ctx.OfKind(ResultKind::kIdentify)) {
    const FitReport& f = r->doc.fit;
    if (std::none_of(f.channels.begin(), f.channels.end(), [](const ChannelStatistics& c) { return c.goodness.has_value(); }))
      continue;
    any = true;
    const bool validation = f.termination == "VALIDATION";
    ctx.html.Subheading((validation ? "validation (held-out traces): " : "fit: ") + r->path);
    if (validation)
      ctx.html.Paragraph("The model's prediction of traces it was not fitted to: a misfit here means the model does not "
                         "predict new data within their noise.");
    ChannelTable(ctx, f);
    AutocorrelationPlot(ctx, *r);
  }
  if (!any) ctx.html.Note("No trace fit or validation with goodness-of-fit results was given.");
  ctx.html.EndSection();
}

}  // namespace maglev::reports
