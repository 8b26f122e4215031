// Section "traces": measured against fitted, with residuals — the switch-on transients of
// `maglev identify` (beside the <trace>_fit.csv it writes with --fitted-traces) and the data
// of the curve fits (M(z), equilibrium heights, L(x)) against the fitted curve.
#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "io/csv.h"
#include "reports/report_context.h"
#include "reports/series_data.h"

namespace maglev::reports {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxDrawn = 1500;       // markers per series
constexpr double kCurrentWindow = 0.1;   // s of a current trace drawn (residuals: all of it)
constexpr double kCarrierWindow = 0.02;  // s of a tuned-LC current (8 periods at 400 Hz)

// The fitted trace of `measured`: listed in the results under "fitted_traces" (by measured
// file name), else <stem>_fit.csv beside the results file, in its fitted/ folder, or beside
// the measured trace. "" if none exists.
std::string FindFittedTrace(const ResultFile& r, const RecordedInput& measured) {
  const fs::path m(measured.recorded);
  for (const auto& [trace, fitted] : r.doc.fit.fitted_traces)
    if (trace == measured.recorded) return ResolveRecordedPath(r.path, fitted);
  const std::string name = m.stem().string() + "_fit.csv";
  const fs::path dir = fs::path(r.path).parent_path();
  std::error_code ec;
  for (const fs::path& p : {dir / name, dir / "fitted" / name, fs::path(measured.resolved).parent_path() / name})
    if (fs::is_regular_file(p, ec)) return p.string();
  return "";
}

const char* ChannelUnit(const std::string& c) {
  if (c == "i1" || c == "i2" || c == "i") return "A";
  if (c == "z" || c == "x") return "m";
  if (c == "v" || c == "e") return "V";
  return "";
}

void TraceFigures(ReportContext& ctx, const ResultFile& r, const RecordedInput& in) {
  const std::string fitted_path = FindFittedTrace(r, in);
  ctx.html.Subheading("Trace " + in.recorded);
  if (fitted_path.empty()) {
    ctx.html.Note("No fitted trace found for " + in.recorded + " (run maglev identify with "
                  "--fitted-traces DIR, DIR beside the results file or its fitted/ folder).");
    return;
  }
  CsvTable measured;
  try {
    measured = ReadCsv(in.resolved);
  } catch (const InputError& e) {  // a .lvm or .mat trace, or one read with --columns
    ctx.html.Note("The measured trace " + in.recorded + " is not a plain CSV with t and the channels by name (" +
                  e.what() + "); its figures are not drawn.");
    return;
  }
  const CsvTable fitted = ReadCsv(fitted_path);
  for (const std::string channel : {"i1", "i2", "z", "i", "x"}) {  // thomson_ring, tuned_lc
    if (!measured.Find(channel) || !fitted.Find(channel)) continue;
    const std::string unit = ChannelUnit(channel);
    Series data{"measured " + channel, {}, {}, SeriesStyle::kPoints};
    Series model{"fitted model", {}, {}, SeriesStyle::kLine};
    ColumnPairs(measured, "t", channel, &data.x, &data.y);
    ColumnPairs(fitted, "t", channel, &model.x, &model.y);
    Series residual{"fitted − measured", data.x, Interpolate(model.x, model.y, data.x), SeriesStyle::kPoints};
    double sum2 = 0.0;
    size_t n = 0;
    for (size_t k = 0; k < residual.y.size(); ++k) {
      residual.y[k] -= data.y[k];
      if (std::isfinite(residual.y[k])) {
        sum2 += residual.y[k] * residual.y[k];
        ++n;
      }
    }
    // A supply-frequency current over seconds is a solid band: show its switch-on instead.
    std::string window;
    if (unit == std::string("A") && !data.x.empty()) {
      // The ring's 60 Hz over kCurrentWindow, or 8 periods of the tuned-LC 400 Hz carrier.
      const double shown = channel == "i" ? kCarrierWindow : kCurrentWindow;
      const double end = data.x.front() + shown;
      for (Series* s : {&data, &model}) {
        size_t keep = 0;
        while (keep < s->x.size() && s->x[keep] <= end) ++keep;
        s->x.resize(keep);
        s->y.resize(keep);
      }
      window = ", first " + FormatNumber(shown) + " s";
    }
    const size_t stride = Thin(&data, kMaxDrawn);
    Thin(&residual, kMaxDrawn);
    Thin(&model, 4 * kMaxDrawn);
    Plot p;
    p.title = channel + ": " + fs::path(in.recorded).filename().string();
    p.xlabel = "t [s]";
    p.ylabel = channel + " [" + unit + "]";
    p.series = {data, model};
    const std::string thinning = stride > 1 ? " (every " + std::to_string(stride) + "th sample drawn)" : "";
    ctx.AddFigure(p, "Measured " + channel + " of " + in.recorded + window + thinning + " and the fitted model (" +
                         fitted_path + ").");
    Plot q;
    q.title = "residual of " + channel;
    q.xlabel = "t [s]";
    q.ylabel = "fitted − measured [" + unit + "]";
    q.height = 260;
    q.series = {residual};
    ctx.AddFigure(q, "Residual at all measured samples (model interpolated linearly in t); rms " +
                         FormatNumber(n ? std::sqrt(sum2 / static_cast<double>(n)) : NAN, 4) + " " + unit +
                         " over " + std::to_string(n) + " samples.");
  }
}

// The curve a fit result describes, evaluated at x.
double FittedCurve(const ResultFile& r, double x) {
  auto v = [&](const char* name) { return r.doc.fit.Parameter(name).value; };
  switch (r.kind) {
    case ResultKind::kFitExponential: {
      MzModel mz;  // eq 12 needs only its own four parameters
      RingParameters<double> rp{};
      rp[kMz0] = v("alpha1");
      rp[kMz1] = v("alpha2");
      rp[kMz2] = v("beta1");
      rp[kMz3] = v("beta2");
      return EvaluateMz(mz, rp, 0.0, x).M;
    }
    case ResultKind::kFitSemiEmpirical: return v("gamma") * x + v("delta");  // eq 50
    case ResultKind::kFitInductanceGap: {
      const TunedLcInductance L{v("L_inf"), v("k1"), v("k2")};
      return L.L(x);
    }
    default: return NAN;
  }
}

void CurveFitFigures(ReportContext& ctx, const ResultFile& r) {
  struct Axes { const char *x, *y, *xunit, *yunit, *what; };
  const Axes a = r.kind == ResultKind::kFitExponential ? Axes{"z", "M", "m", "H", "M(z), eq 12"}
               : r.kind == ResultKind::kFitSemiEmpirical ? Axes{"z", "V_rms", "m", "V", "V_rms = gamma z + delta, eq 50"}
                                                         : Axes{"x", "L", "m", "H", "L(x) = L_inf + k1/(x + k2), eq 5"};
  const std::vector<const RecordedInput*> csv = r.InputsWithExtension(".csv");
  ctx.html.Subheading(std::string(KindName(r.kind)) + ": " + a.what);
  if (csv.empty() || csv.front()->resolved.empty()) {
    ctx.html.Note("The data file of " + r.path + " was not found; only the fitted curve is known.");
    return;
  }
  const CsvTable table = ReadCsv(csv.front()->resolved);
  Series data{"measured", {}, {}, SeriesStyle::kOpenPoints};
  ColumnPairs(table, a.x, a.y, &data.x, &data.y);
  Series fit{"fit", {}, {}, SeriesStyle::kLine};
  Series residual{"fit − measured", data.x, {}, SeriesStyle::kPoints};
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (size_t k = 0; k < data.x.size(); ++k) {
    residual.y.push_back(FittedCurve(r, data.x[k]) - data.y[k]);
    lo = std::min(lo, data.x[k]);
    hi = std::max(hi, data.x[k]);
  }
  for (int k = 0; k <= 200 && lo < hi; ++k) {
    const double x = lo + (hi - lo) * k / 200.0;
    fit.x.push_back(x);
    fit.y.push_back(FittedCurve(r, x));
  }
  Thin(&data, kMaxDrawn);
  Thin(&residual, kMaxDrawn);
  Plot p;
  p.title = std::string(a.y) + "(" + a.x + "): " + fs::path(csv.front()->recorded).filename().string();
  p.xlabel = std::string(a.x) + " [" + a.xunit + "]";
  p.ylabel = std::string(a.y) + " [" + a.yunit + "]";
  p.series = {data, fit};
  ctx.AddFigure(p, "Data of " + csv.front()->recorded + " and the curve fitted in " + r.path + ".");
  Plot q;
  q.title = "residual";
  q.xlabel = p.xlabel;
  q.ylabel = "fit − measured [" + std::string(a.yunit) + "]";
  q.height = 260;
  q.series = {residual};
  ctx.AddFigure(q, "Residual of the fit at the data points.");
}

}  // namespace

void WriteTracesSection(ReportContext& ctx) {
  ctx.html.BeginSection("traces", "Measured against fitted, with residuals");
  bool any = false;
  for (const ResultFile& r : ctx.results) {
    if (r.kind == ResultKind::kIdentify) {
      for (const RecordedInput* in : r.InputsWithExtension(".csv")) {
        any = true;
        if (in->resolved.empty()) ctx.html.Note("Trace " + in->recorded + " was not found.");
        else TraceFigures(ctx, r, *in);
      }
    } else if (r.kind == ResultKind::kFitExponential || r.kind == ResultKind::kFitSemiEmpirical ||
               r.kind == ResultKind::kFitInductanceGap) {
      any = true;
      CurveFitFigures(ctx, r);
    }
  }
  if (!any) ctx.html.Note("No identify or fit results were given: there is nothing measured to compare.");
  ctx.html.EndSection();
}

}  // namespace maglev::reports
