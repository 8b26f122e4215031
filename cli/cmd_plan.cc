// maglev plan: which experiment pins down what (identify/experiment_plan.h). For each candidate
// of a plan file, the standard error every free parameter would get at the fitted model, from
// the expected Fisher information, with D-, A- and E-optimality scores; with --verify N, the sd
// that N simulated, refitted replicates achieve beside it (docs/experiment_planning.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "common/errors.h"
#include "common/progress.h"
#include "identify/experiment_plan.h"
#include "identify/measurement_noise.h"
#include "io/output_set.h"
#include "io/toml_reader.h"
#include "rig/registry.h"

namespace maglev::cli {
namespace {

struct PlanOptions {
  std::string model, candidates, out;
  int verify = 0;
  uint64_t seed = 1;
  double rtol = 1e-6;
};

struct PlanFile {
  std::vector<std::string> free;
  std::vector<identify::CandidateExperiment> candidates;
};

// free = [...]; [[candidate]] name, V_rms, duration, rate, noise = "i1=0.05,z=0.001",
// rates = "z=120", repeats.
PlanFile ReadPlanFile(const std::string& path) {
  TomlSection root = TomlSection::ParseFile(path);
  PlanFile p;
  p.free = root.Strings("free");
  if (p.free.empty()) root.Fail("free", "missing: the parameters to plan for, e.g. free = [\"R1\", \"R2\"]");
  for (TomlSection& c : root.Tables("candidate")) {
    identify::CandidateExperiment e;
    e.name = c.String("name");
    e.V_rms = c.Numbers("V_rms");
    if (e.V_rms.empty()) c.Fail("V_rms", "missing: the supply V_rms of each trace [V], e.g. V_rms = [120, 170]");
    for (double v : e.V_rms)
      if (!(v > 0.0)) c.Fail("V_rms", "every V_rms must be > 0");
    e.duration = c.Positive("duration");
    e.rate = c.Positive("rate");
    e.repeats = static_cast<int>(c.OptionalInteger("repeats").value_or(1));
    if (e.repeats < 1 || e.repeats > 100) c.Fail("repeats", "must be in 1..100");
    e.noise = identify::ParseChannelValues(c.String("noise"), c.Where("noise"));
    if (c.Has("rates")) e.rates = identify::ParseChannelValues(c.String("rates"), c.Where("rates"));
    c.Finish();
    p.candidates.push_back(std::move(e));
  }
  if (p.candidates.empty()) throw InputError(path + ": no [[candidate]]: give at least one experiment to assess");
  root.Finish();
  return p;
}

std::string Percent(const std::optional<double>& sd, double value) {
  if (!sd) return "not determined";
  std::ostringstream os;
  os << std::setprecision(3) << 100.0 * *sd / std::fabs(value) << " %";
  return os.str();
}

void RunPlan(const PlanOptions& o) {
  OutputSet outputs({o.model, o.candidates});
  if (!o.out.empty()) outputs.Expect("--out", o.out);
  const PlanFile plan = ReadPlanFile(o.candidates);
  std::unique_ptr<Rig> rig = LoadRig(o.model);
  Progress progress("plan");
  const std::vector<identify::CandidateOutcome> outcomes =
      identify::PlanExperiments(*rig, plan.candidates, plan.free, o.rtol, o.verify, o.seed, &progress);
  progress.Finish();
  std::ostringstream text;
  text << "predicted relative standard errors at " << o.model << " (expected Fisher information)";
  if (o.verify > 0) text << "; [achieved by " << o.verify << " replicated fits]";
  text << "\n";
  for (const identify::CandidateOutcome& c : outcomes) {
    const identify::PredictedPrecision& p = c.predicted;
    text << "\n" << c.name << ":  D = " << p.d_score << "  A = " << p.a_score << "  E = " << p.e_score << "\n";
    for (size_t j = 0; j < p.names.size(); ++j) {
      text << "  " << std::left << std::setw(10) << p.names[j] << std::right << std::setw(16)
           << Percent(p.std_error[j], p.values[j]);
      if (p.std_error[j]) text << "  (+- " << std::setprecision(4) << *p.std_error[j] << " " << p.units[j] << ")";
      if (j < c.achieved.size() && c.achieved[j])
        text << "  [achieved " << Percent(c.achieved[j], p.values[j]) << ", " << c.replicates - c.failed << " fits]";
      text << "\n";
    }
    if (c.failed) text << "  " << c.failed << " of " << c.replicates << " replicate fits did not converge\n";
  }
  // The best candidate by each score (D: largest; A: smallest).
  size_t best_d = 0, best_a = 0;
  for (size_t k = 1; k < outcomes.size(); ++k) {
    if (outcomes[k].predicted.d_score > outcomes[best_d].predicted.d_score) best_d = k;
    if (outcomes[k].predicted.a_score < outcomes[best_a].predicted.a_score) best_a = k;
  }
  text << "\nbest by D (log det of the information, relative units): " << outcomes[best_d].name
       << "\nbest by A (sum of relative variances): " << outcomes[best_a].name << "\n";
  std::cout << text.str();
  if (!o.out.empty()) {
    outputs.Add(o.out, text.str());
    outputs.Commit();
    std::cout << "plan written to " << o.out << "\n";
  }
}

}  // namespace

void RegisterPlan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan the next experiment: for each candidate of a plan file (TOML: free = [names];\n"
      "[[candidate]] name, V_rms = [V, ...], duration [s], rate [Hz], noise = \"i1=0.05,z=0.001\"\n"
      "(the channels measured and their noise sd), rates = \"z=120\" (a slower channel, Hz),\n"
      "repeats), the standard error each free parameter would get at the model's values, from the\n"
      "expected Fisher information, with D-, A- and E-optimality scores; --verify N checks the\n"
      "prediction by fitting N simulated replicates (docs/experiment_planning.md). Ring models.");
  cmd->add_option("--model", o->model, "the fitted model file (its values are the truth of the plan)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--candidates", o->candidates, "plan file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--verify", o->verify, "fit this many simulated replicates of each candidate")
      ->check(CLI::Range(0, 10000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the replicates' noise")->capture_default_str();
  cmd->add_option("--rtol", o->rtol, "integration relative tolerance")->check(Within(1e-12, 1e-3))->capture_default_str();
  cmd->add_option("--out", o->out, "also write the table to this text file");
  cmd->callback([o] { RunPlan(*o); });
}

}  // namespace maglev::cli
