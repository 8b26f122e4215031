// Identification of a tuned-LC rig (Jin & Higuchi 1996) from measured traces (`maglev
// identify` on a `system = "tuned_lc"` model): a joint weighted least-squares fit of the
// coil current i and/or the gap x, the model driven by each trace's measured supply voltage
// e = E(t) sin(wt), with exact gradients from the forward sensitivities of lc_sensitivity.h:
//   minimise ½ Σ_traces Σ_{c ∈ {i, x}} Σ_k ((y_c(t_k; θ) − y_k) / σ_c)²,   θ = log p,
// within bounds, from the model file's values. Uncertainty and identifiability warnings
// come from uncertainty.h. Formulation in docs/identification.md.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "results/fit_report.h"
#include "identify/ring_traces.h"
#include "identify/trace_least_squares.h"
#include "ring/ring_model.h"
#include "tuned_lc/dynamics.h"
#include "tuned_lc/model.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::identify {

// The fittable parameters: R, C, L_inf, k1, k2, m, K_s (kTunedLcSlots of
// src/tuned_lc/dynamics.h, which also gives their units).
using LcParameterInfo = TunedLcSlotInfo;

struct LcTraceData {
  std::string file;
  std::vector<double> t;                  // s, every row
  std::shared_ptr<const Waveform> e;      // measured supply voltage (cubic spline)
  std::vector<MeasuredChannel> channels;  // i [A] and/or x [m]; info.state is an LcOutput
  std::vector<std::string> notes;
};

// Reads a trace CSV with columns t, e and at least one of i, x (empty cell = not sampled).
// InputError (naming the file) for: no t or t not strictly increasing, no e column, a
// thomson_ring channel (v, i1, i2, z), no i or x, fewer than kMinChannelSamples samples in a
// channel, a channel sampled outside the span of e. Other columns are ignored with a note.
LcTraceData LoadLcTrace(const std::string& path);

struct LcIdentifyOptions : LeastSquaresOptions {
  std::vector<std::string> free;  // any of R, C, L_inf, k1, k2, m, K_s (K_s: spring rigs)
  // Bounds on the physical values, by name; default [start / 100, start · 100].
  std::map<std::string, std::pair<double, double>> bounds;
  std::map<std::string, double> noise;  // sd per channel (i [A], x [m]); absent: estimated
  // Each trace starts on the equilibrium orbit at its first row, at rest with the gap at
  // x_e + initial_gap_offset (as `maglev simulate --gap-offset` starts).
  double initial_gap_offset = 1e-6;  // [m]
  double rtol = 1e-8;  // CVODES relative tolerance of states and sensitivities
  // Stopping tolerances: tighter than the ring's defaults (an LC fit is cheap).
  LcIdentifyOptions() {
    function_tolerance = 1e-8;
    parameter_tolerance = 1e-10;
    gradient_tolerance = 1e-12;
  }
  std::string Validate() const;  // reason, or "" if usable
};

struct LcIdentifyResult {
  FitReport report;     // converged == true (else IdentifyTunedLc throws)
  TunedLcModel fitted;  // the model with the fitted values in `nominal`
  // The fitted model at every row of each trace: columns t, e, i, x (s, V, A, m).
  struct Trace {
    std::vector<double> t, e, i, x;
  };
  std::vector<Trace> fitted_traces;
};

// InputError: unknown or repeated names in free, bounds or noise; K_s free on a gravity rig;
// a start outside its bounds; a supply e that does not resolve the carrier (< 10 samples per
// period); too few residuals. SolverError if the fit does not converge, with the reason.
LcIdentifyResult IdentifyTunedLc(const TunedLcModel& model, std::vector<LcTraceData> traces,
                                 const LcIdentifyOptions& options,
                                 Progress* progress = nullptr);

}  // namespace maglev::identify
