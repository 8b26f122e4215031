// The results of `maglev equilibrium`, `maglev roots` and `maglev design` as plain structs:
// what was computed plus what produced it (the command line and its input files). Written
// and read back by results/results_json.h; printed by results/results_text.h.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "results/loop_margins.h"
#include "ring/ring_equilibrium.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/model.h"
#include "tuned_lc/simulation.h"
#include "tuned_lc/static_state.h"

namespace maglev {

// `maglev equilibrium` on a thomson_ring model: one equilibrium per V_rms.
struct RingEquilibriumResult {
  std::string command;              // the command line that produced it
  std::string model;                // the model file
  std::vector<std::string> inputs;  // input files, hashed into the JSON
  std::vector<RingEquilibrium> equilibria;
};

// `maglev equilibrium` on a tuned_lc model: the static state of eqs 7-11.
// (weight_mismatch is not recorded in the JSON.)
struct TunedLcStaticResult {
  std::string command, model;
  std::vector<std::string> inputs;
  TunedLcStatic state;
};

// The members of the static state a result records, with their units, in the JSON's
// (alphabetical) order.
struct StaticStateMember {
  const char* name;
  const char* unit;
  double TunedLcStatic::*field;
};
inline const std::vector<StaticStateMember>& StaticStateMembers() {
  static const std::vector<StaticStateMember> members = {
      {"A_e", "A", &TunedLcStatic::A_e},     {"B_e", "A", &TunedLcStatic::B_e},
      {"F_e", "N", &TunedLcStatic::F_e},     {"K_2x", "H/m^2", &TunedLcStatic::K_2x},
      {"K_x", "H/m", &TunedLcStatic::K_x},   {"L_e", "H", &TunedLcStatic::L_e},
      {"omega", "rad/s", &TunedLcStatic::omega}, {"rho", "ohm", &TunedLcStatic::rho},
      {"x_0", "m", &TunedLcStatic::x_0}};
  return members;
}

// `maglev roots`: the true roots of the characteristic polynomial (modes.omega is not
// recorded in the JSON).
struct RootsResult {
  std::string command, model;
  std::vector<std::string> inputs;
  std::optional<TunedLcGains> gains;  // empty: uncontrolled (E_c = 0)
  TunedLcModes modes;
};

// One sign's outcome of the gain search. Pessimistic defaults: infeasible until a design is found.
struct SignDesign {
  int sign = 0;
  bool feasible = false;  // worst abscissa < 0 and every damping constraint met
  TunedLcGains gains;
  double spectral_abscissa = HUGE_VAL;  // worst over the parameter sets [1/s]
  double min_slow_damping = 0.0;        // worst over the sets
  TunedLcModes modes;                   // at the nominal parameters
  LoopMargins margins;                  // of the loop broken at E, nominal parameters
  LoopMargins worst_margins;            // each figure the worst over the parameter sets
  long evaluations = 0;
};

struct GainDesignResult {
  std::vector<SignDesign> by_sign;
  size_t best = 0;  // index into by_sign of the best feasible (else best abscissa)
  bool feasible() const { return by_sign[best].feasible; }
  double seconds = 0.0;  // wall time of the search [s]
  size_t parameter_sets = 1;
};

// Verification of a gain design: the nonlinear simulation from a perturbed start, its measured
// oscillation beside the roots' prediction.
struct Verification {
  double predicted_rate = 0.0;     // Re of the true root pair nearest the measured one [1/s]
  double predicted_omega = 0.0;    // Im of that pair [rad/s]
  double spectral_abscissa = 0.0;  // of the roots [1/s]
  MeasuredOscillation measured;    // from the simulated gap
  double duration = 0.0;           // simulated time [s]
  bool decays = false;             // VerificationPasses(measured)
};

// The verification rule, shared by `maglev design --verify` and the report: the gap's
// oscillation is fitted after the first 10 % of the run (where the fast circuit transients
// die out), and the verification passes when that oscillation decays (Re s < 0).
inline double VerificationSkip(double duration) { return 0.1 * duration; }  // [s]
inline bool VerificationPasses(const MeasuredOscillation& m) { return m.rate < 0.0; }

// The parameter sets `design --robust-from` drew from an identification's uncertainty.
struct RobustDraws {
  std::string results;             // the identify results file
  int samples = 0;                 // --robust-samples
  std::vector<std::string> names;  // the drawn parameters
  std::vector<std::vector<double>> sets;  // sets[k][i]: value of names[i] in draw k
};

// `maglev design`: the search, the model file's own gains for comparison, and the options.
struct DesignResult {
  std::string command, model;
  std::vector<std::string> inputs;
  uint64_t seed = 1;
  GainDesignResult search;
  TunedLcGains nominal_gains;  // the model file's [controller]
  TunedLcModes nominal_modes;  // roots with those gains
  std::optional<RobustDraws> robust_from;
  std::optional<Verification> verify;  // --verify of a feasible design
  int model_sign = 0;                  // the model file's sign convention (its [controller])
  LoopGoals goals;                     // the margin goals asked (beside the minimum damping)
  std::vector<GoalCheck> checks;       // a row per goal of the chosen sign (measured: the nonlinear run)
  std::string failure;  // why the design failed (exit 1), "" on success: JSON "status", "failure"
};

}  // namespace maglev
