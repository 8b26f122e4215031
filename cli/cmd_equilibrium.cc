// maglev equilibrium: the dynamic equilibrium of a jumping ring (perturbation and exact).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/output_paths.h"
#include "common/errors.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/model_system.h"
#include "results/results_json.h"
#include "results/results_text.h"
#include "ring/ring_equilibrium.h"
#include "ring/ring_model.h"
#include "tuned_lc/static_state.h"

namespace maglev::cli {
namespace {

struct EquilibriumOptions {
  std::string model;
  std::vector<double> V_rms;
  std::string json;  // "-" for stdout
  std::string waveform;
};

// The command as the user could retype it (recorded in the JSON with the model's hash).
std::string CommandLine(const EquilibriumOptions& o) {
  std::ostringstream os;
  os << "maglev equilibrium --model " << o.model;
  if (!o.V_rms.empty()) os << " --V-rms";
  for (double v : o.V_rms) os << " " << Exact(v);
  if (!o.waveform.empty()) os << " --waveform " << o.waveform;
  os << " --json " << o.json;
  return os.str();
}

// SolverError if a quantity the equilibrium reports is not finite (nothing is printed or written).
void RequireFinite(const RingEquilibrium& eq, const std::string& model) {
  const std::pair<const char*, double> values[] = {
      {"i1_rms", eq.i1_rms}, {"i2_rms", eq.i2_rms}, {"i1_rms_exact", eq.i1_rms_exact},
      {"i2_rms_exact", eq.i2_rms_exact}, {"mean_force", eq.mean_force},
      {"mean_force_exact", eq.mean_force_exact}, {"ripple_amplitude", eq.ripple_amplitude},
      {"z0_perturbation", eq.z0_perturbation.value_or(0.0)}, {"z0_periodic", eq.z0_periodic.value_or(0.0)}};
  for (const auto& [name, value] : values) {
    if (std::isfinite(value)) continue;
    std::ostringstream os;
    os << "the equilibrium of " << model << " at V_rms = " << eq.V_rms << " V has a non-finite " << name
       << " (" << value << "); nothing written";
    throw SolverError(os.str());
  }
}

// Writes `json_text` to stdout ("-") or atomically to the --json file.
void WriteJson(const EquilibriumOptions& o, const std::string& json_text) {
  if (o.json == "-") std::cout << json_text;
  else WriteFileAtomically(o.json, json_text);
}

void RunEquilibrium(const EquilibriumOptions& o) {
  CheckOutputPaths({o.model}, {{"--json", o.json}, {"--waveform", o.waveform}});
  if (ReadModelSystem(o.model) == "tuned_lc") {
    if (!o.V_rms.empty() || !o.waveform.empty())
      throw InputError("--V-rms and --waveform apply to thomson_ring models only");
    const TunedLcModel model = LoadTunedLcModel(o.model);
    TunedLcStaticResult r{CommandLine(o), o.model, {o.model}, ComputeTunedLcStatic(model.nominal)};
    if (o.json.empty()) std::cout << Summary(r, model.nominal.restoring == TunedLcRestoring::kSpring);
    else WriteJson(o, ToJsonText(r));
    return;
  }
  RingModel model = LoadRingModel(o.model);
  std::vector<double> voltages = o.V_rms;
  if (voltages.empty()) voltages.push_back(model.supply.V_rms);
  if (!o.waveform.empty() && voltages.size() != 1)
    throw InputError("--waveform needs exactly one --V-rms value");
  RingEquilibriumResult result{CommandLine(o), o.model, {o.model}, {}};
  for (double v : voltages) {  // every voltage solved and checked before anything is printed
    result.equilibria.push_back(SolveRingEquilibrium(model, v));
    RequireFinite(result.equilibria.back(), o.model);
  }
  for (const RingEquilibrium& eq : result.equilibria) {
    const double v = eq.V_rms;
    if (o.json != "-") std::cout << Summary(eq);
    if (!o.waveform.empty()) {
      const RingWaveforms w = EquilibriumWaveforms(model, eq);
      WriteCsv(o.waveform, w.names, w.columns,
               {"one supply period at V_rms = " + std::to_string(v) +
                " V: perturbation solution (eqs 47-49) beside the exact periodic one"});
      if (o.json != "-") std::cout << "waveform written to " << o.waveform << "\n";
    }
  }
  if (!o.json.empty()) WriteJson(o, ToJsonText(result));
}

}  // namespace

void RegisterEquilibrium(CLI::App& app) {
  auto o = std::make_shared<EquilibriumOptions>();
  CLI::App* cmd = app.add_subcommand(
      "equilibrium",
      "thomson_ring: equilibrium height for one or more supply voltages: the paper's\n"
      "first-order perturbation result (eq 44) and the exact periodic steady state of the\n"
      "coupled circuit at a fixed height; RMS currents (eqs 55-56 and exact) and the mean\n"
      "force (eq 54). Heights in m, currents in A, forces in N.\n"
      "tuned_lc: the static state of eqs 7-11: A_e, B_e (A), rho (Ohm), F_e (N).");
  cmd->add_option("--model", o->model, "Model file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--V-rms", o->V_rms, "Supply RMS voltage(s), V (default: the model file's)")
      ->check(Within(0.0, 1e5))->expected(1, -1);
  cmd->add_option("--json", o->json,
                  "Write JSON to FILE, or to stdout if FILE is '-': command, version, inputs (hashed)\n"
                  "and, thomson_ring, `equilibria`: one object per V_rms (keys z0_perturbation,\n"
                  "z0_periodic, i1_rms, i2_rms, i1_rms_exact, i2_rms_exact, mean_force, ...);\n"
                  "tuned_lc: A_e, B_e, rho, F_e, ... with their units")
      ->expected(0, 1)->default_str("-");
  cmd->add_option("--waveform", o->waveform,
                  "Write one supply period of the perturbation solution (eqs 47-49) beside the\n"
                  "exact periodic one as CSV (needs a single --V-rms)");
  cmd->callback([o] { RunEquilibrium(*o); });
}

}  // namespace maglev::cli
