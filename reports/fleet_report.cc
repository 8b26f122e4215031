#include "reports/fleet_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "common/errors.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "reports/html.h"
#include "reports/plot.h"
#include "reports/result_file.h"

namespace maglev::reports {
namespace {

namespace fs = std::filesystem;

struct RunFit {
  std::string path;
  FitReport fit;
};

using Fleet = std::map<std::string, std::map<std::string, RunFit>>;  // rig → run → fit, sorted

Fleet ReadFleet(const std::vector<std::string>& paths) {
  Fleet fleet;
  for (const std::string& path : paths) {
    ResultFile r = LoadResultFile(path);
    if (!IsFitKind(r.kind) || r.doc.fit.termination == "VALIDATION")
      throw InputError(path + ": a fleet report reads fit results (identify, fit); this is " + KindName(r.kind));
    const fs::path p = fs::absolute(path).lexically_normal();
    const std::string run = p.parent_path().filename().string(), rig = p.parent_path().parent_path().filename().string();
    if (run.empty() || rig.empty())
      throw InputError(path + ": a fleet result lives in <rig>/<run>/ folders (as `maglev batch plan` writes them)");
    if (fleet[rig].count(run))
      throw InputError(path + ": rig " + rig + " run " + run + " has a second fit result (" + fleet[rig][run].path + ")");
    fleet[rig][run] = {path, std::move(r.doc.fit)};
  }
  return fleet;
}

const FitParameter* Free(const FitReport& f, const std::string& name) {
  for (const FitParameter& p : f.parameters)
    if (p.name == name && !p.fixed) return &p;
  return nullptr;
}

std::vector<ParameterDrift> Drifts(const Fleet& fleet, double threshold) {
  std::vector<ParameterDrift> out;
  for (const auto& [rig, runs] : fleet) {
    if (runs.size() < 2) continue;
    const auto& [first_run, first] = *runs.begin();
    const auto& [latest_run, latest] = *runs.rbegin();
    for (const FitParameter& p : latest.fit.parameters) {
      const FitParameter* q = Free(first.fit, p.name);
      if (p.fixed || !q || !p.std_error || !q->std_error) continue;
      ParameterDrift d{rig, p.name, p.unit, first_run, latest_run, q->value, p.value, *q->std_error, *p.std_error};
      d.sigmas = (d.latest - d.first) / std::hypot(d.sigma_first, d.sigma_latest);
      d.drifted = std::fabs(d.sigmas) > threshold;
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace

bool FleetOutcome::drifted() const {
  return std::any_of(drifts.begin(), drifts.end(), [](const ParameterDrift& d) { return d.drifted; });
}

FleetOutcome WriteFleetReport(const FleetReportOptions& o) {
  if (o.results.empty()) throw InputError("report --fleet: give the fleet's results files");
  if (!(o.drift_sigma > 0.0) || !std::isfinite(o.drift_sigma)) throw InputError("--drift-sigma: must be > 0");
  const Fleet fleet = ReadFleet(o.results);
  FleetOutcome outcome;
  outcome.results = o.results.size();
  outcome.rigs = fleet.size();
  outcome.drifts = Drifts(fleet, o.drift_sigma);
  Progress progress("fleet report", o.progress);

  HtmlDocument html(o.title);
  html.BeginSection("fleet", "Fleet: " + std::to_string(fleet.size()) + " rigs, " + std::to_string(o.results.size()) +
                                 " results");
  // The worst drift of each rig, drifted rigs first.
  std::map<std::string, const ParameterDrift*> worst;
  for (const ParameterDrift& d : outcome.drifts)
    if (!worst.count(d.rig) || std::fabs(d.sigmas) > std::fabs(worst[d.rig]->sigmas)) worst[d.rig] = &d;
  std::vector<std::string> order;
  for (const auto& [rig, runs] : fleet) order.push_back(rig);
  std::stable_sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
    const double da = worst.count(a) ? std::fabs(worst[a]->sigmas) : -1.0, db = worst.count(b) ? std::fabs(worst[b]->sigmas) : -1.0;
    return da > db;
  });
  std::vector<Row> rows;
  size_t drifted_rigs = 0;
  for (const std::string& rig : order) {
    const auto& runs = fleet.at(rig);
    std::string latest, drifted;
    for (const FitParameter& p : runs.rbegin()->second.fit.parameters)
      if (!p.fixed) latest += (latest.empty() ? "" : "; ") + p.name + " = " + FormatNumber(p.value, 5) +
                              (p.std_error ? " ± " + FormatNumber(*p.std_error, 2) : "") + " " + p.unit;
    for (const ParameterDrift& d : outcome.drifts)
      if (d.rig == rig && d.drifted)
        drifted += (drifted.empty() ? "" : "; ") + d.parameter + " " + FormatNumber(d.first, 5) + " → " +
                   FormatNumber(d.latest, 5) + " " + d.unit + " (" + FormatNumber(d.sigmas, 3) + " σ)";
    drifted_rigs += !drifted.empty();
    const Cell verdict = runs.size() < 2 ? Cell{"one run: no trend"}
                         : drifted.empty() ? Cell{"steady", "pass"} : Cell{"DRIFTED", "fail"};
    rows.push_back({{rig}, verdict, {std::to_string(runs.size()), "num"}, {runs.rbegin()->first},
                    {worst.count(rig) ? worst[rig]->parameter + " " + FormatNumber(worst[rig]->sigmas, 3) + " σ" : "—", "num"},
                    {drifted.empty() ? "—" : drifted}, {latest}});
  }
  const std::string summary = std::to_string(drifted_rigs) + " of " + std::to_string(fleet.size()) +
                              " rigs drifted: a parameter moved from the rig's first run to its latest by more than " +
                              FormatNumber(o.drift_sigma, 3) + " times the combined standard error √(σ_first² + σ_latest²).";
  if (drifted_rigs) html.Warning(summary);
  else html.Paragraph(summary);
  html.Table({"rig", "verdict", "runs", "latest run", "largest drift", "drifted parameters", "latest parameters"}, rows,
             "fleet-table");
  html.EndSection();

  // Trends: one figure per free parameter, every rig's value over its runs with ±σ dashed.
  html.BeginSection("trends", "Trends of every parameter");
  std::set<std::string> labels;
  std::map<std::string, std::string> units;
  for (const auto& [rig, runs] : fleet)
    for (const auto& [run, f] : runs) {
      labels.insert(run);
      for (const FitParameter& p : f.fit.parameters)
        if (!p.fixed) units[p.name] = p.unit;
    }
  const std::vector<std::string> runs_sorted(labels.begin(), labels.end());
  std::string axis = "x: run ";
  for (size_t k = 0; k < runs_sorted.size(); ++k) axis += (k ? ", " : "") + std::to_string(k + 1) + " = " + runs_sorted[k];
  size_t done = 0;
  for (const auto& [name, unit] : units) {
    Plot plot;
    plot.title = name;
    plot.xlabel = "run";
    plot.ylabel = name + " [" + unit + "]";
    int colour = 0;
    for (const std::string& rig : order) {
      ++colour;
      Series value{rig, {}, {}, SeriesStyle::kLine, colour}, hi{"", {}, {}, SeriesStyle::kDashed, colour},
          lo{"", {}, {}, SeriesStyle::kDashed, colour};
      for (const auto& [run, f] : fleet.at(rig)) {
        const FitParameter* p = Free(f.fit, name);
        if (!p) continue;
        const double x = 1.0 + static_cast<double>(std::lower_bound(runs_sorted.begin(), runs_sorted.end(), run) - runs_sorted.begin());
        value.x.push_back(x), value.y.push_back(p->value);
        if (p->std_error) hi.x.push_back(x), hi.y.push_back(p->value + *p->std_error), lo.x.push_back(x), lo.y.push_back(p->value - *p->std_error);
      }
      plot.series.push_back(value);
      plot.series.push_back(hi);
      plot.series.push_back(lo);
    }
    if (plot.HasData()) {
      html.Figure(RenderPlot(plot, "fleet" + std::to_string(++outcome.figures) + "_"),
                  name + " of every rig over its runs (solid), with ±1 σ̂ (dashed, same colour). " + axis +
                      ". Look for a line that leaves its own band: that rig's " + name + " changed.");
    }
    progress.Update(static_cast<double>(++done) / static_cast<double>(units.size()), name);
  }
  html.EndSection();
  progress.Finish();
  WriteFileAtomically(o.out, html.Finish());
  outcome.written = true;
  return outcome;
}

}  // namespace maglev::reports
