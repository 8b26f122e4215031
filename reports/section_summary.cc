// Section "summary", the report's first screen: per result what was fitted to what, the fitted
// values with 95 % intervals, the goodness-of-fit verdict, every warning in plain words with
// what to do, the design verdict with the reason for a gain on a bound, and the regression
// verdict. The details follow in the other sections.
#include <cmath>
#include <map>
#include <set>

#include "reports/goal_table.h"
#include "reports/report_context.h"
#include "tuned_lc/characteristic.h"

namespace maglev::reports {
namespace {

// A warning kind in plain words: what it means for the numbers above it.
const char* PlainTitle(const std::string& kind) {
  static const std::map<std::string, const char*> titles = {
      {"misfit", "The model does not explain these data to their noise level"},
      {"at_bound", "A parameter stopped on the edge of its search range"},
      {"no_effect", "A parameter has no effect on the data"},
      {"rank_deficient", "Some parameters cannot be told apart by these data"},
      {"poor_direction", "Only a combination of some parameters is pinned down"},
      {"poorly_determined", "A parameter is poorly determined"},
      {"correlated", "Parameters are strongly correlated"},
      {"local_minima", "The fit has more than one minimum"},
      {"starts_disagree", "Different starts found different answers of equal quality"},
      {"practically_non_identifiable", "The data do not bound a parameter (profile likelihood)"},
      {"profile_better_optimum", "A profile found a better fit than the reported one"},
      {"integration_error", "The integration tolerance limits the fitted values"},
  };
  const auto it = titles.find(kind);
  return it == titles.end() ? "Warning" : it->second;
}

// "a.csv, b.csv" of the recorded inputs ending in `extension`.
std::string InputNames(const ResultFile& r, const std::string& extension) {
  std::string names;
  for (const RecordedInput* in : r.InputsWithExtension(extension))
    names += (names.empty() ? "" : ", ") + in->recorded;
  return names;
}

// The fit's free parameters with value, 95 % interval and a plain status.
void ParameterTable(ReportContext& ctx, const FitReport& f) {
  std::vector<Row> rows;
  std::set<std::string> poorly;
  for (const IdentifiabilityWarning& w : f.identifiability)
    if (w.kind == "poorly_determined" || w.kind == "practically_non_identifiable" || w.kind == "rank_deficient" ||
        w.kind == "no_effect")
      poorly.insert(w.parameters.begin(), w.parameters.end());
  std::map<std::string, const ConfidenceInterval*> intervals;
  if (f.intervals)
    for (const ConfidenceInterval& i : f.intervals->intervals) intervals[i.name] = &i;
  std::map<std::string, const ParameterProfile*> profiles;
  for (const ParameterProfile& p : f.profiles.parameters) profiles[p.name] = &p;
  for (const FitParameter& p : f.parameters) {
    if (p.fixed) continue;
    std::string interval = "—", how;
    if (const auto q = profiles.find(p.name); q != profiles.end() && q->second->lower.end && q->second->upper.end) {
      interval = "[" + FormatNumber(*q->second->lower.end) + ", " + FormatNumber(*q->second->upper.end) + "]";
      how = "profile likelihood";
    } else if (const auto i = intervals.find(p.name); i != intervals.end()) {
      interval = "[" + FormatNumber(i->second->lower) + ", " + FormatNumber(i->second->upper) + "]";
      how = f.intervals->distribution == "student_t" ? "Student t, ν = " + FormatNumber(f.intervals->dof) : "normal, σ given";
    } else if (p.std_error && p.at_bound.empty()) {
      interval = "[" + FormatNumber(p.value - 1.96 * *p.std_error) + ", " + FormatNumber(p.value + 1.96 * *p.std_error) + "]";
      how = "± 1.96 σ̂";
    }
    Cell status{"determined", "pass"};
    if (!p.at_bound.empty()) status = {"on its " + p.at_bound + " bound", "warn"};
    else if (!p.identifiable || !p.std_error) status = {"not determined by the data", "fail"};
    else if (poorly.count(p.name)) status = {"poorly determined", "warn"};
    rows.push_back({{p.name}, {FormatNumber(p.value), "num"}, {interval, "num"}, {how}, {p.unit}, status});
  }
  if (rows.empty()) return;
  ctx.html.Table({"parameter", "value", "95 % interval", "interval from", "unit", "status"}, rows);
}

// The goodness-of-fit verdict over the channels: one sentence.
std::string GoodnessVerdict(const FitReport& f, bool validation) {
  std::vector<std::string> misfit;
  size_t assessed = 0;
  for (const ChannelStatistics& c : f.channels) {
    if (!c.goodness) continue;
    ++assessed;
    if (c.goodness->misfit) misfit.push_back(c.channel + " of " + c.source);
  }
  if (assessed == 0) return "";
  if (misfit.empty())
    return std::string(validation ? "Prediction: " : "Goodness of fit: ") + "every channel (" + std::to_string(assessed) +
           ") is consistent with its noise.";
  std::string list;
  for (const std::string& m : misfit) list += (list.empty() ? "" : "; ") + m;
  return std::string(validation ? "Prediction: the model does not predict " : "Goodness of fit: the model does not explain ") +
         list + " within the noise (" + std::to_string(misfit.size()) + " of " + std::to_string(assessed) +
         " channels)" + (validation ? "." : ", so the intervals above understate the error.");
}

void FitSummary(ReportContext& ctx, const ResultFile& r) {
  const FitReport& f = r.doc.fit;
  size_t free = 0;
  for (const FitParameter& p : f.parameters) free += !p.fixed;
  const bool validation = f.termination == "VALIDATION";  // maglev validate: nothing fitted
  std::string what = std::string(KindName(r.kind)) + " (" + r.path + "): ";
  const std::string data = InputNames(r, ".csv"), model = InputNames(r, ".toml");
  if (validation) what += "the model " + model + " predicts " + data + " with nothing fitted";
  else what += std::to_string(free) + " free parameter(s) fitted to " + (data.empty() ? "its data" : data) +
               (model.empty() ? "" : ", starting from " + model);
  if (!f.converged && !validation) {
    ctx.html.Warning(what + ". The fit did NOT converge (" + f.termination + ": " + f.message +
                     "); its numbers are not an estimate.");
    return;
  }
  ctx.html.Paragraph(what + ".");
  if (!validation) ParameterTable(ctx, f);
  if (const std::string verdict = GoodnessVerdict(f, validation); !verdict.empty()) {
    if (verdict.find("does not") != std::string::npos) ctx.html.Warning(verdict);
    else ctx.html.Paragraph(verdict);
  }
  std::vector<Row> rows;
  for (const IdentifiabilityWarning& w : f.identifiability)
    rows.push_back({{PlainTitle(w.kind), "warn"}, {w.message}, {w.remedy}});
  if (!rows.empty()) ctx.html.Table({"warning", "what the data say", "what to do"}, rows);
  else if (!validation) ctx.html.Paragraph("No warnings: every free parameter is determined by the data.");
}

// Why a gain sits on a bound, computed: the margin a step inside the box would give.
std::string BoundReason(const SignDesign& d, const TunedLcDesignBounds& b, const TunedLcParameters& p) {
  std::vector<std::string> on;
  const auto at = [](double v, double bound) { return std::fabs(v - bound) <= 1e-9 * std::max(1.0, std::fabs(bound)); };
  if (at(d.gains.Kp, b.Kp_min)) on.push_back("K_p on its lower bound " + FormatNumber(b.Kp_min) + " V/A²");
  if (at(d.gains.Kp, b.Kp_max)) on.push_back("K_p on its upper bound " + FormatNumber(b.Kp_max) + " V/A²");
  if (at(d.gains.T, b.T_min)) on.push_back("T on its lower bound " + FormatNumber(b.T_min) + " s");
  if (at(d.gains.T, b.T_max)) on.push_back("T on its upper bound " + FormatNumber(b.T_max) + " s");
  if (d.gains.n == b.n_min) on.push_back("n on its lower bound " + std::to_string(b.n_min));
  if (d.gains.n == b.n_max) on.push_back("n on its upper bound " + std::to_string(b.n_max));
  if (on.empty()) return "";
  std::string text;
  for (const std::string& s : on) text += (text.empty() ? "" : ", ") + s;
  if (on.size() == 1 && at(d.gains.Kp, b.Kp_min)) {
    TunedLcGains inside = d.gains;
    inside.Kp = b.Kp_min + 0.01 * (b.Kp_max - b.Kp_min);
    const double nudged = AnalyseModes(p, inside).spectral_abscissa;
    return text + ": the margin is largest with no proportional gain — at K_p = " + FormatNumber(inside.Kp, 3) +
           " V/A² (1 % into its range, T and n as designed) the abscissa would be " + FormatNumber(nudged, 4) +
           " 1/s instead of " + FormatNumber(d.modes.spectral_abscissa, 4) + " 1/s (computed now), so the lead term "
           "(T, n) alone stabilises best";
  }
  return text + (on.size() >= 3 ? ": every gain pressed against the search box, so the best design of this sign, "
                                  "if any, lies outside it"
                                : ": the optimum may lie beyond the box");
}

void DesignSummary(ReportContext& ctx, const ResultFile& r) {
  const DesignResult& d = r.doc.design;
  const LcRig* rig = nullptr;
  for (const RecordedInput& in : r.inputs)
    if (!in.resolved.empty() && (rig = ctx.rigs.FindLc(in.resolved))) break;
  ctx.html.Paragraph("design (" + r.path + "): NLopt search of the gains (K_p, T, n) for the largest stability "
                     "margin over " + std::to_string(d.search.parameter_sets) + " parameter set(s).");
  std::vector<Row> rows;
  for (size_t k = 0; k < d.search.by_sign.size(); ++k) {
    const SignDesign& s = d.search.by_sign[k];
    std::string why = rig ? BoundReason(s, rig->model.design, rig->model.nominal) : "";
    if (!rig) why = "(the model file is not at hand, so the bounds are not checked)";
    const Cell verdict = s.feasible ? Cell{k == d.search.best ? "stabilising: chosen" : "stabilising", "pass"}
                                    : Cell{"no stabilising gains found", "fail"};
    const LoopMargins& m = s.worst_margins;
    const bool margins = m.problem.empty();
    rows.push_back({{std::to_string(s.sign) + (s.sign == d.model_sign ? " (model file's)" : "")}, verdict,
                    {FormatNumber(s.gains.Kp), "num"}, {FormatNumber(s.gains.T), "num"},
                    {std::to_string(s.gains.n), "num"}, {FormatNumber(s.spectral_abscissa, 5), "num"},
                    {margins ? FormatNumber(m.Ms, 4) : "—", "num"},
                    {margins ? FormatNumber(m.gain_margin_up_db, 3) + " / " + FormatNumber(m.gain_margin_down_db, 3) : "—", "num"},
                    {margins ? FormatNumber(m.phase_margin_deg, 3) : "—", "num"}, {why}});
  }
  ctx.html.Table({"sign", "verdict", "K_p [V/A²]", "T [s]", "n", "worst abscissa [1/s]", "Ms", "gain margin up / down [dB]",
                  "phase margin [°]", "why a gain is on a bound"},
                 rows);
  if (!d.checks.empty())
    ctx.html.Paragraph("Goals of the chosen sign (margins of the loop broken at the supply amplitude E, beside the "
                       "paper's criterion, the spectral abscissa): " + GoalVerdicts(d.checks) + ".");
  if (!d.search.feasible()) ctx.html.Warning("No design stabilises the rig within the bounds: widen them or change the rig.");
  if (d.verify) {
    if (d.verify->decays) ctx.html.Paragraph("The chosen gains pass the nonlinear simulation check: the gap's "
                                             "oscillation decays (see Verification).");
    else ctx.html.Warning("The chosen gains FAIL the nonlinear simulation check: the gap's oscillation does not "
                          "decay (see Verification).");
  }
}

// One line per ball levitator design: the worst spectral radius before (model file's gains)
// and after, and each goal's verdict (measured in the nonlinear loop with --verify, else the
// design's own checks); the verdict passes only when every goal holds.
void BallDesignSummary(ReportContext& ctx, const ResultFile& r) {
  const BallDesignResult& d = r.doc.ball_design;
  std::string verdict = "not verified (run maglev design with --verify); goals at the design: " + GoalVerdicts(d.checks);
  if (d.verify)
    verdict = std::string(d.verify->passes ? "verification passes, every goal met" : "verification FAILS") +
              " in the nonlinear loop: " + GoalVerdicts(d.verify->checks);
  const std::string line =
      "ball design (" + r.path + "): worst spectral radius " + FormatNumber(d.model_worst_radius, 5) + " → " +
      FormatNumber(d.worst_radius, 5) + " (model file's gains → designed, over " +
      std::to_string(d.parameter_sets) + " parameter set(s)); " + verdict + " (details: Nonlinear verification)" +
      (d.failure.empty() ? "." : "; FAILED: " + d.failure + ".");
  if (d.failure.empty()) ctx.html.Paragraph(line);
  else ctx.html.Warning(line);
}

}  // namespace

void WriteSummarySection(ReportContext& ctx) {
  ctx.html.BeginSection("summary", "Summary");
  if (ctx.compared) {
    bool failed = false;
    for (const Verdict& v : ctx.verdicts) failed = failed || v.failed();
    const std::string line = "Regression against the baseline: " + VerdictSummary(ctx.verdicts) + " (details: Regression).";
    if (failed) ctx.html.Warning(line);
    else ctx.html.Paragraph(line);
  }
  bool any = false;
  for (const ResultFile& r : ctx.results) {
    if (IsFitKind(r.kind)) {
      FitSummary(ctx, r);
      any = true;
    } else if (r.kind == ResultKind::kDesign) {
      DesignSummary(ctx, r);
      any = true;
    } else if (r.kind == ResultKind::kBallDesign) {
      BallDesignSummary(ctx, r);
      any = true;
    } else if (r.kind == ResultKind::kPlan) {
      const PlanResult& p = r.doc.plan;
      ctx.html.Paragraph("plan (" + r.path + "): " + std::to_string(p.candidates.size()) +
                         " candidate experiment(s); best by D: " + p.candidates[p.Best("D")].name + ", by A: " +
                         p.candidates[p.Best("A")].name + ", by E: " + p.candidates[p.Best("E")].name +
                         " (details: Experiment plan).");
      any = true;
    }
  }
  // Two models of the same quantity: the fitted rings' equilibrium heights against their uncertainties.
  for (const HeightComparison& c : ctx.HeightComparisons()) {
    const std::string line = "Equilibrium heights: " + c.verdict + " (details: Equilibrium height against V_rms.)";
    if (c.disagree) ctx.html.Warning(line);
    else ctx.html.Paragraph(line);
  }
  if (!any) ctx.html.Note("These results hold no fit, design or plan; the sections below show them.");
  ctx.html.EndSection();
}

}  // namespace maglev::reports
