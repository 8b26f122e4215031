// The identification's gradient: the ring's forward sensitivities (8 free parameters, as the
// bench identify run: R1, l1, R2, beta and the four exponential-M(z) parameters) over the 2.5 s
// switch-on at V_rms = 120 V, outputs at 5 kHz, with DOP853 (S carried outside the error test)
// and CVODES Adams (S in the error test), at several rtol. For each: wall time (best of 5),
// accepted steps, and the largest error of i1, z and of every sensitivity column against a
// reference (CVODES Adams at rtol 1e-12), relative to that column's peak. Then DOP853's forward
// run alone, what a fit's trial point costs (RigDescription::forward_run_is_exact): its steps
// are those of the sensitivity run, its outputs the same bit for bit.
// Usage: sensitivity_integrators [MODEL.toml]; run by bench/identify/run.sh.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ring/ring_dynamics.h"
#include "ring/ring_model.h"
#include "ring/ring_sensitivity.h"

namespace {

using namespace maglev;

const std::vector<int> kFree = {kR1, kL1, kR2, kBeta, kMz0, kMz1, kMz2, kMz3};

// As RingRig::Prepare: atol = rtol × each state's peak in the switch-on (A, A, m, m/s).
RingSensitivityOptions Options(RingIntegrator integrator, double rtol, const std::vector<double>& peaks) {
  RingSensitivityOptions o;
  o.integrator = integrator;
  o.ode.rtol = rtol;
  o.ode.atol.clear();
  for (double peak : peaks) o.ode.atol.push_back(rtol * peak);
  return o;
}

struct Errors {
  double i1 = 0.0, z = 0.0, sens_i1 = 0.0, sens_z = 0.0;
};

Errors Compare(const OutputRun& run, const OutputRun& ref) {
  Errors e;
  const size_t K = ref.values.size() / ref.num_outputs, P = ref.num_free;
  auto worst = [&](size_t out, bool sens, size_t j) {
    double peak = 0.0, err = 0.0;
    for (size_t k = 0; k < K; ++k) {
      const double a = sens ? run.Sensitivity(k, out)[j] : run.Value(k, out);
      const double b = sens ? ref.Sensitivity(k, out)[j] : ref.Value(k, out);
      peak = std::max(peak, std::fabs(b));
      err = std::max(err, std::fabs(a - b));
    }
    return peak > 0.0 ? err / peak : err;
  };
  e.i1 = worst(kOutI1, false, 0);
  e.z = worst(kOutZ, false, 0);
  for (size_t j = 0; j < P; ++j) {
    e.sens_i1 = std::max(e.sens_i1, worst(kOutI1, true, j));
    e.sens_z = std::max(e.sens_z, worst(kOutZ, true, j));
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string model_path = argc > 1 ? argv[1] : "datasets/thomson_ring/maximov2020.toml";
  RingModel model = LoadRingModel(model_path);
  model.supply.V_rms = 120.0;
  std::vector<double> times;
  for (int k = 0; k <= 12500; ++k) times.push_back(k / 5000.0);

  RingSensitivityOptions plain;
  plain.ode.rtol = 1e-10;
  plain.ode.atol = {1e-13};
  plain.sensitivities = false;
  const RingSensitivityResult forward = SimulateRingSensitivities(model, {}, times, plain);
  std::vector<double> peaks(kRingStates, 0.0);
  for (size_t k = 0; k < times.size(); ++k)
    for (size_t i = 0; i < kRingStates; ++i)
      peaks[i] = std::max(peaks[i], std::fabs(forward.outputs.Value(k, RingOutputOfState(i))));
  const RingSensitivityResult ref =
      SimulateRingSensitivities(model, kFree, times, Options(RingIntegrator::kCvodes, 1e-12, peaks));
  std::printf("%-8s %-6s %10s %8s %10s %10s %12s %12s\n", "method", "rtol", "time [s]", "steps",
              "err i1", "err z", "err dI1/dth", "err dz/dth");
  for (RingIntegrator integrator : {RingIntegrator::kDop853, RingIntegrator::kCvodes}) {
    for (double rtol : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      const RingSensitivityOptions o = Options(integrator, rtol, peaks);
      double best = INFINITY;
      RingSensitivityResult run;
      for (int repeat = 0; repeat < 5; ++repeat) {
        const auto start = std::chrono::steady_clock::now();
        run = SimulateRingSensitivities(model, kFree, times, o);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
      const Errors e = Compare(run.outputs, ref.outputs);
      std::printf("%-8s %-6.0e %10.4f %8ld %10.2e %10.2e %12.2e %12.2e\n",
                  integrator == RingIntegrator::kDop853 ? "dop853" : "adams", rtol, best,
                  run.statistics.steps, e.i1, e.z, e.sens_i1, e.sens_z);
    }
  }
  std::printf("DOP853 forward run alone (a trial point), time relative to the same rtol's run with S:\n");
  for (double rtol : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    RingSensitivityOptions o = Options(RingIntegrator::kDop853, rtol, peaks);
    double best_with = INFINITY, best_without = INFINITY;
    RingSensitivityResult with, without;
    for (int repeat = 0; repeat < 5; ++repeat) {
      auto start = std::chrono::steady_clock::now();
      o.sensitivities = true;
      with = SimulateRingSensitivities(model, kFree, times, o);
      best_with = std::min(best_with, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      start = std::chrono::steady_clock::now();
      o.sensitivities = false;
      without = SimulateRingSensitivities(model, kFree, times, o);
      best_without = std::min(best_without, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    const bool same = with.outputs.values == without.outputs.values;
    std::printf("%-8s %-6.0e %10.4f %8ld  %.3f of %.4f s; outputs %s\n", "dop853", rtol, best_without,
                without.statistics.steps, best_without / best_with, best_with,
                same ? "bit for bit those with S" : "DIFFER from those with S");
  }
  return 0;
}
