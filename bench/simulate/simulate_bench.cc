// Benchmark: 10 s of the Table 1 ring at V_rms = 120 V, rtol 1e-9. Prints the best
// wall time of several runs and the final mean height; bench/simulate/run.sh compares it with
// the SciPy DOP853 peer on the same problem.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "ring/ring_model.h"
#include "ring/ring_simulation.h"

int main(int argc, char** argv) {
  using namespace maglev;
  const std::string model_path = argc > 1 ? argv[1] : "datasets/thomson_ring/maximov2020.toml";
  RingModel model = LoadRingModel(model_path);
  model.supply.V_rms = 120.0;
  RingSimulationOptions o;
  o.duration = 10.0;
  o.rate = 100.0;  // output samples are interpolated; they do not drive the steps
  o.ode.rtol = 1e-9;
  o.ode.atol = {1e-10};
  double best = 1e30;
  RingSimulationResult r;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    r = SimulateRing(model, o);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  std::printf("maglev_seconds %.6f\nmaglev_mean_height %.12f\nmaglev_steps %ld\n", best,
              r.mean_height, r.statistics.steps);
  return 0;
}
