// Synthetic experiments on the RL spring–mass test rig (rl_spring_rig.cc) for the Monte-Carlo
// tests: an input, the truth simulated by the engine, seeded Gaussian noise on i and y.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "identify/trace_identification.h"
#include "io/csv.h"
#include "rig/registry.h"

namespace maglev::testing {

// A model file of the rig with the given values of R, L0, x0, m, k, c, y_offset.
struct RlSpringValues {
  double R = 2.0, L0 = 0.01, x0 = 0.02, m = 0.05, k = 500.0, c = 0.5, y_offset = 1e-3;
  std::string Toml() const {
    char text[512];
    std::snprintf(text, sizeof text,
                  "system = \"rl_spring\"\n[parameters]\nR = %.17g\nL0 = %.17g\nx0 = %.17g\nm = %.17g\n"
                  "k = %.17g\nc = %.17g\ny_offset = %.17g\n",
                  R, L0, x0, m, k, c, y_offset);
    return text;
  }
};

// The input u(t) [V] at `rate` Hz for `duration` s.
inline TraceData RlSpringInput(const std::function<double(double)>& u, double duration, double rate) {
  TraceData trace;
  trace.file = "input";
  auto w = std::make_shared<Waveform>();
  const int n = static_cast<int>(std::lround(duration * rate));
  for (int k = 0; k <= n; ++k) {
    const double t = k / rate;
    trace.t.push_back(t);
    w->t.push_back(t);
    w->v.push_back(u(t));
  }
  w->FitCubicSpline();
  trace.input = w;
  return trace;
}

// The noise-free columns t, u, i, y of the model file `model` driven by `input` (rtol 1e-10).
inline std::vector<std::vector<double>> RlSpringTruth(const std::string& model, const TraceData& input) {
  std::unique_ptr<Rig> truth = LoadRig(model);
  std::vector<TraceData> traces = {input};
  std::vector<std::string> notes;
  truth->Prepare(traces, 1e-10, &notes);
  return identify::SimulateTrace(*truth, traces[0], {}).columns;
}

// `clean` with seeded N(0, σ²) noise on i and y, written to `path` (columns t, u, i, y).
inline std::string WriteRlSpringTrace(std::vector<std::vector<double>> columns, double sigma_i,
                                      double sigma_y, uint64_t seed, const std::string& path) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> ni(0.0, sigma_i), ny(0.0, sigma_y);
  for (double& v : columns[2]) v += ni(rng);
  for (double& v : columns[3]) v += ny(rng);
  WriteCsv(path, {"t", "u", "i", "y"}, columns);
  return path;
}

}  // namespace maglev::testing
