// DOP853 (src/sim/dop853.h) against exact solutions and, step by step, against SciPy's
// solve_ivp(method="DOP853") on the Table 1 ring (tests/ring/dop853_scipy_reference.py, run at
// test time with Debian's python3-scipy, which scripts/setup.sh installs).
#include "sim/dop853.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ring/ring_dynamics.h"
#include "ring/ring_events.h"
#include "ring_test_models.h"

namespace maglev {
namespace {

OdeOptions Tolerances(double rtol, double atol) {
  OdeOptions o;
  o.rtol = rtol;
  o.atol = {atol};
  return o;
}

TEST(Dop853, OscillatorQuadratureAndRootMatchExactSolution) {
  // Expectation: x'' = −x from (1, 0) is x = cos t, x' = −sin t; the quadrature ∫x dt = sin t;
  // the falling root of x is at t = π/2. The global error of an 8th-order method at rtol 1e-12
  // over 10 rad stays far below 1e-9; the root is located to kRootTolerance (1e-12 s) on the
  // 7th-order dense output, whose error is of the same order as the step's.
  Dop853Integrator::Problem p;
  p.num_states = 2;
  p.num_quadratures = 1;
  p.rhs = [](double, const double* y, double* f) {
    f[0] = y[1];
    f[1] = -y[0];
    f[2] = y[0];
  };
  p.num_roots = 1;
  p.root_directions = {-1};
  p.roots = [](double, const double* x, double* g) { g[0] = x[0]; };
  Dop853Integrator integrator(std::move(p), Tolerances(1e-12, 1e-14), 10.0);
  const double x0[2] = {1.0, 0.0};
  integrator.Reset(0.0, x0);
  double t = 0.0, x[2], q[1];
  std::vector<int> fired;
  ASSERT_FALSE(integrator.AdvanceTo(3.0, &t, x, q, &fired));
  EXPECT_EQ(fired[0], -1);
  EXPECT_NEAR(t, M_PI / 2, 2e-12);
  // The next falling crossing is at 5π/2 > 3: the call reaches 3 without a new event.
  ASSERT_TRUE(integrator.AdvanceTo(3.0, &t, x, q, &fired));
  EXPECT_NEAR(x[0], std::cos(3.0), 1e-10);
  EXPECT_NEAR(x[1], -std::sin(3.0), 1e-10);
  EXPECT_NEAR(q[0], std::sin(3.0), 1e-10);
  ASSERT_FALSE(integrator.AdvanceTo(10.0, &t, x, q, &fired));
  EXPECT_NEAR(t, 5 * M_PI / 2, 2e-12);
  ASSERT_TRUE(integrator.AdvanceTo(10.0, &t, x, q, &fired));
  EXPECT_EQ(t, 10.0);
  EXPECT_NEAR(x[0], std::cos(10.0), 1e-9);
  EXPECT_NEAR(q[0], std::sin(10.0), 1e-9);
}

// x'' = −ω² x from (1, 0) with its sensitivity s = ∂x/∂ω carried: s'' = −ω² s − 2ω x.
Dop853Integrator::Problem OscillatorWithSensitivity(double omega, bool carried) {
  Dop853Integrator::Problem p;
  p.num_states = 2;
  p.num_carried = carried ? 2 : 0;
  p.rhs = [omega, carried](double, const double* y, double* f) {
    f[0] = y[1];
    f[1] = -omega * omega * y[0];
    if (!carried) return;
    f[2] = y[3];
    f[3] = -omega * omega * y[2] - 2.0 * omega * y[0];
  };
  return p;
}

TEST(Dop853, CarriedSensitivitiesLeaveTheStepsAloneAndMatchTheExactDerivative) {
  // The carried components are outside the error test: the accepted steps and the states are
  // bit for bit those of the run without them. Their values: the exact ∂x/∂ω = −t sin ωt, to
  // the method's global error at rtol 1e-12 (1e-9 over 10 periods, as the oscillator test).
  const double omega = 2.0;
  const OdeOptions o = Tolerances(1e-12, 1e-12);
  Dop853Integrator plain(OscillatorWithSensitivity(omega, false), o);
  Dop853Integrator with(OscillatorWithSensitivity(omega, true), o);
  plain.RecordSteps(true);
  with.RecordSteps(true);
  const double x0[4] = {1.0, 0.0, 0.0, 0.0};
  plain.Reset(0.0, x0);
  with.Reset(0.0, x0);
  double t = 0.0, xp[2], xw[4];
  for (int k = 1; k <= 40; ++k) {
    const double tk = 0.25 * M_PI * k / omega * 2.0;
    ASSERT_TRUE(plain.AdvanceTo(tk, &t, xp));
    ASSERT_TRUE(with.AdvanceTo(tk, &t, xw));
    EXPECT_EQ(xw[0], xp[0]);
    EXPECT_EQ(xw[1], xp[1]);
    EXPECT_NEAR(xw[2], -tk * std::sin(omega * tk), 1e-9) << tk;
  }
  EXPECT_EQ(with.StepTimes(), plain.StepTimes());
}

TEST(Dop853, CarriedSensitivitiesAreTheDerivativeOfTheDiscreteSolution) {
  // With a fixed step h = 0.6 (initial_step = max_step, a loose tolerance so that none is
  // rejected) s differs from the exact −t sin ωt by up to 2e-5 (measured), yet it must be the
  // derivative of the discrete solution: against central differences of that solution in ω
  // with δ = 1e-4 (truncation δ²/6 ∂³x/∂ω³ ≈ 1.7e-9 t³, measured 1.6e-9 (1 + t³); rounding
  // 1e-16/δ), at the step ends and on the dense output between them (both linear in the
  // stages). Tolerance 1e-8 (1 + t³): 1e-6 at t = 4.5, where s − exact is 2e-5.
  const double omega = 2.0, delta = 1e-4, h = 0.6;
  OdeOptions o = Tolerances(1e-2, 1e-2);
  o.initial_step = h;
  o.max_step = h;
  auto run = [&](double w, bool carried, std::vector<double>* out) {
    Dop853Integrator d(OscillatorWithSensitivity(w, carried), o);
    const double x0[4] = {1.0, 0.0, 0.0, 0.0};
    d.Reset(0.0, x0);
    double t = 0.0, x[4];
    for (int k = 1; k <= 30; ++k) {
      ASSERT_TRUE(d.AdvanceTo(0.15 * k, &t, x));
      out->push_back(carried ? x[2] : x[0]);
    }
    EXPECT_EQ(d.Statistics().error_test_failures, 0);
  };
  std::vector<double> s, up, down;
  run(omega, true, &s);
  run(omega + delta, false, &up);
  run(omega - delta, false, &down);
  double worst_exact = 0.0;
  for (size_t k = 0; k < s.size(); ++k) {
    const double t = 0.15 * static_cast<double>(k + 1);
    EXPECT_NEAR(s[k], (up[k] - down[k]) / (2.0 * delta), 1e-8 * (1.0 + t * t * t)) << t;
    worst_exact = std::max(worst_exact, std::fabs(s[k] + t * std::sin(omega * t)));
  }
  EXPECT_GT(worst_exact, 1e-5);  // the discrete derivative really differs from the exact one
}

TEST(Dop853, ErrorFallsAsTheEighthPowerOfTheStep) {
  // Expectation: a fixed step (initial_step = max_step = h, tolerances so loose that no step
  // is rejected) on y' = y, y(0) = 1 over [0, 4]: the global error of an 8th-order method falls
  // by 2^8 = 256 when h halves (here between h = 1 and 0.5; ±30 % for higher-order terms).
  auto error_at = [](double h) {
    Dop853Integrator::Problem p;
    p.num_states = 1;
    p.rhs = [](double, const double* y, double* f) { f[0] = y[0]; };
    OdeOptions o = Tolerances(0.5, 1e3);
    o.initial_step = o.max_step = h;
    Dop853Integrator integrator(std::move(p), o, 4.0);
    const double y0 = 1.0;
    integrator.Reset(0.0, &y0);
    double t = 0.0, y = 0.0;
    EXPECT_TRUE(integrator.AdvanceTo(4.0, &t, &y));
    EXPECT_EQ(integrator.Statistics().error_test_failures, 0);
    return std::fabs(y - std::exp(4.0));
  };
  const double ratio = error_at(1.0) / error_at(0.5);
  EXPECT_GT(ratio, 256 * 0.7);
  EXPECT_LT(ratio, 256 * 1.3);
}

// SciPy's reference output, keyed by line tag.
struct ScipyReference {
  long steps = -1, liftoff_steps = -1;
  std::vector<double> step_times;
  std::vector<double> final_state;
  std::vector<std::vector<double>> samples;  // t, i1, i2, z, zdot
  double liftoff = NAN;
};

bool RunScipy(ScipyReference* ref) {
  const std::string cmd =
      "/usr/bin/python3 " + testing::SourcePath("tests/ring/dop853_scipy_reference.py") + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return false;
  std::string text;
  char buffer[4096];
  while (size_t got = fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, got);
  if (pclose(pipe) != 0) {
    ADD_FAILURE() << "dop853_scipy_reference.py failed:\n" << text.substr(0, 2000);
    return false;
  }
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    std::vector<double> v;
    for (double d; ls >> d;) v.push_back(d);
    if (tag == "steps") ref->steps = static_cast<long>(v.at(0));
    if (tag == "step") ref->step_times.push_back(v.at(0));
    if (tag == "final") ref->final_state = v;
    if (tag == "sample") ref->samples.push_back(v);
    if (tag == "liftoff") ref->liftoff = v.at(0);
    if (tag == "liftoff_steps") ref->liftoff_steps = static_cast<long>(v.at(0));
  }
  return ref->steps > 0 && ref->final_state.size() == 4 && std::isfinite(ref->liftoff);
}

Dop853Integrator::Problem RingProblem(const RingModel& model, const RingContact& contact) {
  Dop853Integrator::Problem p;
  p.num_states = kRingStates;
  p.rhs = [&model, &contact](double t, const double* x, double* f) {
    RingRhs<double>(model.mutual_inductance, model.parameters, model.omega(), contact,
                    model.supply.Voltage(t), x, f);
  };
  return p;
}

// |a − b| relative to max(1, |b|): "the same solution to 1e-10" for currents of tens of A.
double Difference(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::fabs(b)); }

