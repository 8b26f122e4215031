// The identification's forward model of the tuned-LC rig: SimulateTunedLc's right-hand side
// (src/tuned_lc/dynamics.h) driven by a given supply voltage u(t) = E(t) sin(wt), from the
// equilibrium orbit at the first output time with the gap offset from x_e, with the forward
// sensitivities S = ∂y/∂θ (θ_j = log p_j) integrated alongside by CVODES:
//   S' = (∂f/∂y) S + ∂f/∂θ,   S(t0) = ∂y(t0)/∂θ,
// all from ceres::Jet evaluations of the templated TunedLcRhs / TunedLcOrbitState. The
// initial state and the spring preload x_0 = x_e + F_e/K_s depend on θ through the orbit.
#pragma once

#include <functional>
#include <vector>

#include "sim/ode_integrator.h"
#include "tuned_lc/model.h"

namespace maglev::identify {

// Outputs of the model that a trace can measure: the coil current i [A] and the gap x [m].
enum LcOutput { kLcOutI, kLcOutX, kNumLcOutputs };

struct LcSensitivityResult {
  size_t num_free = 0;
  // At output time k: outputs[2k + c] (c = kLcOutI, kLcOutX);
  // ∂output_c(t_k)/∂θ_j = sensitivities[(2k + c) P + j].
  std::vector<double> outputs;
  std::vector<double> sensitivities;
  OdeStatistics statistics;
};

// free_slots: TunedLcSlot values (dynamics.h) of the free parameters, each at most once.
// ode.atol is ignored: the absolute tolerance of each state (and of its sensitivities) is
// ode.rtol times its scale on the orbit (|A_e| + |B_e|)/w, L_e (|A_e| + |B_e|), x_e, x_e · 1/s.
// Throws SolverError when CVODES fails or the gap closes.
LcSensitivityResult SimulateLcSensitivities(const TunedLcParameters& p,
                                            const std::vector<int>& free_slots,
                                            const std::function<double(double)>& supply,
                                            double gap_offset, const std::vector<double>& times,
                                            const OdeOptions& ode, bool sensitivities = true);

}  // namespace maglev::identify
