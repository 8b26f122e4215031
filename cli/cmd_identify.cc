// maglev identify: fit the parameters of any registered rig's model jointly to measured traces
// (identify/trace_identification.h); the rigs' own options come from their descriptions.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/trace_options.h"
#include "common/errors.h"
#include "common/progress.h"
#include "identify/measurement_noise.h"
#include "identify/trace_identification.h"
#include "io/output_set.h"
#include "io/csv.h"
#include "rig/registry.h"
#include "results/results_json.h"

namespace maglev::cli {
namespace {

struct IdentifyCliOptions {
  TraceCliOptions in;  // model, traces, noise, rtol, rig options, trace format
  std::string free, bounds;
  std::string loss = "none";
  double loss_scale = 3.0;
  int starts = 4;  // one start can stop in a local minimum; several find it and say so
  uint64_t seed = 1;
  int threads = 2;
  int max_iterations = 50;
  std::string json, out_model, fitted_traces;
  std::vector<std::string> validate_on;  // held-out traces for the fitted model
  std::string validation_json;
  std::optional<std::string> profile;  // --profile R2,beta | all
  std::string initial_state = "rest";  // rest | fit | fit:i1,z
  int profile_points = 6, profile_steps = 30;
};

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// "R1=5:20,beta=0.1:1" → {R1: (5, 20), beta: (0.1, 1)}.
identify::BoundsMap ParseBounds(const std::string& spec) {
  identify::BoundsMap out;
  for (const std::string& item : SplitList(spec)) {
    const size_t eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
    double lo = 0, hi = 0;
    bool ok = eq != std::string::npos && colon != std::string::npos && colon > eq;
    if (ok) {
      try {
        lo = std::stod(item.substr(eq + 1, colon - eq - 1));
        hi = std::stod(item.substr(colon + 1));
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) throw InputError("--bounds: expected name=lower:upper, got '" + item + "'");
    out[item.substr(0, eq)] = {lo, hi};
  }
  return out;
}

// The command line as run, with every option that changes the result (rtol: the one used).
std::string CommandLine(const IdentifyCliOptions& o, double rtol) {
  std::ostringstream os;
  os << "maglev identify --model " << o.in.model << " --free " << o.free;
  if (!o.bounds.empty()) os << " --bounds " << o.bounds;
  if (o.loss != "none") os << " --loss " << o.loss << " --loss-scale " << Exact(o.loss_scale);
  if (o.starts > 1) os << " --starts " << o.starts << " --seed " << o.seed;
  if (o.initial_state != "rest") os << " --initial-state " << o.initial_state;
  if (o.profile)
    os << " --profile " << *o.profile << " --profile-points " << o.profile_points << " --profile-steps "
       << o.profile_steps;
  os << " --max-iterations " << o.max_iterations << " --threads " << o.threads
     << TraceCommandLine(o.in, rtol);
  for (const std::string& t : o.validate_on) os << " --validate-on " << t;
  return os.str();
}

// The outputs asked for: the results JSON (--json), the fitted model file (--out-model) and
// <trace stem>_fit.csv of each trace's fitted model (--fitted-traces DIR), checked before the fit.
void ExpectOutputs(const IdentifyCliOptions& o, const std::vector<std::string>& fitted, OutputSet* outputs) {
  if (!o.json.empty()) outputs->Expect("--json", o.json);
  if (!o.out_model.empty()) outputs->Expect("--out-model", o.out_model);
  if (!o.validation_json.empty()) outputs->Expect("--validation-json", o.validation_json);
  ExpectPerTraceOutputs(outputs, "--fitted-traces", o.fitted_traces, fitted);
}

// --initial-state: "rest" (the rig's own start), "fit" (every state of the rig) or
// "fit:i1,z" (those states), fitted for each trace.
std::vector<std::string> InitialStates(const std::string& spec, const RigDescription& d) {
  if (spec == "rest") return {};
  if (spec == "fit") {
    std::vector<std::string> all;
    for (const StateInfo& s : d.states) all.push_back(s.name);
    if (all.empty()) throw InputError("--initial-state fit: the " + d.system + " model does not support fitted initial states");
    return all;
  }
  if (spec.rfind("fit:", 0) == 0 && spec.size() > 4) return SplitList(spec.substr(4));
  throw InputError("--initial-state: expected rest, fit or fit:<state>,..., got '" + spec + "'");
}

// Writes them all together.
void WriteOutputs(const IdentifyCliOptions& o, const std::vector<std::string>& fitted, const Rig& rig,
                  const identify::TraceIdentifyResult& r, const std::optional<FitReport>& validation,
                  OutputSet* outputs) {
  if (!o.json.empty()) outputs->Add(o.json, ToJsonText(r.report));
  if (validation && !o.validation_json.empty()) outputs->Add(o.validation_json, ToJsonText(*validation));
  if (!o.out_model.empty())
    outputs->Add(o.out_model, rig.FormatModel(r.fitted, {"fitted by " + r.report.command}));
  for (size_t k = 0; k < fitted.size(); ++k) {
    const identify::FittedTrace& f = r.fitted_traces[k];
    outputs->Add(fitted[k], FormatCsv(f.names, f.columns,
                                      {"fitted model at the rows of " + o.in.traces[k], r.report.command}));
  }
  outputs->Commit();
  if (!o.json.empty()) std::cout << "results written to " << o.json << "\n";
  if (!o.out_model.empty()) std::cout << "fitted model written to " << o.out_model << "\n";
  if (validation && !o.validation_json.empty()) std::cout << "validation written to " << o.validation_json << "\n";
  for (const std::string& path : fitted) std::cout << "fitted trace written to " << path << "\n";
}

void RunIdentify(const IdentifyCliOptions& o) {
  std::vector<std::string> inputs = o.in.traces;
  inputs.push_back(o.in.model);
  inputs.insert(inputs.end(), o.validate_on.begin(), o.validate_on.end());
  if (!o.validation_json.empty() && o.validate_on.empty())
    throw InputError("--validation-json: give the held-out traces with --validate-on");
  OutputSet outputs(inputs);
  const std::vector<std::string> fitted = PerTracePaths(o.fitted_traces, o.in.traces, "_fit");
  ExpectOutputs(o, fitted, &outputs);
  std::unique_ptr<Rig> rig = LoadRigWithOptions(o.in);
  const RigDescription& d = rig->Description();
  std::vector<TraceData> traces = ReadTraces(o.in, d);
  TraceCliOptions held_out = o.in;  // read with the same format options, before the fit
  held_out.traces = o.validate_on;
  if (held_out.switch_on.size() != 1) held_out.switch_on.clear();  // per-trace values belong to --trace
  std::vector<TraceData> validation_traces = o.validate_on.empty() ? std::vector<TraceData>{} : ReadTraces(held_out, d);

  identify::TraceIdentifyOptions io = identify::DefaultIdentifyOptions(d);
  static_cast<identify::TraceModelOptions&>(io) = ModelOptions(o.in, d);
  io.free = SplitList(o.free);
  if (!o.bounds.empty()) io.bounds = ParseBounds(o.bounds);
  io.loss = o.loss;
  io.loss_scale = o.loss_scale;
  io.starts = o.starts;
  io.seed = o.seed;
  io.threads = o.threads;
  io.max_iterations = o.max_iterations;
  io.initial_state = InitialStates(o.initial_state, d);
  if (o.profile) {
    std::vector<std::string> names = SplitList(*o.profile);
    if (names.size() == 1 && names[0] == "all") names = io.free;
    else if (std::find(names.begin(), names.end(), "all") != names.end())
      throw InputError("--profile: 'all' stands alone (every free parameter); got '" + *o.profile + "'");
    io.profile.parameters = names;
    io.profile.points = o.profile_points;
    io.profile.max_steps = o.profile_steps;
  }

  Progress progress("identify");
  identify::TraceIdentifyResult r = identify::IdentifyTraces(*rig, std::move(traces), io, &progress);
  r.report.command = CommandLine(o, io.rtol);
  r.report.inputs.push_back(o.in.model);
  r.report.inputs.insert(r.report.inputs.end(), o.in.traces.begin(), o.in.traces.end());
  for (size_t k = 0; k < fitted.size(); ++k) r.report.fitted_traces.emplace_back(o.in.traces[k], fitted[k]);
  std::cout << r.report.Summary() << "wall time " << r.report.seconds << " s\n";
  std::optional<FitReport> validation;
  if (!validation_traces.empty()) {
    identify::TraceModelOptions vo = io;
    vo.sensors = r.sensors;
    validation = identify::ValidateTraces(*rig, std::move(validation_traces), vo, r.fitted).report;
    validation->command = r.report.command + " (the fitted model validated on the --validate-on traces)";
    validation->inputs = r.report.inputs;
    validation->inputs.insert(validation->inputs.end(), o.validate_on.begin(), o.validate_on.end());
    std::cout << "\n== validation of the fitted model on held-out traces ==\n" << validation->Summary();
  }
  WriteOutputs(o, fitted, *rig, r, validation, &outputs);
}

}  // namespace

void RegisterIdentify(CLI::App& app) {
  auto o = std::make_shared<IdentifyCliOptions>();
  std::string systems;
  for (const RigEntry& e : RegisteredRigs()) systems += (systems.empty() ? "" : ", ") + e.description.system;
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify a rig's parameters (" + systems + ") from measured traces: a joint weighted\n"
      "least-squares fit of all traces with the model in the loop, exact gradients from\n"
      "CVODES-integrated forward sensitivities, log parametrisation and bounds, optional robust\n"
      "loss and seeded parallel multi-start. Reports standard errors, correlations,\n"
      "identifiability warnings and the goodness of fit of every channel. A ring trace starts at\n"
      "switch-on with the ring resting on the coil; a tuned_lc trace on the equilibrium orbit,\n"
      "driven by its measured e; a log that starts mid-run needs --initial-state fit. Exit 1 if\n"
      "the fit does not converge, 2 for bad input.");
  AddTraceOptions(cmd, &o->in, "model file (starting values and fixed parameters)",
                  "trace CSV: t, the rig's input and any of its channels (fitted); empty cells\n"
                  "= not sampled. Repeat for a joint fit.");
  cmd->add_option("--free", o->free,
                  "comma-separated parameters to fit:" + RigParametersHelp() +
                      "\n  and for any measured channel X its sensor, y = gain y_model(t - delay) + offset:\n"
                      "  X.gain (default range 0.5..2), X.offset (in X's unit; default range +- its\n"
                      "  largest |value|) and X.delay (s; default range +- min(0.1 s, span/10)), e.g. z.delay")
      ->required();
  cmd->add_option("--bounds", o->bounds, "bounds name=lower:upper,... (default start/100 to start*100)");
  cmd->add_option("--loss", o->loss, "robust loss on the weighted residuals")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))->capture_default_str();
  cmd->add_option("--loss-scale", o->loss_scale, "where the robust loss departs from quadratic, in sigmas")
      ->check(Within(1e-6, 1e6))->capture_default_str();
  cmd->add_option("--starts", o->starts,
                  "number of starts: the model file, then seeded perturbations of it; the best is\n"
                  "reported, and a start ending in a higher minimum raises `local_minima` (1: the model\n"
                  "file only)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the multi-start perturbations")->capture_default_str();
  cmd->add_option("--threads", o->threads, "worker threads")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations per start")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--profile", o->profile,
                  "after the fit, the profile likelihood of these free parameters (comma-separated, or\n"
                  "all): each held at a sequence of values on its fit coordinate while the others are\n"
                  "re-optimised, both ways until 2*(cost - optimum) exceeds the 95 % threshold (3.84 with\n"
                  "--noise for every channel; s2*F(1,N-P) when a noise is estimated), the bound or the step\n"
                  "limit. Reports the likelihood-ratio interval beside the Gaussian one and flags a profile\n"
                  "that stays below the threshold as practically non-identifiable. Profiles run on\n"
                  "--threads workers, one side of a parameter each");
  cmd->add_option("--profile-points", o->profile_points,
                  "about this many points per side of a profile up to the threshold (coarser: faster)")
      ->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--profile-steps", o->profile_steps,
                  "at most this many points per side of a profile (then it stops as step_limit)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  std::string states;
  for (const RigEntry& e : RegisteredRigs()) {
    std::string names;
    for (const StateInfo& st : e.description.states) names += (names.empty() ? "" : ",") + st.name + " [" + st.unit + "]";
    if (!names.empty()) states += "\n    " + e.description.system + ": " + names;
  }
  cmd->add_option("--initial-state", o->initial_state,
                  "where each trace's model starts: rest (the rig's own start: the ring at rest on the\n"
                  "coil at switch-on, the tuned_lc circuit on its orbit), fit (every state's value at the\n"
                  "trace's first row is fitted, for a log that starts mid-run; reported as\n"
                  "x0.<state>[<trace number>], bounds with --bounds x0.z[1]=lower:upper) or\n"
                  "fit:<state>,... (those states; the others from the rig's start). The states:" + states)
      ->capture_default_str();
  cmd->add_option("--json", o->json, "write the results JSON here (atomically)");
  cmd->add_option("--out-model", o->out_model, "write the fitted model file here");
  cmd->add_option("--fitted-traces", o->fitted_traces,
                  "write <trace>_fit.csv of the fitted model at every row of each trace into this\n"
                  "directory, with columns" + RigOutputColumnsHelp());
  cmd->add_option("--validate-on", o->validate_on,
                  "held-out trace CSV (repeat for several): after the fit, the fitted model (with its\n"
                  "sensors) predicts it with nothing refitted, as `maglev validate` does")
      ->check(CLI::ExistingFile);
  cmd->add_option("--validation-json", o->validation_json, "write the --validate-on results JSON here");
  cmd->callback([o] { RunIdentify(*o); });
}

}  // namespace maglev::cli