TEST(Dop853, SameStepsAndSolutionAsScipyOnTheRing) {
  // Expectation: SciPy's DOP853 (same coefficients, error norm, controller and first step;
  // src/sim/dop853.h) on the same ring in flight over 0.1 s at rtol 1e-9: the same number of
  // accepted steps ending at the same times (to 1e-6 of the step, i.e. ~1e-9 s), and the same
  // solution — at the end and from the dense output at 5 kHz — to 1e-10. The two codes round
  // differently; why the step times drift by more than round-off, and why 0.1 s and not
  // longer, is in the script's docstring (amplified round-off of the error estimate).
  ScipyReference ref;
  if (!RunScipy(&ref)) GTEST_SKIP() << "no /usr/bin/python3 with SciPy (scripts/setup.sh)";
  const RingModel model = testing::Table1Model();
  const RingContact contact = RingContact::kFlying;
  Dop853Integrator integrator(RingProblem(model, contact), Tolerances(1e-9, 1e-10), 0.1);
  integrator.RecordSteps(true);
  const double x0[kRingStates] = {5.0, -28.0, 0.08, 0.0};  // as the script (not zero currents)
  integrator.Reset(0.0, x0);
  double t = 0.0, x[kRingStates];
  double worst_sample = 0.0;
  for (const std::vector<double>& s : ref.samples) {
    ASSERT_TRUE(integrator.AdvanceTo(s[0], &t, x));
    for (int i = 0; i < kRingStates; ++i) worst_sample = std::max(worst_sample, Difference(x[i], s[1 + i]));
  }
  ASSERT_TRUE(integrator.AdvanceTo(0.1, &t, x));
  EXPECT_LT(worst_sample, 1e-10);
  EXPECT_EQ(integrator.Statistics().steps, ref.steps);
  const std::vector<double>& steps = integrator.StepTimes();
  for (size_t k = 0; k < std::min(steps.size(), ref.step_times.size()); ++k) {
    const double d = std::fabs(steps[k] - ref.step_times[k]);
    const double h = ref.step_times[k] - (k > 0 ? ref.step_times[k - 1] : 0.0);
    EXPECT_LT(d, 1e-6 * h) << "step " << k << ": t = " << steps[k] << " s, SciPy " << ref.step_times[k];
    if (d >= 1e-10) break;  // the first divergence says it all
  }
  for (int i = 0; i < kRingStates; ++i)
    EXPECT_LT(Difference(x[i], ref.final_state[i]), 1e-10) << "state " << i;

  // Lift-off from rest on the coil, located on the dense output: SciPy's event (Brent's method
  // on its dense output to 4 ulp) within 1e-10 s.
  RingContact resting = RingContact::kResting;
  Dop853Integrator::Problem p = RingProblem(model, resting);
  p.num_roots = 1;
  p.root_directions = {-1};
  p.roots = [&model, &resting](double, const double* state, double* g) {
    double all[kNumRingEvents];
    RingEventFunctions<double>(model.mutual_inductance, model.parameters, model.omega(), resting,
                               state, all);
    g[0] = all[kTouchdown];
  };
  Dop853Integrator lift(std::move(p), Tolerances(1e-9, 1e-10), 0.1);
  const double rest[kRingStates] = {0.0, 0.0, 0.0, 0.0};
  lift.Reset(0.0, rest);
  std::vector<int> fired;
  ASSERT_FALSE(lift.AdvanceTo(0.1, &t, x, nullptr, &fired));
  EXPECT_EQ(fired[0], -1);
  EXPECT_NEAR(t, ref.liftoff, 1e-10);
}

}  // namespace
}  // namespace maglev
