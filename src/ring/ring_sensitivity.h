// The identification's forward model of the jumping ring: the switch-on transient of eqs 5–7
// from rest, with the forward sensitivities S = ∂x/∂θ of the state with respect to the free
// parameters in log coordinates (θ_j = log p_j), integrated alongside the state,
//   S' = (∂f/∂x) S + ∂f/∂θ,   both from one ceres::Jet evaluation of the templated RingRhs,
// by DOP853 (S outside the error test: the exact derivative of the discrete solution whose
// steps the states choose; the default, faster at equal accuracy, bench/README.md) or CVODES.
// Lift-off and landing are the events of src/ring/ring_events.h, as in SimulateRing. At an
// event at time τ(θ) defined by g(x, θ) = 0 with state reset x⁺ = h(x⁻) and right-hand side
// f⁻ → f⁺, the sensitivities jump (docs/identification.md):
//   dτ/dθ = −(g_x S⁻ + g_θ) / (g_x f⁻),   S⁺ = h_x (S⁻ + f⁻ dτ/dθ) − f⁺ dτ/dθ.
#pragma once

#include <optional>
#include <vector>

#include "rig/rig.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"
#include "sim/ode_integrator.h"

namespace maglev {

// Free parameters at most: R1, l1, R2, l2, m, beta and four M(z) parameters; and with them
// the four initial states of a trace that starts mid-run.
constexpr int kMaxFreeRingParameters = 10;
constexpr int kMaxFreeRingColumns = kMaxFreeRingParameters + 4;

struct RingSensitivityOptions {
  // DOP853: S carried outside the error test, the exact derivative of the discrete solution;
  // CVODES (ode.method Adams or BDF): S in the error test with the tolerances of its state.
  RingIntegrator integrator = RingIntegrator::kDop853;
  OdeOptions ode;
  bool sensitivities = true;      // false: the state only (a plain forward solve)
  // dp/dθ of each free parameter; empty: θ = log p for all (dp/dθ = p).
  std::vector<double> free_scale;
  // Initial states (RingState, value) in place of rest, each free: their sensitivity columns
  // follow the parameters'. The ring starts flying if its initial z > 0, else resting at z = 0
  // with ż = 0 (then the z and ż columns are 0).
  std::vector<std::pair<size_t, double>> initial;
};

// The outputs of the ring's experiment, in this order: the supply v [V] and the states.
enum RingOutput { kOutV, kOutI1, kOutI2, kOutZ, kOutZdot, kNumRingOutputs };
constexpr size_t RingOutputOfState(size_t state) { return 1 + state; }  // RingState → RingOutput

struct RingSensitivityResult {
  // At output time k: v, i1, i2, z, zdot; their sensitivities (those of v are 0).
  OutputRun outputs;
  std::optional<double> liftoff_time;
  int liftoffs = 0, landings = 0;
  OdeStatistics statistics;
};

// Integrates from rest (currents 0, z = ż = 0, resting), or from options.initial, at
// t0 = times.front() and reports the state (and sensitivities) at every time in `times`
// (non-decreasing). free_slots:
// RingParameter slots of the free parameters (at most kMaxFreeRingParameters, all > 0).
// Throws SolverError when the integrator fails or the ring leaves the range of M(z).
RingSensitivityResult SimulateRingSensitivities(const RingModel& model,
                                                const std::vector<int>& free_slots,
                                                const std::vector<double>& times,
                                                const RingSensitivityOptions& options);

}  // namespace maglev
