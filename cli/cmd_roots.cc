// maglev roots: the closed-loop (or uncontrolled) characteristic roots of a tuned-LC model.
#include <CLI/CLI.hpp>
#include <cmath>
#include <complex>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "common/errors.h"
#include "results/results_json.h"
#include "results/results_text.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/model.h"

namespace maglev::cli {
namespace {

struct RootsOptions {
  std::string model;
  bool uncontrolled = false;
  std::optional<double> Kp, T;
  std::optional<int> n, sign;
  bool json = false;
};

void RunRoots(const RootsOptions& o) {
  const TunedLcModel model = LoadTunedLcModel(o.model);
  RootsResult r;
  if (!o.uncontrolled) {
    r.gains = model.gains;  // the model file's [controller], overridden by the options given
    if (o.Kp) r.gains->Kp = *o.Kp;
    if (o.T) r.gains->T = *o.T;
    if (o.n) r.gains->n = *o.n;
    if (o.sign) r.gains->sign = *o.sign;
  }
  r.modes = AnalyseModes(model.nominal, r.gains);
  bool finite = !r.modes.roots.empty() && std::isfinite(r.modes.spectral_abscissa);
  for (const std::complex<double>& root : r.modes.roots)
    finite = finite && std::isfinite(root.real()) && std::isfinite(root.imag());
  if (!finite)
    throw SolverError("the roots of the characteristic polynomial of " + o.model +
                      " are not finite with these gains (its coefficients overflow)");
  if (!o.json) {
    std::cout << Summary(r);
    return;
  }
  // The command with the gains used (the model file's unless given), so it can be retyped.
  std::ostringstream command;
  command << "maglev roots --model " << o.model;
  if (o.uncontrolled) command << " --uncontrolled";
  if (r.gains)
    command << " --Kp " << Exact(r.gains->Kp) << " --T " << Exact(r.gains->T) << " --n " << r.gains->n
            << " --sign " << r.gains->sign;
  command << " --json";
  r.command = command.str();
  r.model = o.model;
  r.inputs = {o.model};
  std::cout << ToJsonText(r);
}

}  // namespace

void RegisterRoots(CLI::App& app) {
  auto o = std::make_shared<RootsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "roots", "Roots of the tuned-LC closed-loop characteristic polynomial (eqs 17-27, as derived)");
  cmd->add_option("--model", o->model, "tuned_lc model file (TOML)")->required()->check(CLI::ExistingFile);
  auto* unc = cmd->add_flag("--uncontrolled", o->uncontrolled, "no feedback (E_c = 0)");
  auto* kp = cmd->add_option("--Kp", o->Kp, "proportional gain [V/A^2] (default: the model file's)")
                 ->check(Within(0.0, 1e6));
  auto* t = cmd->add_option("--T", o->T, "lead time constant [s]")->check(Within(1e-9, 1e3));
  auto* n = cmd->add_option("--n", o->n, "lead ratio (integer >= 1)")->check(CLI::Range(1, 1000));
  auto* sign = cmd->add_option("--sign", o->sign, "E = E_e + sign E_c: -1 or 1")
                   ->check(CLI::IsMember({-1, 1}));
  unc->excludes(kp)->excludes(t)->excludes(n)->excludes(sign);
  cmd->add_flag("--json", o->json, "print JSON instead of text");
  cmd->callback([o] { RunRoots(*o); });
}

}  // namespace maglev::cli
