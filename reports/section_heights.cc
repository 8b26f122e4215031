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
    ctx.AddFigure(p, caption + ".");
  }
  ctx.html.EndSection();
}

}  // namespace maglev::reports
