// maglev validate: a fitted model's prediction of traces it was not fitted to
// (identify::ValidateTraces): NRMSE fit %, chi2 or rms/noise, whiteness and input correlation
// per channel, and a misfit warning where a test rejects.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/trace_options.h"
#include "common/errors.h"
#include "identify/identify_request.h"
#include "io/csv.h"
#include "io/output_set.h"
#include "rig/registry.h"
#include "results/results_json.h"

namespace maglev::cli {
namespace {

struct ValidateCliOptions {
  TraceCliOptions in;
  std::string json, predicted;
};

void RunValidate(ValidateCliOptions& o) {
  identify::ExpandTraces(o.in);  // before the per-trace outputs are named
  std::vector<std::string> inputs = {o.in.model};  // as the results record them: the model first
  const std::vector<std::string> trace_files = identify::TraceInputFiles(o.in.traces);
  inputs.insert(inputs.end(), trace_files.begin(), trace_files.end());
  OutputSet outputs(inputs);
  if (!o.json.empty()) outputs.Expect("--json", o.json);
  const std::vector<std::string> predicted = PerTracePaths(o.predicted, o.in.traces, "_predicted");
  ExpectPerTraceOutputs(&outputs, "--predicted", o.predicted, predicted);
  const identify::ValidateOutcome v = identify::RunValidate(o.in, predicted);
  const identify::TraceIdentifyResult& r = v.result;
  std::cout << r.report.Summary();
  if (!o.json.empty()) outputs.Add(o.json, ToJsonText(r.report));
  for (size_t k = 0; k < predicted.size(); ++k) {
    const identify::FittedTrace& f = r.fitted_traces[k];
    outputs.Add(predicted[k], FormatCsv(f.names, f.columns, {"the model's prediction at the rows of " +
                                                                        o.in.traces[k], r.report.command}));
  }
  outputs.Commit();
  if (!o.json.empty()) std::cout << "results written to " << o.json << "\n";
  for (const std::string& path : predicted) std::cout << "predicted trace written to " << path << "\n";
}

}  // namespace

void RegisterValidate(CLI::App& app) {
  auto o = std::make_shared<ValidateCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Validate a model (typically `identify --out-model`) on measured traces it was not fitted to:\n"
      "the model's prediction with nothing fitted, per channel the NRMSE fit % (100 (1 - |y - y_model|\n"
      "/ |y - mean y|), as MATLAB's compare), chi2 (σ given) or rms/noise (σ estimated), the\n"
      "residuals' whiteness and their correlation with the input, and a misfit warning where a\n"
      "test rejects (docs/identification.md). Exit 1 if the model cannot be simulated, 2 for bad input.");
  AddTraceOptions(cmd, &o->in, "model file to validate (its values are used as they are)",
                  "held-out trace CSV: t, the rig's input and any of its channels; empty cells = not\n"
                  "sampled. Repeat for several.");
  cmd->add_option("--json", o->json, "write the results JSON here (atomically)");
  cmd->add_option("--predicted", o->predicted,
                  "write <trace>_predicted.csv of the model at every row of each trace into this\n"
                  "directory, with columns" + RigOutputColumnsHelp());
  cmd->callback([o] { RunValidate(*o); });
}

}  // namespace maglev::cli
