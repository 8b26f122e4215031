// The fleet report (`maglev report --fleet`, docs/fleets.md): many rigs, each identified on
// several runs (the layout `maglev batch plan` writes: <out>/<rig>/<run>/<command>.json):
// one row per rig with its latest parameters, the drift of each parameter from the rig's first
// run to its latest in units of their combined standard error, drifted rigs first, and one
// trend figure per parameter with its ±σ band.
#pragma once

#include <string>
#include <vector>

namespace maglev::reports {

struct FleetReportOptions {
  std::vector<std::string> results;  // .../<rig>/<run>/<command>.json, fit results
  std::string out;                   // the HTML file (written atomically)
  std::string title = "maglev fleet report";
  double drift_sigma = 3.0;  // a parameter drifted when |latest − first| > drift_sigma · √(σ_first² + σ_latest²)
  bool progress = true;
};

// One parameter of one rig between its first and its latest run.
struct ParameterDrift {
  std::string rig, parameter, unit, first_run, latest_run;
  double first = 0.0, latest = 0.0, sigma_first = 0.0, sigma_latest = 0.0;
  double sigmas = 0.0;  // (latest − first) / √(σ_first² + σ_latest²)
  bool drifted = false;
};

// Pessimistic default: nothing written.
struct FleetOutcome {
  bool written = false;
  size_t rigs = 0, results = 0, figures = 0;
  std::vector<ParameterDrift> drifts;  // every rig and free parameter with two runs or more
  bool drifted() const;
};

// InputError naming the file: not a fit result, no <rig>/<run>/ folders above it, two results
// of one rig and run, drift_sigma not > 0. SolverError if gnuplot fails.
FleetOutcome WriteFleetReport(const FleetReportOptions& options);

}  // namespace maglev::reports
