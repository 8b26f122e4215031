// maglev equilibrium: the dynamic equilibrium of a jumping ring (perturbation and exact).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/errors.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/model_system.h"
#include "io/provenance.h"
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

void PrintRingEquilibrium(const RingEquilibrium& eq, std::ostream& os) {
  os.precision(6);
  os << "V_rms = " << eq.V_rms << " V (weight " << eq.weight << " N)\n";
  auto height = [&](const char* label, const std::optional<double>& z, const std::string& note) {
    os << "  " << label;
    if (z) os << *z << " m\n";
    else os << "none: " << note << "\n";
  };
  height("z0 perturbation (eq 44): ", eq.z0_perturbation, eq.perturbation_note);
  height("z0 periodic (exact):     ", eq.z0_periodic, eq.periodic_note);
  os << "  i1_rms " << eq.i1_rms << " A (eq 55), exact " << eq.i1_rms_exact << " A\n"
     << "  i2_rms " << eq.i2_rms << " A (eq 56), exact " << eq.i2_rms_exact << " A\n"
     << "  mean force " << eq.mean_force << " N (eq 54), exact " << eq.mean_force_exact << " N\n";
  if (eq.z0_periodic) os << "  height ripple (2f) amplitude " << eq.ripple_amplitude << " m\n";
}

// The command as the user could retype it (recorded in the JSON with the model's hash).
std::string CommandLine(const EquilibriumOptions& o) {
  std::ostringstream os;
  os << "maglev equilibrium --model " << o.model;
  if (!o.V_rms.empty()) os << " --V-rms";
  for (double v : o.V_rms) os << " " << v;
  if (!o.waveform.empty()) os << " --waveform " << o.waveform;
  os << " --json " << o.json;
  return os.str();
}

// Writes `j` with the provenance keys (io/provenance.h) to stdout ("-") or a file.
void WriteJson(const EquilibriumOptions& o, nlohmann::json j) {
  j["model"] = o.model;
  j.update(Provenance(CommandLine(o), {o.model}));
  if (o.json == "-") std::cout << j.dump(2) << "\n";
  else WriteFileAtomically(o.json, j.dump(2) + "\n");
}

void RunEquilibrium(const EquilibriumOptions& o) {
  if (ReadModelSystem(o.model) == "tuned_lc") {
    if (!o.V_rms.empty() || !o.waveform.empty())
      throw InputError("--V-rms and --waveform apply to thomson_ring models only");
    if (o.json.empty()) PrintTunedLcEquilibrium(o.model, std::cout);
    else WriteJson(o, ToJson(ComputeTunedLcStatic(LoadTunedLcModel(o.model).nominal)));
    return;
  }
  RingModel model = LoadRingModel(o.model);
  std::vector<double> voltages = o.V_rms;
  if (voltages.empty()) voltages.push_back(model.supply.V_rms);
  if (!o.waveform.empty() && voltages.size() != 1)
    throw InputError("--waveform needs exactly one --V-rms value");
  nlohmann::json all = nlohmann::json::array();
  for (double v : voltages) {
    const RingEquilibrium eq = SolveRingEquilibrium(model, v);
    all.push_back(ToJson(eq));
    if (o.json != "-") PrintRingEquilibrium(eq, std::cout);
    if (!o.waveform.empty()) {
      const RingWaveforms w = EquilibriumWaveforms(model, eq);
      WriteCsv(o.waveform, w.names, w.columns,
               {"one supply period at V_rms = " + std::to_string(v) +
                " V: perturbation solution (eqs 47-49) beside the exact periodic one"});
      if (o.json != "-") std::cout << "waveform written to " << o.waveform << "\n";
    }
  }
  if (!o.json.empty()) WriteJson(o, {{"equilibria", all}});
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
      ->check(CLI::Range(0.0, 1e5))->expected(1, -1);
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
