// maglev roots: the closed-loop (or uncontrolled) characteristic roots of a tuned-LC model.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "io/provenance.h"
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
  std::optional<TunedLcGains> gains;
  if (!o.uncontrolled) {
    gains = model.gains;  // the model file's [controller], overridden by the options given
    if (o.Kp) gains->Kp = *o.Kp;
    if (o.T) gains->T = *o.T;
    if (o.n) gains->n = *o.n;
    if (o.sign) gains->sign = *o.sign;
  }
  const TunedLcModes modes = AnalyseModes(model.nominal, gains);
  nlohmann::json j = ToJson(modes, gains);
  if (gains) {
    j["gains"] = {{"Kp", gains->Kp}, {"T", gains->T}, {"n", gains->n}, {"sign", gains->sign}};
  } else {
    j["gains"] = nullptr;
  }
  if (o.json) {
    std::ostringstream command;
    command << "maglev roots --model " << o.model;
    if (o.uncontrolled) command << " --uncontrolled";
    if (gains)
      command << " --Kp " << gains->Kp << " --T " << gains->T << " --n " << gains->n << " --sign "
              << gains->sign;
    command << " --json";
    j["model"] = o.model;
    j.update(Provenance(command.str(), {o.model}));
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << std::setprecision(6);
  if (gains) {
    std::cout << "closed loop, Kp = " << gains->Kp << " V/A^2, T = " << gains->T
              << " s, n = " << gains->n << ", sign = " << gains->sign << "\n";
  } else {
    std::cout << "uncontrolled (E_c = 0)\n";
  }
  std::cout << "roots [1/s] (true modes):\n";
  for (const auto& r : modes.true_roots) std::cout << "  " << r.real() << " " << std::showpos
                                                   << r.imag() << std::noshowpos << "i\n";
  for (const auto& r : modes.spurious_roots)
    std::cout << "spurious root " << r.real() << " (the zero -1/T of 1 + T s multiplied in by eq 20)\n";
  std::cout << "spectral abscissa " << modes.spectral_abscissa << " 1/s: "
            << (modes.spectral_abscissa < 0.0 ? "stable" : "UNSTABLE") << "\n";
  if (modes.dominant_pair) {
    const auto r = *modes.dominant_pair;
    std::cout << "dominant pair " << r.imag() / (2.0 * M_PI) << " Hz, damping ratio "
              << -r.real() / std::abs(r) << "\n";
  }
}

}  // namespace

void RegisterRoots(CLI::App& app) {
  auto o = std::make_shared<RootsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "roots", "Roots of the tuned-LC closed-loop characteristic polynomial (eqs 17-27, as derived)");
  cmd->add_option("--model", o->model, "tuned_lc model file (TOML)")->required()->check(CLI::ExistingFile);
  auto* unc = cmd->add_flag("--uncontrolled", o->uncontrolled, "no feedback (E_c = 0)");
  auto* kp = cmd->add_option("--Kp", o->Kp, "proportional gain [V/A^2] (default: the model file's)")
                 ->check(CLI::Range(0.0, 1e9));
  auto* t = cmd->add_option("--T", o->T, "lead time constant [s]")->check(CLI::PositiveNumber);
  auto* n = cmd->add_option("--n", o->n, "lead ratio (integer >= 1)")->check(CLI::Range(1, 1000));
  auto* sign = cmd->add_option("--sign", o->sign, "E = E_e + sign E_c: -1 or 1")
                   ->check(CLI::IsMember({-1, 1}));
  unc->excludes(kp)->excludes(t)->excludes(n)->excludes(sign);
  cmd->add_flag("--json", o->json, "print JSON instead of text");
  cmd->callback([o] { RunRoots(*o); });
}

}  // namespace maglev::cli
