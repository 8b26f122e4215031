// Benchmark: 10 s of the Table 1 ring at V_rms = 120 V, rtol 1e-9, atol 1e-10, from rest.
// Times SimulateRing (best of 5) with each integrator in two configurations: the trace at
// 5 kHz (what `maglev simulate` writes) and the mean height only (samples at 100 Hz, which do
// not drive the steps). Accuracy is measured against a reference run, CVODES Adams at rtol
// 1e-13 (atol 1e-15), whose 5 kHz trace is written to REFERENCE.csv for the SciPy peer.
// Usage: simulate_bench MODEL.toml [REFERENCE.csv ("": none) [RTOL [REPEATS]]]; bench/simulate/run.sh compares the
// result with SciPy's solve_ivp(DOP853) on the same problem, compiled_peer.sh with CVODES. RTOL
// (default 1e-9) is maglev's, for runs at equal accuracy; REPEATS (default 5) the runs of which
// the best time is taken.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ring/ring_model.h"
#include "ring/ring_simulation.h"

namespace {

using namespace maglev;

double rtol = 1e-9;

RingSimulationOptions Options(RingIntegrator integrator, OdeMethod method, double rate) {
  RingSimulationOptions o;
  o.duration = 10.0;
  o.rate = rate;
  o.integrator = integrator;
  o.ode.method = method;
  o.ode.rtol = rtol;
  o.ode.atol = {1e-10};
  return o;
}

double MaxError(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) e = std::max(e, std::fabs(a[k] - b[k]));
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string model_path = argc > 1 ? argv[1] : "datasets/thomson_ring/maximov2020.toml";
  if (argc > 3) rtol = std::atof(argv[3]);
  const int repeats = argc > 4 ? std::max(1, std::atoi(argv[4])) : 5;
  RingModel model = LoadRingModel(model_path);
  model.supply.V_rms = 120.0;

  RingSimulationOptions ro = Options(RingIntegrator::kCvodes, OdeMethod::kAdams, 5000.0);
  ro.ode.rtol = 1e-13;
  ro.ode.atol = {1e-15};
  const RingSimulationResult ref = SimulateRing(model, ro);
  std::printf("reference_mean_height %.13f\n", ref.mean_height);
  if (argc > 2 && argv[2][0] != '\0') {
    FILE* f = std::fopen(argv[2], "w");
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", argv[2]);
      return 1;
    }
    for (size_t k = 0; k < ref.trace.t.size(); ++k)
      std::fprintf(f, "%.17g,%.17g,%.17g\n", ref.trace.t[k], ref.trace.i1[k], ref.trace.z[k]);
    std::fclose(f);
  }

  struct Case {
    const char* name;
    RingIntegrator integrator;
    OdeMethod method;
  };
  const Case cases[] = {{"dop853", RingIntegrator::kDop853, OdeMethod::kAdams},
                        {"adams", RingIntegrator::kCvodes, OdeMethod::kAdams}};
  for (const Case& c : cases) {
    for (double rate : {5000.0, 100.0}) {
      const RingSimulationOptions o = Options(c.integrator, c.method, rate);
      double best = 1e30;
      RingSimulationResult r;
      for (int k = 0; k < repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = SimulateRing(model, o);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      const char* config = rate == 5000.0 ? "trace" : "mean";
      std::printf("maglev_%s_%s_seconds %.6f\n", c.name, config, best);
      std::printf("maglev_%s_%s_steps %ld\n", c.name, config, r.statistics.steps);
      std::printf("maglev_%s_%s_mean_height %.13f\n", c.name, config, r.mean_height);
      if (rate == 5000.0) {
        std::printf("maglev_%s_trace_i1_max_error %.3e\n", c.name, MaxError(r.trace.i1, ref.trace.i1));
        std::printf("maglev_%s_trace_z_max_error %.3e\n", c.name, MaxError(r.trace.z, ref.trace.z));
      }
    }
  }
  return 0;
}
