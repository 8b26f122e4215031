// The trace-identification engine, one for every rig (rig/rig.h): a joint weighted
// least-squares fit of all traces with the rig's model in the loop, exact gradients from the
// rig's forward sensitivities (formulation in docs/identification.md):
//   minimise ½ Σ_traces Σ_channels Σ_samples ρ(((y_c(t_k; θ) − y_k) / σ_c)²)
// over the fit coordinates θ (log p or p) of the free parameters, within bounds, from the
// model file's values (and optionally from seeded perturbations of them, in parallel). Then
// the uncertainty, the identifiability analysis with the simulated missing-channel check, the
// per-channel statistics and the fitted model at every row of each trace.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "identify/parameter_bounds.h"
#include "identify/profile_likelihood.h"
#include "identify/trace_least_squares.h"
#include "results/fit_report.h"
#include "rig/rig.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::identify {

// What identification and validation share: the channels' noise and the integration tolerance.
struct TraceModelOptions {
  // Noise standard deviation per channel (in its unit); absent: estimated per trace.
  std::map<std::string, double> noise;
  // The integrator's relative tolerance (each rig sets its absolute ones and its default).
  double rtol = 1e-6;
  // Sensor parameters at known values ("z.delay" → 0.004 s, "i1.gain" → 1.02; the sensor model
  // of docs/identification.md); one also in --free starts there.
  std::map<std::string, double> sensors;
  std::string Validate() const;  // reason, or "" if usable
};

struct TraceIdentifyOptions : LeastSquaresOptions, TraceModelOptions {
  std::vector<std::string> free;  // names of Rig::Parameters()
  BoundsMap bounds;               // on the physical values; default FreeParameterBox
  // States whose initial value is fitted for each trace (RigDescription::states names; a log
  // that starts mid-run), as parameters "x0.<state>[<trace number>]"; empty: the rig's start.
  std::vector<std::string> initial_state;
  ProfileOptions profile;         // profile likelihoods after the fit (profile_likelihood.h)
  std::string Validate() const;  // reason, or "" if usable
};

// The rig's defaults (RigDescription: rtol and the stopping tolerances).
TraceIdentifyOptions DefaultIdentifyOptions(const RigDescription& rig);

// The model at every row of a trace: columns t and the rig's outputs.
struct FittedTrace {
  std::string file;  // the trace it follows
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

struct TraceIdentifyResult {
  FitReport report;       // converged == true (else IdentifyTraces throws); report.starts
  FreeParameters fitted;  // the free parameters at the optimum (Rig::FormatModel writes them)
  std::vector<FreeParameters> initial;  // per trace, its fitted initial states (else empty)
  std::map<std::string, double> sensors;  // every sensor parameter not at its default, fitted or fixed
  std::vector<FittedTrace> fitted_traces;
};

// Validates the options against the rig and traces (InputError: unknown or repeated names in
// free, bounds or noise; a start outside its bounds; too few residuals; what Rig::Prepare
// rejects; a --profile name that is not free), prepares the traces, fits, and returns the best
// converged start with its uncertainty and, if asked, the profile likelihoods. SolverError if the model cannot be simulated at its start or no start
// converges, with each start's reason. `progress` (may be null) shows the search.
TraceIdentifyResult IdentifyTraces(Rig& rig, std::vector<TraceData> traces,
                                   const TraceIdentifyOptions& options,
                                   Progress* progress = nullptr);

// The model as it stands, with `p` in place of its values where given and options.sensors
// (nothing fitted: a fitted model file, or identify --validate-on), against traces it was not
// fitted to (`maglev validate`): per channel its statistics, NRMSE fit % and goodness of fit,
// a `misfit` warning where a test rejects, and the predicted traces. InputError as for
// IdentifyTraces; SolverError naming the trace if the model cannot be simulated.
TraceIdentifyResult ValidateTraces(Rig& rig, std::vector<TraceData> traces, const TraceModelOptions& options,
                                   const FreeParameters& p = {});

// The precision an experiment would give (maglev plan, docs/experiment_planning.md): the
// expected Fisher information F = Jᵀ W J of `traces` (their rows, channels and noise; the
// values are not read) at the model's values, and from F⁻¹ the predicted standard error of
// every free parameter; a parameter in a null direction of F (σ_v < rank_tolerance σ_max of the
// column-scaled J) has none. Scores: D = log det F_φ, A = trace F_φ⁻¹, E = the smallest
// eigenvalue of F_φ, with F_φ in relative (log) or half-box (linear) units, as the directions.
struct PredictedPrecision {
  std::vector<std::string> names, units;
  std::vector<double> values;
  std::vector<std::optional<double>> std_error;  // absent: not determined by the experiment
  // correlation[i][j] of the predicted estimates (F⁻¹ normalised); absent where i or j is not determined.
  std::vector<std::vector<std::optional<double>>> correlation;
  double d_score = 0.0, a_score = 0.0, e_score = 0.0;
};
// InputError as IdentifyTraces, and for a channel without a --noise value (the plan must say
// how noisy each channel is) or an initial state asked to be free.
PredictedPrecision PredictPrecision(Rig& rig, std::vector<TraceData> traces, const TraceIdentifyOptions& options);

// The rig's outputs at every row of `trace` with `p` (a trace prepared by Rig::Prepare).
FittedTrace SimulateTrace(const Rig& rig, const TraceData& trace, const FreeParameters& p);

}  // namespace maglev::identify
