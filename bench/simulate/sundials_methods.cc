// Survey of SUNDIALS methods on the simulation benchmark problem (10 s of the Table 1 ring at
// V_rms = 120 V, rtol 1e-9, atol 1e-10), to measure how close any SUNDIALS integrator can come
// to the 100× target against SciPy's DOP853. Every method integrates maglev's own RingRhs with
// the same contact logic as simulate_scipy.py (lift-off and landing events only; the mean
// height from ∫z dt, carried as a fifth state whose error is not controlled).
//
//   cvodes-adams     CVODES Adams–Moulton, fixed-point iteration (maglev's default method)
//   arkode-verner    ARKODE ERK, Verner 8-5-6 (6th order, 8 stages)
//   arkode-fehlberg  ARKODE ERK, Fehlberg 13-7-8 (SUNDIALS' only 8th-order explicit table)
//   arkode-dop853    ARKODE ERK with DOP853's own 12-stage 8th-order tableau (Hairer, Nørsett &
//                    Wanner, Solving ODEs I, §II.10), read at run time from Debian's SciPy; its
//                    5th-order embedding + FSAL stage as ARKODE's linear error estimate, I controller.
//
// Also measures one RingRhs evaluation, so that each method's time splits into right-hand side
// and solver overhead. Usage: sundials_methods MODEL.toml [DOP853_TABLE.txt [METHOD]]
// (METHOD runs that one alone, e.g. under `perf record`).
#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "ring/ring_dynamics.h"
#include "ring/ring_events.h"
#include "ring/ring_model.h"

