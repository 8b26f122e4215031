// Section "heights": equilibrium height against supply voltage — measured (the heights of a
// semi-empirical fit), the equilibrium results' perturbation (eq 44) and periodic (exact)
// heights, and both computed over a voltage sweep for every ring model of the report.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "reports/report_context.h"
#include "reports/series_data.h"
#include "ring/ring_equilibrium.h"

namespace maglev::reports {
namespace {

namespace fs = std::filesystem;
constexpr int kSweepPoints = 41;

// Where two ring models of the report predict the equilibrium differently: each model's
// periodic height at the measured voltages against the measured heights (rms), and how far
// apart the models are there, against the measured heights' scatter about their own fit.
void CompareModelsOnHeights(ReportContext& ctx, const std::vector<double>& v, const std::vector<double>& z,
                            std::optional<double> scatter) {
  if (v.empty() || ctx.rigs.rings.size() < 2) return;
  struct Prediction {
    std::string label;
    std::vector<double> z;
    double rms = NAN;
  };
  std::vector<Prediction> predictions;
  for (const RingVariant& rig : ctx.rigs.rings) {
    Prediction p{rig.label, {}, NAN};
    double sse = 0.0;
    for (size_t k = 0; k < v.size(); ++k) {
      double zk = NAN;
      try {
        zk = SolveRingEquilibrium(rig.model, v[k]).z0_periodic.value_or(NAN);
      } catch (const SolverError&) {
      }
      p.z.push_back(zk);
      sse += (zk - z[k]) * (zk - z[k]);
    }
    p.rms = std::sqrt(sse / static_cast<double>(v.size()));
    predictions.push_back(p);
  }
  std::vector<Row> rows;
  size_t best = 0;
  for (size_t a = 0; a < predictions.size(); ++a) {
    if (!(predictions[a].rms >= predictions[best].rms) && std::isfinite(predictions[a].rms)) best = a;
    if (!std::isfinite(predictions[best].rms)) best = a;
  }
  for (size_t a = 0; a < predictions.size(); ++a) {
    double widest = 0.0;  // the largest gap to the best model at a measured voltage
    for (size_t k = 0; k < v.size(); ++k) widest = std::max(widest, std::fabs(predictions[a].z[k] - predictions[best].z[k]));
    std::string in_scatter = "—";
    if (scatter && *scatter > 0.0 && a != best) in_scatter = FormatNumber(widest / *scatter, 3);
    rows.push_back({{predictions[a].label}, {FormatNumber(1e3 * predictions[a].rms, 4) + " mm", "num"},
                    {a == best ? "—" : FormatNumber(1e3 * widest, 4) + " mm", "num"}, {in_scatter, "num"},
                    a == best ? Cell{"closest to the measured heights", "pass"} : Cell{""}});
  }
  ctx.html.Paragraph("The ring models predict the equilibrium heights at the " + std::to_string(v.size()) +
                     " measured voltages (exact periodic state, computed now) as follows. Trust the model "
                     "closest to the measured heights for equilibrium heights; a model whose heights differ "
                     "from it by many times the heights' scatter (the semi-empirical fit's rms residual in V over γ" +
                     (scatter ? ", " + FormatNumber(1e3 * *scatter, 3) + " mm" : "") +
                     ") disagrees with these data, however well it fits its own.");
  ctx.html.Table({"model", "rms (predicted − measured)", "largest gap to the closest model", "gap / scatter", ""},
                 rows);
}

// Each pair of fitted ring models: its heights ± σ at every measured voltage, the gap in
// combined σ, and the verdict sentence.
void CompareAgainstUncertainties(ReportContext& ctx) {
  for (const HeightComparison& c : ctx.HeightComparisons()) {
    std::vector<Row> rows;
    const auto cell = [](const HeightPrediction& p) {
      return Cell{FormatNumber(1e3 * p.z, 5) + (p.sigma ? " ± " + FormatNumber(1e3 * *p.sigma, 2) : "") + " mm", "num"};
    };
    for (size_t k = 0; k < c.V_rms.size(); ++k) {
      const double s = c.sigmas[k];
      rows.push_back({{FormatNumber(c.V_rms[k], 4), "num"}, cell(c.za[k]), cell(c.zb[k]),
                      {FormatNumber(1e3 * (c.za[k].z - c.zb[k].z), 3) + " mm", "num"},
                      {std::isfinite(s) ? FormatNumber(s, 3) : "—", "num"},
                      !std::isfinite(s) ? Cell{""}
                      : s > kDisagreeSigmas ? Cell{"disagree", "fail"} : Cell{"consistent", "pass"}});
    }
    ctx.html.Paragraph("Two fitted models of the same quantity, against their uncertainties: each height's standard "
                       "error is propagated from its fit's parameter covariance (delta method, central differences "
                       "of the periodic equilibrium height with a step of each parameter's σ̂); the gap is "
                       "|Δz| / √(σ_a² + σ_b²), and beyond " + FormatNumber(kDisagreeSigmas, 2) + " they disagree.");
    ctx.html.Table({"V_rms [V]", c.a, c.b, "Δz", "|Δz| / σ", ""}, rows);
    if (c.disagree) ctx.html.Warning(c.verdict);
    else ctx.html.Paragraph(c.verdict);
  }
}

}  // namespace

void WriteHeightsSection(ReportContext& ctx) {
  ctx.html.BeginSection("heights", "Equilibrium height against V_rms");
  Plot p;
  p.title = "equilibrium height";
  p.xlabel = "V_rms [V]";
  p.ylabel = "z0 [m]";
  double v_lo = HUGE_VAL, v_hi = -HUGE_VAL;
  auto cover = [&](double v) {
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  };
  std::vector<std::string> sources;
  const MeasuredHeights measured = ReadMeasuredHeights(ctx.results);
  for (const ResultFile* r : ctx.OfKind(ResultKind::kFitSemiEmpirical)) {
    const std::vector<const RecordedInput*> csv = r->InputsWithExtension(".csv");
    if (csv.empty() || csv.front()->resolved.empty()) continue;
    Series s{"measured (" + fs::path(csv.front()->recorded).filename().string() + ")", {}, {}, SeriesStyle::kCrosses};
    ColumnPairs(ReadCsv(csv.front()->resolved), "V_rms", "z", &s.x, &s.y);
    for (double v : s.x) cover(v);
    p.series.push_back(s);
    sources.push_back(csv.front()->recorded);
  }
  for (const ResultFile* r : ctx.OfKind(ResultKind::kRingEquilibrium)) {
    Series pert{"eq 44 (" + r->label + ")", {}, {}, SeriesStyle::kOpenPoints};
    Series per{"periodic (" + r->label + ")", {}, {}, SeriesStyle::kPoints};
    for (const RingEquilibrium& e : r->doc.ring_equilibrium.equilibria) {
      cover(e.V_rms);
      if (e.z0_perturbation) {
        pert.x.push_back(e.V_rms);
        pert.y.push_back(*e.z0_perturbation);
      }
      if (e.z0_periodic) {
        per.x.push_back(e.V_rms);
        per.y.push_back(*e.z0_periodic);
      }
    }
    p.series.push_back(pert);
    p.series.push_back(per);
    sources.push_back(r->path);
  }
  if (!ctx.rigs.rings.empty()) {
    if (!(v_lo < v_hi)) {  // no voltages in the results: around the first rig's supply
      v_lo = 0.75 * ctx.rigs.rings.front().model.supply.V_rms;
      v_hi = 1.5 * ctx.rigs.rings.front().model.supply.V_rms;
    }
    const double lo = v_lo - 0.05 * (v_hi - v_lo), hi = v_hi + 0.05 * (v_hi - v_lo);
    size_t failures = 0;
    for (const RingVariant& rig : ctx.rigs.rings) {
      Series pert{rig.label + ": eq 44", {}, {}, SeriesStyle::kDashed};
      Series per{rig.label + ": periodic", {}, {}, SeriesStyle::kLine};
      for (int k = 0; k < kSweepPoints; ++k) {
        const double v = lo + (hi - lo) * k / (kSweepPoints - 1);
        try {
          const RingEquilibrium eq = SolveRingEquilibrium(rig.model, v);
          pert.x.push_back(v);
          pert.y.push_back(eq.z0_perturbation.value_or(NAN));
          per.x.push_back(v);
          per.y.push_back(eq.z0_periodic.value_or(NAN));
        } catch (const SolverError&) {
          ++failures;  // counted and reported below
        }
      }
      p.series.push_back(pert);
      p.series.push_back(per);
      sources.push_back(rig.origin);
      ctx.Step("height sweep " + rig.label);
    }
    if (failures)
      ctx.html.Warning(std::to_string(failures) + " voltages of the sweep had no equilibrium solution "
                       "(the solver failed there); they are left out of the curves.");
  }
  if (!p.HasData()) {
    ctx.html.Note("No ring equilibrium, semi-empirical fit or ring model among the results.");
  } else {
    std::string caption = "Lines: computed by maglev (SolveRingEquilibrium, eq 44 and exact periodic state) "
                          "for each ring model; markers: from the results. Sources: ";
    for (size_t k = 0; k < sources.size(); ++k) caption += (k ? "; " : "") + sources[k];
    ctx.AddFigure(p, caption + ". Look at the markers against the lines: the model whose solid line runs "
                           "through the measured crosses is the one these heights support.");
    CompareModelsOnHeights(ctx, measured.V_rms, measured.z, measured.scatter);
    CompareAgainstUncertainties(ctx);
  }
  ctx.html.EndSection();
}

}  // namespace maglev::reports
