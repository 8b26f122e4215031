// Identification of a jumping ring from measured transients (`maglev identify`): a joint
// weighted least-squares fit of all traces, ODE in the loop, with exact gradients from the
// forward sensitivities of ring_sensitivity.h. Formulation in docs/identification.md:
//   minimise ½ Σ_traces Σ_channels Σ_samples ρ(((x_c(t_k; θ) − y_k) / σ_c)²)
// over θ = log p of the free parameters, within bounds, from the model file's values (and
// optionally from seeded random perturbations of them, in parallel).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "results/fit_report.h"
#include "identify/ring_traces.h"
#include "identify/trace_least_squares.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"
#include "sim/ode_integrator.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::identify {

struct RingIdentifyOptions : LeastSquaresOptions {
  std::vector<std::string> free;  // parameter names (RingParameterInfo of the model's M(z))
  // Bounds on the physical values, by name; default [start / 100, start · 100].
  std::map<std::string, std::pair<double, double>> bounds;
  // Noise standard deviation per channel (i1, i2 [A], z [m]); absent: estimated per trace.
  std::map<std::string, double> noise;
  // The measured supply v is smoothed (signal_smoothing.h) with its half-power point at
  // v_cutoff_harmonic × the supply frequency (attenuation 1e-8 at f for 10 and 5 kHz
  // sampling); 0 drives the model with the raw samples.
  double v_cutoff_harmonic = 10.0;
  OdeOptions ode = DefaultOde();
  std::string Validate() const;  // reason, or "" if usable

  // rtol for states and sensitivities; the absolute tolerance of each state is
  // rtol × its peak magnitude in a forward run at the start (ode.atol is ignored).
  static OdeOptions DefaultOde() {
    OdeOptions o;
    o.rtol = 1e-6;
    return o;
  }
};

struct RingIdentifyResult {
  FitReport report;                       // converged == true (else IdentifyRing throws)
  RingModel fitted;                       // the model file's model with the fitted values
  std::vector<RingTrace> fitted_traces;   // the fitted model at every row of each trace
};

// Validates the options against the model and traces (InputError: unknown names in free,
// bounds or noise; a start outside its bounds; a non-positive free value; too few
// residuals), fits, and returns the best converged start with its uncertainty. Throws
// SolverError if no start converges, with each start's reason.
RingIdentifyResult IdentifyRing(const RingModel& model, std::vector<RingTraceData> traces,
                                const RingIdentifyOptions& options,
                                Progress* progress = nullptr);

}  // namespace maglev::identify
