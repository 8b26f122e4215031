// maglev plan: which experiment pins down what (identify/experiment_plan.h). For each candidate
// of a plan file, the standard error every free parameter would get at the fitted model, from
// the expected Fisher information, with correlations and D-, A- and E-optimality scores; with
// --verify N, the sd that N simulated, refitted replicates achieve beside it; with --profiles,
// the expected profile interval of a poorly determined parameter; with --search, the best
// experiment within the rig's limits (design/experiment_search.h). docs/experiment_planning.md.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/plan_file.h"
#include "cli/validators.h"
#include "common/errors.h"
#include "common/progress.h"
#include "design/experiment_search.h"
#include "identify/experiment_plan.h"
#include "io/output_set.h"
#include "results/results_json.h"
#include "rig/registry.h"

namespace maglev::cli {
namespace {

struct PlanCliOptions {
  std::string model, candidates, search, from, out, json;
  int verify = 0;
  uint64_t seed = 1;
  std::optional<double> rtol;  // integration relative tolerance; absent: the rig's default (ring 1e-9, tuned-LC 1e-8)
  std::optional<double> profiles;  // relative σ̂ above which the expected profile is computed
};

std::string Percent(const std::optional<double>& relative) {
  if (!relative) return "not determined";
  std::ostringstream os;
  os << std::setprecision(3) << 100.0 * *relative << " %";
  return os.str();
}

std::string Number(double v, int digits = 4) {
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

std::string PlanCommandLine(const PlanCliOptions& o, double rtol) {
  std::ostringstream os;
  os << "maglev plan --model " << o.model;
  if (!o.from.empty()) os << " --from " << o.from;
  if (!o.candidates.empty()) os << " --candidates " << o.candidates;
  if (!o.search.empty()) os << " --search " << o.search;
  if (o.verify > 0) os << " --verify " << o.verify << " --seed " << o.seed;
  if (o.profiles) os << " --profiles " << Exact(*o.profiles);
  os << " --rtol " << Exact(rtol);
  if (!o.json.empty()) os << " --json " << o.json;
  return os.str();
}

PlannedCandidate ToPlanned(const identify::CandidateExperiment& e, const identify::CandidateOutcome& c) {
  const identify::PredictedPrecision& p = c.predicted;
  PlannedCandidate out;
  out.name = c.name;
  out.description = identify::DescribeCandidate(e);
  out.d_score = p.d_score;
  out.a_score = p.a_score;
  out.e_score = p.e_score;
  out.correlation = p.correlation;
  out.replicates = c.replicates;
  out.failed = c.failed;
  for (size_t j = 0; j < p.names.size(); ++j) {
    PlannedParameter q{p.names[j], p.units[j], p.values[j], p.std_error[j], std::nullopt, std::nullopt};
    if (j < c.achieved.size()) q.achieved = c.achieved[j];
    for (const identify::ExpectedProfile& x : c.profiles)
      if (x.name == q.name) q.profile = PredictedInterval{x.lower, x.upper, x.lower_termination, x.upper_termination};
    out.parameters.push_back(std::move(q));
  }
  return out;
}

std::string ProfileText(const PlannedParameter& p) {
  const PredictedInterval& i = *p.profile;
  std::ostringstream os;
  os << "expected 95 % profile interval ";
  if (i.width()) {
    os << "[" << Number(*i.lower) << ", " << Number(*i.upper) << "] " << p.unit << ", width " << Number(*i.width())
       << " (" << Number(100.0 * *i.width() / std::fabs(p.value), 3) << " % of the value)";
  } else {
    os << (i.lower ? Number(*i.lower) : "unbounded below") << " .. " << (i.upper ? Number(*i.upper) : "unbounded above")
       << " " << p.unit;
  }
  return os.str();
}

std::string PlanText(const PlanResult& r) {
  std::ostringstream text;
  text << "predicted relative standard errors at " << r.model << " (expected Fisher information)";
  if (r.verify > 0) text << "; [achieved by " << r.verify << " replicated fits]";
  text << "\n";
  for (const PlannedCandidate& c : r.candidates) {
    text << "\n" << c.name << ":  D = " << c.d_score << "  A = " << c.a_score << "  E = " << c.e_score << "\n  "
         << c.description << "\n";
    for (const PlannedParameter& p : c.parameters) {
      text << "  " << std::left << std::setw(10) << p.name << std::right << std::setw(16)
           << Percent(PlannedParameter::Relative(p.std_error, p.value));
      if (p.std_error) text << "  (+- " << Number(*p.std_error) << " " << p.unit << ")";
      if (p.achieved)
        text << "  [achieved " << Percent(PlannedParameter::Relative(p.achieved, p.value)) << ", "
             << c.replicates - c.failed << " fits]";
      text << "\n";
      if (p.profile) text << "  " << std::setw(10) << "" << "  " << ProfileText(p) << "\n";
    }
    // The strongest predicted correlation, the usual reason for a poor σ̂.
    double strongest = 0.0;
    std::string pair;
    for (size_t i = 0; i < c.correlation.size(); ++i)
      for (size_t j = i + 1; j < c.correlation[i].size(); ++j)
        if (c.correlation[i][j] && std::fabs(*c.correlation[i][j]) > std::fabs(strongest)) {
          strongest = *c.correlation[i][j];
          pair = c.parameters[i].name + "-" + c.parameters[j].name;
        }
    if (!pair.empty()) text << "  strongest correlation: " << pair << " " << Number(strongest, 3) << "\n";
    if (c.failed) text << "  " << c.failed << " of " << c.replicates << " replicate fits did not converge\n";
  }
  text << "\nbest by D (log det of the information, relative units): " << r.candidates[r.Best("D")].name
       << "\nbest by A (sum of relative variances): " << r.candidates[r.Best("A")].name
       << "\nbest by E (the worst direction's information): " << r.candidates[r.Best("E")].name << "\n";
  if (r.search) {
    const PlanSearch& s = *r.search;
    text << "\nsearch by " << s.criterion << ": " << s.choices << " integer/categorical combinations, " << s.evaluations
         << " predictions (" << s.method << ")\nchosen: " << r.candidates[s.chosen].description
         << (std::isfinite(s.min_gap) ? "\n  re-simulated: peak |i| " + Number(s.peak_current) + " A, gap " +
                                             Number(s.min_gap) + " .. " + Number(s.max_gap) + " m"
                                       : "\n  re-simulated peaks: |i1| " + Number(s.peak_current) + " A, z " +
                                             Number(s.peak_height) + " m")
         << "\n  as a candidate block to paste into a plan file:\n\n"
         << s.candidate_toml;
  }
  return text.str();
}

// InputError "<file>: key '<limit>': <why>" for a limit the starting experiment violates.
void CheckNominal(const std::string& path, const identify::CandidateExperiment& nominal, Rig& rig,
                  const design::ExperimentLimits& limits, double rtol, const identify::PlannedInput& input) {
  std::string why;
  try {
    why = design::ViolatedLimit(rig.Description(), nominal, identify::OutputRanges(rig, nominal, rtol, input), limits);
  } catch (const SolverError& e) {  // the nominal run itself fails (the gap closed)
    throw InputError(path + ": [nominal]: the nominal experiment cannot be run: " + e.what());
  }
  if (why.empty()) return;
  const size_t colon = why.find(": ");
  throw InputError(path + ": key '" + why.substr(0, colon) + "': the nominal experiment already violates it: " +
                   why.substr(colon + 2));
}

void RunPlan(const PlanCliOptions& o) {
  if (o.candidates.empty() && o.search.empty()) throw InputError("plan: give --candidates plan.toml, --search limits.toml or both");
  std::vector<std::string> inputs = {o.model};
  for (const std::string& f : {o.candidates, o.search, o.from})
    if (!f.empty()) inputs.push_back(f);
  OutputSet outputs(inputs);
  if (!o.out.empty()) outputs.Expect("--out", o.out);
  if (!o.json.empty()) outputs.Expect("--json", o.json);
  std::unique_ptr<Rig> rig = LoadRig(o.model);
  const identify::PlannedInput input = PlannedInputFor(o.model, *rig);
  const double rtol = o.rtol.value_or(rig->Description().rtol);
  std::optional<PlanFrom> from;
  if (!o.from.empty()) from = ReadPlanFrom(o.from);
  std::vector<std::string> free;
  std::vector<identify::CandidateExperiment> candidates;
  if (!o.candidates.empty()) {
    CandidatesFile file = ReadCandidatesFile(o.candidates, *rig, from, input);
    free = file.free;
    candidates = std::move(file.candidates);
  }
  std::optional<SearchFile> search;
  if (!o.search.empty()) {
    search = ReadSearchFile(o.search, *rig, from, input);
    if (!free.empty() && search->free != free)
      throw InputError(o.search + ": key 'free': differs from the free parameters of " + o.candidates);
    free = search->free;
    if (search->nominal) CheckNominal(o.search, *search->nominal, *rig, search->options.limits, rtol, input);
  }
  identify::PlanOptions plan;
  plan.free = free;
  plan.rtol = rtol;
  plan.verify = o.verify;
  plan.seed = o.seed;
  plan.profile_above = o.profiles;
  plan.input = input;

  PlanResult r;
  r.command = PlanCommandLine(o, rtol);
  r.model = o.model;
  r.inputs = inputs;
  r.from = o.from;
  r.free = free;
  r.verify = o.verify;
  r.seed = o.seed;
  Progress progress("plan");
  if (search) {
    const design::ExperimentSearchResult s = design::SearchExperiment(*rig, search->options, plan, &progress);
    for (const std::string& note : s.notes) std::cerr << "note: search: " << note << "\n";
    if (search->nominal) candidates.insert(candidates.begin(), *search->nominal);
    candidates.push_back(s.chosen);
    PlanSearch ps;
    ps.criterion = search->options.criterion;
    ps.method = s.method;
    ps.evaluations = s.evaluations;
    ps.choices = s.choices;
    ps.chosen = candidates.size() - 1;
    const RigDescription& d = rig->Description();
    const identify::OutputRange& position = s.ranges.at(design::PositionChannel(d));
    ps.peak_current = s.ranges.at(design::CurrentChannel(d)).Peak();
    if (design::PositionChannel(d) == "z") {
      ps.peak_height = position.max;
    } else {
      ps.peak_height = NAN;
      ps.min_gap = position.min;
      ps.max_gap = position.max;
    }
    ps.candidate_toml = identify::CandidateToml(s.chosen);
    r.search = ps;
  }
  const std::vector<identify::CandidateOutcome> outcomes = identify::PlanExperiments(*rig, candidates, plan, &progress);
  progress.Finish();
  for (size_t k = 0; k < outcomes.size(); ++k) r.candidates.push_back(ToPlanned(candidates[k], outcomes[k]));

  const std::string text = PlanText(r);
  std::cout << text;
  if (!o.out.empty()) outputs.Add(o.out, text);
  if (!o.json.empty()) outputs.Add(o.json, ToJsonText(r));
  outputs.Commit();
  if (!o.out.empty()) std::cout << "plan written to " << o.out << "\n";
  if (!o.json.empty()) std::cout << "results written to " << o.json << "\n";
}

}  // namespace

void RegisterPlan(CLI::App& app) {
  auto o = std::make_shared<PlanCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan the next experiment: for each candidate of a plan file (TOML: free = [names];\n"
      "[[candidate]] name, V_rms = [V, ...] (ring) or amplitude = [V, ...], excitation = step|chirp|\n"
      "multisine, band = [Hz, Hz] (tuned-LC: a signal on the supply amplitude), duration [s],\n"
      "rate [Hz], noise = \"i1=0.05,z=0.001\"\n"
      "(the channels measured and their noise sd) or channels = [\"i1\", \"z\"] (noise from --from),\n"
      "rates = \"z=120\" (a slower channel, Hz), repeats), the standard error and correlations each\n"
      "free parameter would get at the model's values, from the expected Fisher information, with\n"
      "D-, A- and E-optimality scores; --verify N checks the prediction by fitting N simulated\n"
      "replicates; --search limits.toml chooses the best experiment within peak-current, height\n"
      "(ring) or gap-range (tuned-LC), duration and run limits (NLopt). docs/experiment_planning.md.");
  cmd->add_option("--model", o->model, "the fitted model file (its values are the truth of the plan)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--candidates", o->candidates, "plan file of candidate experiments (TOML)")->check(CLI::ExistingFile);
  cmd->add_option("--search", o->search, "search file: ranges, limits and the criterion (TOML)")->check(CLI::ExistingFile);
  cmd->add_option("--from", o->from,
                  "maglev identify results JSON: its free parameters and channel noise")
      ->check(CLI::ExistingFile);
  cmd->add_option("--verify", o->verify, "fit this many simulated replicates of each candidate")
      ->check(CLI::Range(0, 10000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the replicates' noise")->capture_default_str();
  cmd->add_option("--profiles", o->profiles,
                  "expected 95 % profile interval of parameters above this relative sd (e.g. 0.5)")
      ->check(PositiveUpTo(1e6));
  cmd->add_option("--rtol", o->rtol, "integration relative tolerance (default: the rig's, ring 1e-9, tuned-LC 1e-8)")
      ->check(Within(1e-12, 1e-3));
  cmd->add_option("--out", o->out, "also write the table to this text file");
  cmd->add_option("--json", o->json, "results JSON (atomic; maglev report --results draws it)");
  cmd->callback([o] { RunPlan(*o); });
}

}  // namespace maglev::cli
