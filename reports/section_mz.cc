// Section "mz": the mutual inductance M(z) of every model the results give — the geometry or
// measured curve an exponential fit was made to, the fitted eq 12, the rigs' own M(z), the
// eq 52 semi-empirical M(z) — with the measured equilibrium points.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "reports/report_context.h"
#include "reports/series_data.h"

namespace maglev::reports {
namespace {

namespace fs = std::filesystem;

// M(z) of `model` at z in [lo, hi] (clipped to the model's range).
Series MzSeries(const std::string& label, const RingModel& model, double lo, double hi, SeriesStyle style) {
  Series s{label, {}, {}, style};
  lo = std::max(lo, model.mutual_inductance.z_min());
  hi = std::min(hi, model.mutual_inductance.z_max());
  for (int k = 0; k <= 300 && lo < hi; ++k) {
    const double z = lo + (hi - lo) * k / 300.0;
    s.x.push_back(z);
    s.y.push_back(EvaluateMz(model.mutual_inductance, model.parameters, model.omega(), z).M);
  }
  return s;
}

// Each measured equilibrium (z_i, V_i) placed on the eq 52 curve: M_i is eq 52 with the
// measured V_i in place of the fitted gamma z + delta, i.e. eq 52 evaluated at the height
// z* = (V_i − delta)/gamma where the fitted line gives V_i. On the curve exactly when the
// point lies on the fitted line; its distance shows the fit's residual.
Series MeasuredPoints(const RingModel& semi, const std::string& heights_file) {
  const CsvTable t = ReadCsv(heights_file);
  Series s{"measured equilibria (" + fs::path(heights_file).filename().string() + ")", {}, {}, SeriesStyle::kCrosses};
  std::vector<double> v;
  ColumnPairs(t, "z", "V_rms", &s.x, &v);
  const double gamma = semi.parameters[kMz0], delta = semi.parameters[kMz1];
  for (double V : v)
    s.y.push_back(EvaluateMz(semi.mutual_inductance, semi.parameters, semi.omega(), (V - delta) / gamma).M);
  return s;
}

}  // namespace

void WriteMzSection(ReportContext& ctx) {
  ctx.html.BeginSection("mz", "Mutual inductance M(z)");
  Plot p;
  p.title = "M(z)";
  p.xlabel = "z (ring above the coil top) [m]";
  p.ylabel = "M [H]";
  std::vector<std::string> sources;
  double lo = 0.0, hi = 0.2;  // m: the paper's working range, widened to cover the data
  // Curves fitted by eq 12, with the curve they were fitted to.
  for (const ResultFile* r : ctx.OfKind(ResultKind::kFitExponential)) {
    const std::vector<const RecordedInput*> csv = r->InputsWithExtension(".csv");
    if (!csv.empty() && !csv.front()->resolved.empty()) {
      const CsvTable t = ReadCsv(csv.front()->resolved);
      const bool geometry = t.Find("M_air").has_value();  // written by maglev inductance
      Series c{(geometry ? "geometry (eqs 9, 11): " : "curve: ") + fs::path(csv.front()->recorded).filename().string(),
               {}, {}, SeriesStyle::kOpenPoints};
      ColumnPairs(t, "z", "M", &c.x, &c.y);
      if (!c.x.empty()) hi = std::max(hi, c.x.back());
      Thin(&c, 80);
      p.series.push_back(c);
      sources.push_back(csv.front()->recorded);
    }
    RingModel eq12;
    const char* names[] = {"alpha1", "alpha2", "beta1", "beta2"};
    for (int k = 0; k < 4; ++k) eq12.parameters[kMz0 + k] = r->doc.fit.Parameter(names[k]).value;
    p.series.push_back(MzSeries("eq 12 fit (" + r->label + ")", eq12, lo, hi, SeriesStyle::kLine));
    sources.push_back(r->path);
  }
  // The measured equilibrium heights reach how far up.
  for (const ResultFile* r : ctx.OfKind(ResultKind::kFitSemiEmpirical)) {
    const std::vector<const RecordedInput*> csv = r->InputsWithExtension(".csv");
    if (csv.empty() || csv.front()->resolved.empty()) continue;
    const CsvTable t = ReadCsv(csv.front()->resolved);
    std::vector<double> z, v;
    ColumnPairs(t, "z", "V_rms", &z, &v);
    for (double x : z) hi = std::max(hi, 1.2 * x);
  }
  // Every rig's M(z): the model files' own and the fitted variants.
  for (const RingVariant& v : ctx.rigs.rings) {
    p.series.push_back(MzSeries(v.label + ": " + MzKindName(v.model.mutual_inductance.kind), v.model, lo, hi,
                                v.from_file() ? SeriesStyle::kDashed : SeriesStyle::kLine));
    sources.push_back(v.origin);
  }
  // The measured equilibria on each eq 52 fit.
  size_t measured_sets = 0;
  for (const ResultFile* r : ctx.OfKind(ResultKind::kFitSemiEmpirical)) {
    const std::vector<const RecordedInput*> csv = r->InputsWithExtension(".csv");
    if (csv.empty() || csv.front()->resolved.empty()) continue;
    for (const RingVariant& v : ctx.rigs.rings) {
      if (v.fitted_by != r->path) continue;
      p.series.push_back(MeasuredPoints(v.model, csv.front()->resolved));
      ++measured_sets;
    }
  }
  if (!p.HasData()) {
    ctx.html.Note("No ring model or M(z) fit among the results (give an identify or fit result, or --model).");
  } else {
    std::string caption = "M(z) computed by maglev from: ";
    for (size_t k = 0; k < sources.size(); ++k) caption += (k ? "; " : "") + sources[k];
    caption += ".";
    if (measured_sets)
      caption += " Measured equilibria: each (z_i, V_i) at M_i = eq 52 with the measured V_i in place of "
                 "gamma z + delta (on the curve exactly when the point is on the fitted line).";
    ctx.AddFigure(p, caption);
  }
  ctx.html.EndSection();
}

}  // namespace maglev::reports