namespace {

using namespace maglev;

constexpr double kDuration = 10.0, kRtol = 1e-9, kAtol = 1e-10;
constexpr int kStates = kRingStates + 1;  // + ∫z dt

struct Problem {
  RingModel model;
  RingContact contact = RingContact::kResting;
  long rhs_calls = 0;
};

int Rhs(double t, N_Vector y, N_Vector ydot, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->rhs_calls;
  const double* x = N_VGetArrayPointer(y);
  double* f = N_VGetArrayPointer(ydot);
  RingRhs<double>(p->model.mutual_inductance, p->model.parameters, p->model.omega(), p->contact,
                  p->model.supply.Voltage(t), x, f);
  f[kRingStates] = x[kZ];
  return 0;
}

int Roots(double, N_Vector y, double* g, void* data) {
  auto* p = static_cast<Problem*>(data);
  double all[kNumRingEvents];
  RingEventFunctions<double>(p->model.mutual_inductance, p->model.parameters, p->model.omega(),
                             p->contact, N_VGetArrayPointer(y), all);
  g[0] = all[kTouchdown];
  return 0;
}

// A failed SUNDIALS call as a SolverError naming the function, the flag (by the integrator's
// own GetReturnFlagName: CVODES or ARKODE's ERKStep) and the time reached.
void Check(int flag, const char* what, bool cvodes = true, double t = 0.0) {
  if (flag >= 0) return;
  char* name = cvodes ? CVodeGetReturnFlagName(flag) : ERKStepGetReturnFlagName(flag);
  const std::string text = std::string(what) + " failed at t = " + std::to_string(t) + " s with " +
                           (name ? name : std::to_string(flag));
  std::free(name);
  throw SolverError(text);
}

// A SUNDIALS constructor's result: NULL is a failure (out of memory).
template <class T>
T Created(T object, const char* what) {
  if (!object) throw SolverError(std::string(what) + " returned NULL");
  return object;
}

// DOP853's c, A (12×12, row-major), b and E5 (13 values; the 13th weights f at the new point),
// one number per line in that order, as written by run.sh from scipy's dop853_coefficients.
ARKodeButcherTable LoadDop853Table(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  if (v.size() != 12 + 144 + 12 + 13) throw std::runtime_error(path + ": expected 181 numbers");
  // 13 stages: stage 13 evaluates f at the new solution (row = b, c = 1) so that the
  // embedding can use DOP853's E5, which includes that FSAL stage.
  ARKodeButcherTable B = Created(ARKodeButcherTable_Alloc(13, SUNTRUE), "ARKodeButcherTable_Alloc");
  const double* c = v.data();
  const double* a = c + 12;
  const double* b = a + 144;
  const double* e5 = b + 12;
  for (int i = 0; i < 12; ++i) {
    B->c[i] = c[i];
    B->b[i] = b[i];
    B->d[i] = b[i] - e5[i];  // ŷ = y − h Σ E5_i k_i: the 5th-order solution
    for (int j = 0; j < 12; ++j) B->A[i][j] = a[12 * i + j];
    B->A[12][i] = b[i];
  }
  B->c[12] = 1.0;
  B->b[12] = 0.0;
  B->d[12] = -e5[12];
  B->q = 8;
  B->p = 5;
  return B;
}

struct Run {
  double seconds = 1e30;  // best of the repeats
  long steps = 0, rhs = 0;
  double mean_height = 0.0;  // over the last 6 supply cycles, m
  std::vector<double> i1;    // samples every `sample_period`, A (dense output)
};

// Integrates over [0, duration] with restarts at lift-off and landing, `repeats` times.
// sample_period > 0 also records i1 at its multiples, from the method's dense output.
Run Integrate(const RingModel& model, const std::string& method, ARKodeButcherTable dop853,
              double rtol, double duration, double sample_period, int repeats) {
  Run best;
  for (int repeat = 0; repeat < repeats; ++repeat) {
    Problem p{model};
    SUNContext ctx = nullptr;
    if (SUNContext_Create(nullptr, &ctx) != 0) throw SolverError("SUNContext_Create failed");
    N_Vector y = Created(N_VNew_Serial(kStates, ctx), "N_VNew_Serial");
    N_Vector atol = Created(N_VNew_Serial(kStates, ctx), "N_VNew_Serial");
    // Fused kernels: one pass per linear combination (ARKODE −40 % time, CVODES unchanged).
    if (N_VEnableFusedOps_Serial(y, SUNTRUE) != 0) throw SolverError("N_VEnableFusedOps_Serial failed");
    N_VConst(0.0, y);
    N_VConst(kAtol, atol);
    NV_Ith_S(atol, kRingStates) = 1e30;  // ∫z: not error-controlled, as a CVODES quadrature
    const bool cvodes = method == "cvodes-adams";
    void* mem = nullptr;
    SUNNonlinearSolver nls = nullptr;
    int direction = -1;
    const auto t0 = std::chrono::steady_clock::now();
    if (cvodes) {
      mem = Created(CVodeCreate(CV_ADAMS, ctx), "CVodeCreate");
      Check(CVodeInit(mem, Rhs, 0.0, y), "CVodeInit");
      Check(CVodeSetUserData(mem, &p), "CVodeSetUserData");
      Check(CVodeSVtolerances(mem, rtol, atol), "CVodeSVtolerances");
      Check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
      nls = Created(SUNNonlinSol_FixedPoint(y, 0, ctx), "SUNNonlinSol_FixedPoint");
      Check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver");
      Check(CVodeRootInit(mem, 1, Roots), "CVodeRootInit");
      Check(CVodeSetRootDirection(mem, &direction), "CVodeSetRootDirection");
    } else {
      mem = Created(ERKStepCreate(Rhs, 0.0, y, ctx), "ERKStepCreate");
      Check(ERKStepSetUserData(mem, &p), "ERKStepSetUserData");
      Check(ERKStepSVtolerances(mem, rtol, atol), "ERKStepSVtolerances");
      Check(ERKStepSetMaxNumSteps(mem, 1000000), "ERKStepSetMaxNumSteps");
      if (method == "arkode-fehlberg") {
        Check(ERKStepSetTableNum(mem, ARKODE_FEHLBERG_13_7_8), "ERKStepSetTableNum");
      } else if (method == "arkode-verner") {
        Check(ERKStepSetTableNum(mem, ARKODE_VERNER_8_5_6), "ERKStepSetTableNum");
      } else if (method == "arkode-dop853" && dop853) {
        Check(ERKStepSetTable(mem, dop853), "ERKStepSetTable");
        double no_params[3] = {0.0, 0.0, 0.0};
        // I controller on the embedding order, no error bias, safety 0.9: the best of ARKODE's
        // controllers on this problem (PID default: 23 073 steps; I: 21 553).
        Check(ERKStepSetAdaptivityMethod(mem, 2, 1, 0, no_params), "ERKStepSetAdaptivityMethod");
        Check(ERKStepSetErrorBias(mem, 1.0), "ERKStepSetErrorBias");
        Check(ERKStepSetSafetyFactor(mem, 0.9), "ERKStepSetSafetyFactor");
      } else {
        throw std::runtime_error("unknown method " + method);
      }
      Check(ERKStepRootInit(mem, 1, Roots), "ERKStepRootInit");
      Check(ERKStepSetRootDirection(mem, &direction), "ERKStepSetRootDirection");
    }
    const double window = 6.0 / model.supply.f, t_window = duration - window;
    double t = 0.0, q_window = 0.0;
    long steps = 0, next_sample = 1;
    bool past_window = false;
    std::vector<double> samples;
    while (t < duration) {
      double tout = past_window ? duration : t_window;
      if (sample_period > 0.0) tout = std::min(tout, static_cast<double>(next_sample) * sample_period);
      const int flag = cvodes ? CVode(mem, tout, y, &t, CV_NORMAL)
                              : ERKStepEvolve(mem, tout, y, &t, ARK_NORMAL);
      Check(flag, cvodes ? "CVode" : "ERKStepEvolve", cvodes, t);
      if (flag == CV_ROOT_RETURN) {  // == ARK_ROOT_RETURN
        double* x = N_VGetArrayPointer(y);
        p.contact = p.contact == RingContact::kFlying
                        ? RingLand(model.mutual_inductance, model.parameters, model.omega(), x)
                        : RingLiftOff(x);
        long segment = 0;
        Check(cvodes ? CVodeGetNumSteps(mem, &segment) : ERKStepGetNumSteps(mem, &segment),
              cvodes ? "CVodeGetNumSteps" : "ERKStepGetNumSteps", cvodes, t);
        steps += segment;
        Check(cvodes ? CVodeReInit(mem, t, y) : ERKStepReInit(mem, Rhs, t, y),
              cvodes ? "CVodeReInit" : "ERKStepReInit", cvodes, t);
        continue;
      }
      if (sample_period > 0.0 && t == static_cast<double>(next_sample) * sample_period) {
        samples.push_back(NV_Ith_S(y, kI1));
        ++next_sample;
      }
      if (!past_window && t == t_window) {
        past_window = true;
        q_window = NV_Ith_S(y, kRingStates);
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    long segment = 0;
    Check(cvodes ? CVodeGetNumSteps(mem, &segment) : ERKStepGetNumSteps(mem, &segment),
          cvodes ? "CVodeGetNumSteps" : "ERKStepGetNumSteps", cvodes, t);
    if (seconds < best.seconds) {
      best = {seconds, steps + segment, p.rhs_calls,
              (NV_Ith_S(y, kRingStates) - q_window) / window, std::move(samples)};
    }
    if (cvodes) CVodeFree(&mem); else ERKStepFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    N_VDestroy(y);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
  }
  return best;
}

// Seconds per RingRhs evaluation (flying, at varying states), best of 5 batches of 1e6.
double RhsSeconds(const RingModel& model) {
  double best = 1e30, sink = 0.0;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 1000000; ++k) {
      const double x[kRingStates] = {20.0, -300.0, 0.08 + 1e-9 * k, 0.01};
      double f[kRingStates];
      RingRhs<double>(model.mutual_inductance, model.parameters, model.omega(),
                      RingContact::kFlying, model.supply.Voltage(1e-6 * k), x, f);
      sink += f[kI1];
    }
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (sink == 42.0) std::puts("");  // keeps the loop from being optimised away
  return best / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: sundials_methods MODEL.toml [DOP853_TABLE.txt [METHOD]]\n");
    return 2;
  }
  try {
    RingModel model = LoadRingModel(argv[1]);
    model.supply.V_rms = 120.0;
    ARKodeButcherTable dop853 = argc > 2 ? LoadDop853Table(argv[2]) : nullptr;
    std::vector<std::string> methods = {"cvodes-adams", "arkode-verner", "arkode-fehlberg"};
    if (dop853) methods.push_back("arkode-dop853");
    if (argc > 3) methods = {argv[3]};
    const double rhs = argc > 3 ? 0.0 : RhsSeconds(model);  // alone: profile the solver only
    std::printf("rhs_ns %.1f\n", rhs * 1e9);
    // Dense-output accuracy: i1 sampled at 5 kHz over the first second (lift-off, the jump and
    // the settling), against CVODES Adams at rtol 1e-13; its own error is bounded by how far it
    // moves from rtol 1e-12 (printed as reference_change).
    const double period = 2e-4;
    const Run reference = Integrate(model, "cvodes-adams", nullptr, 1e-13, 1.0, period, 1);
    const Run coarser = Integrate(model, "cvodes-adams", nullptr, 1e-12, 1.0, period, 1);
    auto max_difference = [](const std::vector<double>& a, const std::vector<double>& b) {
      if (a.size() != b.size()) throw std::runtime_error("sample counts differ");
      double worst = 0.0;
      for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::fabs(a[k] - b[k]));
      return worst;
    };
    std::printf("reference_change %.3e\n", max_difference(reference.i1, coarser.i1));
    for (const std::string& method : methods) {
      const Run r = Integrate(model, method, dop853, kRtol, kDuration, 0.0, 5);
      const Run sampled = Integrate(model, method, dop853, kRtol, 1.0, period, 1);
      const double worst = max_difference(sampled.i1, reference.i1);
      std::printf(
          "%s seconds %.6f steps %ld rhs %ld mean_height %.12f rhs_share %.2f "
          "sampled_i1_max_error %.3e sampled_rhs_per_step %.1f\n",
          method.c_str(), r.seconds, r.steps, r.rhs, r.mean_height,
          static_cast<double>(r.rhs) * rhs / r.seconds, worst,
          static_cast<double>(sampled.rhs) / static_cast<double>(sampled.steps));
    }
    if (dop853) ARKodeButcherTable_Free(dop853);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sundials_methods: %s\n", e.what());
    return 1;
  }
  return 0;
}
