// Time-domain simulation of the jumping ring with DOP853 or SUNDIALS CVODES: switch-on
// transients, lift-off and landing as events, energy bookkeeping.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ring/ring_model.h"
#include "sim/ode_integrator.h"

namespace maglev {

class Progress;

// The integrator of SimulateRing (docs/ring_simulation.md, "Choice of integrator").
enum class RingIntegrator {
  kDop853,  // explicit Runge–Kutta 8(5,3), 7th-order dense output (src/sim/dop853.h)
  kCvodes,  // SUNDIALS CVODES with ode.method: Adams–Moulton or BDF
};

struct RingSimulationOptions {
  double duration = 2.5;  // s
  double rate = 5000.0;   // output samples per second
  RingIntegrator integrator = RingIntegrator::kDop853;
  // Tolerances and limits for either integrator (ode.method selects CVODES' method):
  // rtol 1e-8, atol 1e-10 on every state.
  OdeOptions ode;
  // Initial height, m; 0 = resting on the coil top. Currents start at 0.
  double z0 = 0.0;
  // Cycles of the supply at the end of the run over which the mean height is taken.
  int mean_cycles = 6;
  // Whether RingSimulationResult::trace holds the samples; false: they only go to the sink
  // (SimulateRing), so that memory does not grow with the duration.
  bool keep_trace = true;
  std::string Validate() const;  // reason, or "" if usable
};

struct RingTrace {
  std::vector<double> t, v, i1, i2, z, zdot;  // s, V, A, A, m, m/s
};

// One output sample, as it is computed: s, V, A, A, m, m/s.
struct RingSample {
  double t, v, i1, i2, z, zdot;
};
// Receives the samples in time order (e.g. to write them to a file); may throw, which stops
// the simulation.
using RingSampleSink = std::function<void(const RingSample&)>;

// Energy bookkeeping over the run, J. Supply = all others (eq 5–7 power balance):
//   ∫V i1 = ∫R1 i1² + ∫R2 i2² + ∫β ż² + impacts + ΔE_kin + ΔE_pot + ΔW_mag
struct RingEnergy {
  double supply = 0, coil_loss = 0, ring_loss = 0, friction = 0, impact = 0;
  double kinetic = 0, potential = 0, magnetic_change = 0;
  double Imbalance() const {
    return supply - (coil_loss + ring_loss + friction + impact + kinetic + potential +
                     magnetic_change);
  }
};

struct RingSimulationResult {
  bool success = false;
  std::string message = "SimulateRing was not called.";
  RingTrace trace;                     // the samples (options.keep_trace), else empty
  long samples = 0;                    // samples delivered (rows of the trace)
  double t_end = 0.0;                  // s
  std::optional<double> liftoff_time;  // first lift-off, s
  int liftoffs = 0, landings = 0;
  double peak_height = 0.0;            // m, maximum of z(t) (located by events, not samples)
  double mean_height = 0.0;            // m, mean of z over the last `mean_cycles` cycles
  double mean_window = 0.0;            // s, the window actually used
  RingEnergy energy;
  OdeStatistics statistics;
  std::string Summary() const;         // multi-line human-readable summary
};

// The samples SimulateRing delivers: k = 0 .. RingLastSample at RingSampleTime(k) = k / rate,
// never past the duration.
long RingLastSample(const RingSimulationOptions& options);
double RingSampleTime(const RingSimulationOptions& options, long k);

// Simulates from rest, sampling at k / options.rate (k = 0, 1, ... up to the duration); each
// sample goes to `sink` (if given) as soon as it is computed, and into the result's trace if
// options.keep_trace. The summary (lift-off, peak and mean height, energies) is computed on the
// fly. Throws SolverError (with the time reached) when the integrator fails or the ring leaves
// the range where M(z) is defined; InputError for unusable options.
RingSimulationResult SimulateRing(const RingModel& model, const RingSimulationOptions& options,
                                  Progress* progress = nullptr, const RingSampleSink& sink = {});

double RingMagneticEnergy(const MzModel& mz, const RingParameters<double>& p, double omega,
                          const double* x);

}  // namespace maglev
