// Section "profiles": per trace fit with a `profiles` block (maglev identify --profile), the
// profile likelihood of each profiled parameter — Δ(2 cost) against its value, with the
// likelihood-ratio threshold and, beside it, the Gaussian approximation: the parabola on the
// fit coordinate that reaches the threshold at θ̂ ± 1.96 σ̂ — and a table of both intervals.
#include <algorithm>
#include <cmath>

#include "reports/report_context.h"

namespace maglev::reports {
namespace {

Cell NumCell(std::optional<double> v) { return {FormatNumber(v), "num"}; }

// An interval end: the number, or how the side ended when the profile did not cross.
Cell EndCell(const ProfileSide& s) {
  if (s.end) return NumCell(s.end);
  if (s.termination == "optimum_on_bound") return {"on the bound", "num"};
  return {"open (" + s.termination + ")", "warn"};
}

Cell VerdictCell(const std::string& verdict) {
  if (verdict == "identifiable") return {"identifiable", "pass"};
  if (verdict == "one_sided") return {"one-sided (optimum on a bound)", "warn"};
  if (verdict == "practically_non_identifiable") return {"practically non-identifiable", "fail"};
  return {verdict, "warn"};
}

double ToTheta(const ParameterProfile& p, double v) { return p.log_coordinate ? std::log(v) : v; }
double FromTheta(const ParameterProfile& p, double t) { return p.log_coordinate ? std::exp(t) : t; }

Plot ProfilePlot(const ParameterProfile& p, const LikelihoodProfiles& all) {
  Plot plot;
  plot.title = "profile of " + p.name;
  plot.xlabel = p.name + (p.unit.empty() ? "" : " [" + p.unit + "]") + (p.log_coordinate ? " (log scale)" : "");
  plot.ylabel = "2 (profile cost - optimum)";
  plot.width = 560;
  plot.height = 340;
  plot.log_x = p.log_coordinate;
  double xlo = p.value, xhi = p.value, dmax = all.threshold, dmin = 0.0;
  Series profile{"profile likelihood", {}, {}, SeriesStyle::kLine};
  profile.color = 1;
  Series marks{"", {}, {}, SeriesStyle::kPoints};
  marks.color = 1;
  for (const ProfilePoint& q : p.points) {
    if (!std::isfinite(q.value) || !std::isfinite(q.delta)) continue;
    profile.x.push_back(q.value);
    profile.y.push_back(q.delta);
    xlo = std::min(xlo, q.value);
    xhi = std::max(xhi, q.value);
    dmax = std::max(dmax, q.delta);
    dmin = std::min(dmin, q.delta);
  }
  marks.x = profile.x;
  marks.y = profile.y;
  const double ymax = 1.1 * dmax;
  Series gauss{"Gaussian: reaches it at +-1.96 sigma", {}, {}, SeriesStyle::kDashed};
  gauss.color = 3;
  if (p.std_error && p.gaussian_lower && p.gaussian_upper) {
    const double t0 = ToTheta(p, p.value);
    const double half = ToTheta(p, *p.gaussian_upper) - t0;  // 1.96 σ̂_θ
    const double tlo = std::min(ToTheta(p, xlo), ToTheta(p, *p.gaussian_lower));
    const double thi = std::max(ToTheta(p, xhi), ToTheta(p, *p.gaussian_upper));
    for (int k = 0; k <= 200 && half > 0.0; ++k) {
      const double t = tlo + (thi - tlo) * k / 200.0;
      const double d = all.threshold * std::pow((t - t0) / half, 2);
      if (d > ymax) continue;
      gauss.x.push_back(FromTheta(p, t));
      gauss.y.push_back(d);
      xlo = std::min(xlo, gauss.x.back());
      xhi = std::max(xhi, gauss.x.back());
    }
  }
  Series threshold{"threshold " + FormatNumber(all.threshold, 3) + " (" + all.rule + ")", {xlo, xhi},
                   {all.threshold, all.threshold}, SeriesStyle::kDashed};
  threshold.color = 7;
  Series ends{"likelihood-ratio interval", {}, {}, SeriesStyle::kOpenPoints};
  ends.color = 2;
  for (const ProfileSide* s : {&p.lower, &p.upper})
    if (s->end) {
      ends.x.push_back(*s->end);
      ends.y.push_back(all.threshold);
    }
  plot.series = {profile, marks, threshold, gauss, ends};
  plot.yrange = std::pair(std::min(dmin, 0.0) - 0.02 * ymax, ymax);
  if (xhi > xlo) plot.xrange = std::pair(xlo, xhi);
  return plot;
}

}  // namespace

void WriteProfilesSection(ReportContext& ctx) {
  ctx.html.BeginSection("profiles", "Profile likelihoods");
  bool any = false;
  for (const ResultFile* r : ctx.FitResults()) {
    const LikelihoodProfiles& all = r->doc.fit.profiles;
    if (all.parameters.empty()) continue;
    any = true;
    ctx.html.Subheading(std::string(KindName(r->kind)) + ": " + r->path);
    ctx.html.Paragraph(
        "Each parameter is held at a sequence of values on its fit coordinate (log p or p) while the other free "
        "parameters are re-optimised from the neighbouring point. The " + FormatNumber(100.0 * all.level, 3) +
        " % likelihood-ratio interval is where 2 (profile cost − optimum) crosses " + FormatNumber(all.threshold, 4) +
        " (" + all.rule + "); the Gaussian interval is θ̂ ± 1.96 σ̂ on the fit coordinate. A side whose profile stays "
        "below the threshold up to the bound or the step limit leaves the interval open there: the parameter is "
        "practically non-identifiable. Profiles took " + FormatNumber(all.seconds, 3) + " s.");
    std::vector<Row> rows;
    for (const ParameterProfile& p : all.parameters)
      rows.push_back({{p.name}, NumCell(p.value), EndCell(p.lower), EndCell(p.upper), NumCell(p.gaussian_lower),
                      NumCell(p.gaussian_upper), {p.unit}, VerdictCell(p.verdict),
                      NumCell(static_cast<double>(p.points.size())), NumCell(static_cast<double>(p.solves))});
    ctx.html.Table({"parameter", "value", "LR lower", "LR upper", "Gaussian lower", "Gaussian upper", "unit",
                    "verdict", "points", "solves"},
                   rows);
    for (const ParameterProfile& p : all.parameters) {
      std::string caption = "Profile likelihood of " + p.name + " from " + r->path + " (" +
                            FormatNumber(static_cast<double>(p.points.size())) + " points; lower side: " +
                            p.lower.message + "; upper side: " + p.upper.message + ").";
      if (!p.std_error) caption += " No standard error was reported, so no Gaussian approximation is drawn.";
      ctx.AddFigure(ProfilePlot(p, all), caption);
    }
  }
  if (!any) ctx.html.Note("No results with profile likelihoods were given (maglev identify --profile).");
  ctx.html.EndSection();
}

}  // namespace maglev::reports
