// maglev identify: fit the parameters of any registered rig's model jointly to measured traces
// (identify/trace_identification.h); the rigs' own options come from their descriptions.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/trace_options.h"
#include "common/errors.h"
#include "common/progress.h"
#include "identify/measurement_noise.h"
#include "identify/identify_request.h"
#include "io/output_set.h"
#include "io/csv.h"
#include "io/model_sensors.h"
#include "rig/registry.h"
#include "results/results_json.h"

namespace maglev::cli {
namespace {

// The request (identify/identify_request.h) and where its outputs go.
struct IdentifyCliOptions : identify::IdentifyRequest {
  std::string json, out_model, fitted_traces;
  std::string validation_json;
};

// The outputs asked for: the results JSON (--json), the fitted model file (--out-model) and
// <trace stem>_fit.csv of each trace's fitted model (--fitted-traces DIR), checked before the fit.
void ExpectOutputs(const IdentifyCliOptions& o, const std::vector<std::string>& fitted, OutputSet* outputs) {
  if (!o.json.empty()) outputs->Expect("--json", o.json);
  if (!o.out_model.empty()) outputs->Expect("--out-model", o.out_model);
  if (!o.validation_json.empty()) outputs->Expect("--validation-json", o.validation_json);
  ExpectPerTraceOutputs(outputs, "--fitted-traces", o.fitted_traces, fitted);
}

// Writes them all together.
void WriteOutputs(const IdentifyCliOptions& o, const std::vector<std::string>& fitted, const Rig& rig,
                  const identify::TraceIdentifyResult& r, const std::optional<FitReport>& validation,
                  OutputSet* outputs) {
  if (!o.json.empty()) outputs->Add(o.json, ToJsonText(r.report));
  if (validation && !o.validation_json.empty()) outputs->Add(o.validation_json, ToJsonText(*validation));
  if (!o.out_model.empty())
    outputs->Add(o.out_model, rig.FormatModel(r.fitted, {"fitted by " + r.report.command}) + FormatSensorsTable(r.sensors));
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

void RunIdentifyCommand(IdentifyCliOptions& o) {
  identify::ExpandTraces(o.in);  // before the per-trace outputs are named
  std::vector<std::string> inputs = identify::TraceInputFiles(o.in.traces);
  inputs.push_back(o.in.model);
  const std::vector<std::string> held_out = identify::TraceInputFiles(o.validate_on);
  inputs.insert(inputs.end(), held_out.begin(), held_out.end());
  if (!o.validation_json.empty() && o.validate_on.empty())
    throw InputError("--validation-json: give the held-out traces with --validate-on");
  OutputSet outputs(inputs);
  const std::vector<std::string> fitted = PerTracePaths(o.fitted_traces, o.in.traces, "_fit");
  ExpectOutputs(o, fitted, &outputs);
  Progress progress("identify");
  const identify::IdentifyOutcome outcome = identify::RunIdentify(o, fitted, &progress);
  const identify::TraceIdentifyResult& r = outcome.result;
  std::cout << r.report.Summary() << "wall time " << r.report.seconds << " s\n";
  if (outcome.validation)
    std::cout << "\n== validation of the fitted model on held-out traces ==\n" << outcome.validation->Summary();
  WriteOutputs(o, fitted, *outcome.rig, r, outcome.validation, &outputs);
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
      "forward sensitivities (DOP853's discrete derivative for the ring and ball, CVODES for the\n"
      "tuned-LC rig), log parametrisation and bounds, optional robust\n"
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
      ->check(TraceFilesExist());
  cmd->add_option("--validation-json", o->validation_json, "write the --validate-on results JSON here");
  cmd->callback([o] { RunIdentifyCommand(*o); });
}

}  // namespace maglev::cli
