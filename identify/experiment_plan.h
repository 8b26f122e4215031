// Experiment planning (`maglev plan`, docs/experiment_planning.md): for candidate experiments
// of a rig driven by a setting (the ring's V_rms), the standard errors every free parameter
// would get, from the expected Fisher information at the fitted model (PredictPrecision), and,
// to check that promise, the standard deviation replicated fits of simulated experiments
// achieve.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "identify/trace_identification.h"
#include "rig/rig.h"

namespace maglev::identify {

struct CandidateExperiment {
  std::string name;
  std::vector<double> V_rms;              // one trace per value [V] (the ring's supply)
  double duration = 1.0;                  // s
  double rate = 5000.0;                   // rows per second [Hz]
  std::map<std::string, double> noise;    // channel → noise sd (its unit): the measured channels
  std::map<std::string, double> rates;    // channel → its own sample rate [Hz] (a camera); else every row
  int repeats = 1;                        // identical experiments, their noise independent
};

struct CandidateOutcome {
  std::string name;
  PredictedPrecision predicted;
  std::vector<std::optional<double>> achieved;  // --verify: sd over the replicated fits, per parameter
  int replicates = 0, failed = 0;               // fits run, fits that did not converge
};

// The candidate's traces: rows at `rate` from 0 to `duration`, each channel at its rate.
// InputError naming the candidate for a channel the rig cannot measure, a rate above the
// trace's, or a rig that needs a measured input.
std::vector<TraceData> CandidateTraces(const Rig& rig, const CandidateExperiment& c);

// Predicts each candidate; with verify > 0 also fits `verify` seeded replicates of each (the
// model's outputs plus Gaussian noise as planned) and reports the sd of every parameter.
std::vector<CandidateOutcome> PlanExperiments(Rig& rig, const std::vector<CandidateExperiment>& candidates,
                                              const std::vector<std::string>& free, double rtol, int verify,
                                              uint64_t seed, Progress* progress = nullptr);

}  // namespace maglev::identify
