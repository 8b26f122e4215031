#include "ring/ring_simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "ring/ring_dynamics.h"
#include "ring/ring_equilibrium.h"
#include "ring_test_models.h"

namespace maglev {
namespace {

using testing::Table1Model;
using testing::WeakCoupling;

RingSimulationOptions Options(double duration, double rtol, double rate = 1000.0) {
  RingSimulationOptions o;
  o.duration = duration;
  o.rate = rate;
  o.ode.rtol = rtol;
  o.ode.atol = {rtol * 1e-2};
  return o;
}

TEST(RingSimulation, EnergyBalanceCloses) {
  // Expectation: the power balance of eqs 5–7 (docs/ring_simulation.md) — the supply energy
  // equals resistive + friction + impact losses plus the change in kinetic, potential and
  // magnetic energy. Integrated with rtol 1e-10, the books must close to 1e-7 of the supply.
  const RingSimulationResult r = SimulateRing(Table1Model(), Options(2.5, 1e-10));
  ASSERT_TRUE(r.success);
  EXPECT_GT(r.energy.supply, 100.0);
  EXPECT_LT(std::fabs(r.energy.Imbalance()), 1e-7 * r.energy.supply);
  ASSERT_TRUE(r.liftoff_time.has_value());
}

TEST(RingSimulation, ConvergesAsTolerancesTighten) {
  // Expectation: the rtol = 1e-11 run as reference; the error of the mean height must fall
  // as rtol tightens, and be below 1e-6 m at rtol = 1e-8.
  const RingModel model = Table1Model();
  const double ref = SimulateRing(model, Options(2.0, 1e-11)).mean_height;
  double previous = INFINITY;
  for (double rtol : {1e-5, 1e-7, 1e-9}) {
    const double err = std::fabs(SimulateRing(model, Options(2.0, rtol)).mean_height - ref);
    EXPECT_LT(err, previous) << "rtol " << rtol;
    previous = err;
  }
  EXPECT_LT(std::fabs(SimulateRing(model, Options(2.0, 1e-8)).mean_height - ref), 1e-6);
}

TEST(RingSimulation, Dop853AdamsAndBdfAgree) {
  // Three independent integration methods (DOP853, explicit with events on its dense output;
  // CVODES Adams–Moulton with fixed-point iteration; CVODES BDF with the Jet Jacobian and
  // Newton) on the same transient: agreement to 1e-6 m at rtol 1e-9.
  RingSimulationOptions dop853 = Options(2.0, 1e-9), adams = dop853, bdf = dop853;
  adams.integrator = bdf.integrator = RingIntegrator::kCvodes;
  bdf.ode.method = OdeMethod::kBdf;
  const RingModel model = Table1Model();
  const RingSimulationResult d = SimulateRing(model, dop853), a = SimulateRing(model, adams),
                             b = SimulateRing(model, bdf);
  for (const RingSimulationResult* r : {&a, &b}) {
    EXPECT_NEAR(d.mean_height, r->mean_height, 1e-6);
    EXPECT_NEAR(d.peak_height, r->peak_height, 1e-6);
    EXPECT_NEAR(*d.liftoff_time, *r->liftoff_time, 1e-7);
    EXPECT_EQ(d.landings, r->landings);
  }
}

TEST(RingSimulation, TraceSamplesOfEveryIntegratorMeetTheTolerance) {
  // Expectation: the 5 kHz trace at rtol 1e-9 (atol 1e-11) against a CVODES Adams run at
  // rtol 1e-13 over the 1 s transient with lift-off. Each sample of i1 (amplitude ~20 A) and z
  // (~0.1 m) must be within 1e-5 of the amplitude, i.e. 1e4 rtol for the global error
  // accumulated over ~1000 steps and the dense output (Adams' interpolant is of its current
  // order, DOP853's is 7th order); DOP853's event times within 1e-8 s of the reference's.
  const RingModel model = Table1Model();
  RingSimulationOptions ro = Options(1.0, 1e-13, 5000.0);
  ro.integrator = RingIntegrator::kCvodes;
  ro.ode.atol = {1e-15};
  const RingSimulationResult ref = SimulateRing(model, ro);
  for (RingIntegrator integrator : {RingIntegrator::kDop853, RingIntegrator::kCvodes}) {
    for (OdeMethod method : {OdeMethod::kAdams, OdeMethod::kBdf}) {
      if (integrator == RingIntegrator::kDop853 && method == OdeMethod::kBdf) continue;
      RingSimulationOptions o = Options(1.0, 1e-9, 5000.0);
      o.integrator = integrator;
      o.ode.method = method;
      const RingSimulationResult r = SimulateRing(model, o);
      ASSERT_EQ(r.trace.t.size(), ref.trace.t.size());
      double e_i1 = 0.0, e_z = 0.0;
      for (size_t k = 0; k < r.trace.t.size(); ++k) {
        e_i1 = std::max(e_i1, std::fabs(r.trace.i1[k] - ref.trace.i1[k]));
        e_z = std::max(e_z, std::fabs(r.trace.z[k] - ref.trace.z[k]));
      }
      const std::string name = integrator == RingIntegrator::kDop853 ? "dop853"
                               : method == OdeMethod::kAdams        ? "adams"
                                                                    : "bdf";
      EXPECT_LT(e_i1, 20.0 * 1e-5) << name;
      EXPECT_LT(e_z, 0.1 * 1e-5) << name;
      if (integrator == RingIntegrator::kDop853) {
        EXPECT_NEAR(*r.liftoff_time, *ref.liftoff_time, 1e-8);
      }
    }
  }
}

TEST(RingSimulation, LongTimeMeanHeightMatchesPeriodicSteadyState) {
  // Expectation: the exact periodic steady state at a fixed height (ring_equilibrium). It
  // neglects only the feedback of the 2f height ripple (amplitude g/(4ω²) = 17 µm at 60 Hz)
  // on the mean force; that effect is a fraction of the ripple (M'' δz correlates with the 2f
  // force: docs/ring_equilibrium.md), so after the transient has died out (16 s, slowest
  // decay ~1 s) the two must agree to within one ripple amplitude. Doubling the supply
  // frequency cuts the ripple 4-fold, and the difference must shrink with it (0.1–0.5×),
  // which shows the residual is the ripple effect and not an integration or algebra error.
  double diff[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    RingModel model = Table1Model();
    model.supply.f *= (k + 1);
    model.supply.V_rms *= (k + 1);  // keeps the equilibrium height comparable
    const RingSimulationResult r = SimulateRing(model, Options(16.0, 1e-9, 100.0));
    const RingEquilibrium eq = SolveRingEquilibrium(model, model.supply.V_rms);
    ASSERT_TRUE(eq.z0_periodic.has_value());
    diff[k] = r.mean_height - *eq.z0_periodic;
    EXPECT_LT(std::fabs(diff[k]), eq.ripple_amplitude) << "f = " << model.supply.f;
  }
  EXPECT_GT(diff[1] / diff[0], 0.1);
  EXPECT_LT(diff[1] / diff[0], 0.5);
}

TEST(RingSimulation, PerturbationHeightMatchesSimulationInWeakCoupling) {
  // Expectation: eq 44 (first order in M). Its relative error is O(ω²M²/|Z1 Z2|); at the
  // paper's coupling it is 6 % (0.0795 vs 0.0842 m). With M scaled by 0.1 (and V by 10, see
  // WeakCoupling) the error must drop ~100-fold: below 0.1 %.
  const RingModel strong = Table1Model();
  const RingModel weak = WeakCoupling(strong, 0.1);
  const RingEquilibrium eq = SolveRingEquilibrium(weak, weak.supply.V_rms);
  const RingSimulationResult r = SimulateRing(weak, Options(16.0, 1e-9, 100.0));
  ASSERT_TRUE(eq.z0_perturbation.has_value());
  EXPECT_NEAR(r.mean_height, *eq.z0_perturbation, 1e-3 * *eq.z0_perturbation);
  const RingEquilibrium eq_strong = SolveRingEquilibrium(strong, strong.supply.V_rms);
  EXPECT_GT(std::fabs(*eq_strong.z0_perturbation - *eq_strong.z0_periodic), 0.01 * *eq_strong.z0_periodic);
}

TEST(RingSimulation, SimulatedRmsCurrentsMatchExactPeriodicOnes) {
  // Expectation: the exact fixed-height phasors at z0_periodic. RMS over the last 6 cycles of a
  // 16 s run sampled at 12 kHz (200 samples a cycle; the rectangle rule is spectrally accurate
  // for periodic signals). Tolerance 1e-4 relative: the residual transient and the ripple.
  const RingModel model = Table1Model();
  const RingSimulationResult r = SimulateRing(model, Options(16.0, 1e-9, 12000.0));
  const RingEquilibrium eq = SolveRingEquilibrium(model, model.supply.V_rms);
  const size_t n = 6 * 200;
  double s1 = 0, s2 = 0;
  for (size_t k = r.trace.t.size() - n; k < r.trace.t.size(); ++k) {
    s1 += r.trace.i1[k] * r.trace.i1[k];
    s2 += r.trace.i2[k] * r.trace.i2[k];
  }
  EXPECT_NEAR(std::sqrt(s1 / n), eq.i1_rms_exact, 1e-4 * eq.i1_rms_exact);
  EXPECT_NEAR(std::sqrt(s2 / n), eq.i2_rms_exact, 1e-4 * eq.i2_rms_exact);
}

TEST(RingSimulation, StaysOnTheCoilWhenTheForceIsTooWeak) {
  // Expectation: the instantaneous force is at most about twice the mean force (one 2ω
  // harmonic); at a voltage whose mean force at z = 0 is 30 % of the weight, the ring can
  // never lift off and must stay at z = 0 with no landings.
  RingModel model = Table1Model();
  const double weight = model.parameters[kMass] * model.parameters[kGravity];
  const double f120 = MeanForceExact(model, 0.0, 120.0);
  model.supply.V_rms = 120.0 * std::sqrt(0.3 * weight / f120);  // force ∝ V²
  const RingSimulationResult r = SimulateRing(model, Options(1.0, 1e-8));
  EXPECT_FALSE(r.liftoff_time.has_value());
  EXPECT_EQ(r.peak_height, 0.0);
  EXPECT_EQ(r.mean_height, 0.0);
}

TEST(RingSimulation, MeasuredWaveformReproducesTheSinusoid) {
  // The same supply given as a 50 kHz sampled waveform (linear interpolation, error
  // ~ (ωh)²/8 ≈ 7e-6 relative) must give the same transient to 1e-5 relative.
  const RingModel model = Table1Model();
  RingModel sampled = model;
  auto w = std::make_shared<Waveform>();
  for (int k = 0; k <= 50000; ++k) {
    w->t.push_back(k / 50000.0);
    w->v.push_back(model.supply.Voltage(w->t.back()));
  }
  sampled.supply.measured = w;
  const double a = SimulateRing(model, Options(1.0, 1e-9)).mean_height;
  const double b = SimulateRing(sampled, Options(1.0, 1e-9)).mean_height;
  EXPECT_NEAR(a, b, 1e-5 * a);
}

TEST(RingSimulation, SolverFailureReportsTheTimeReached) {
  // Outputs at 10 Hz need ~100 steps of either integrator between them; a limit of 5 must stop
  // the run with the integrator's reason and the time reached.
  for (RingIntegrator integrator : {RingIntegrator::kDop853, RingIntegrator::kCvodes}) {
    RingSimulationOptions o = Options(1.0, 1e-9, 10.0);
    o.integrator = integrator;
    o.ode.max_steps_between_outputs = 5;
    const std::string reason =
        integrator == RingIntegrator::kCvodes ? "CV_TOO_MUCH_WORK" : "more than 5 steps";
    try {
      SimulateRing(Table1Model(), o);
      ADD_FAILURE() << "no SolverError";
    } catch (const SolverError& e) {
      EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
}

// A streamed run (samples only to the sink, nothing kept) delivers exactly the samples and
// summary of a run that keeps its trace: the same schedule and the same integration, so bit for
// bit equal, for both integrators and a landing (68 V: the ring lifts off and falls back).
TEST(RingSimulation, StreamedSamplesAreTheKeptTrace) {
  for (RingIntegrator integrator : {RingIntegrator::kDop853, RingIntegrator::kCvodes}) {
    RingModel model = Table1Model();
    model.supply.V_rms = 68.0;
    RingSimulationOptions o = Options(0.3, 1e-9, 1234.5);
    o.integrator = integrator;
    const RingSimulationResult kept = SimulateRing(model, o);
    o.keep_trace = false;
    std::vector<RingSample> streamed;
    const RingSimulationResult r =
        SimulateRing(model, o, nullptr, [&](const RingSample& s) { streamed.push_back(s); });
    EXPECT_TRUE(r.trace.t.empty());
    EXPECT_EQ(kept.landings, 1);
    ASSERT_EQ(streamed.size(), kept.trace.t.size());
    EXPECT_EQ(r.samples, static_cast<long>(streamed.size()));
    for (size_t k = 0; k < streamed.size(); ++k) {
      const RingSample& s = streamed[k];
      ASSERT_EQ(s.t, kept.trace.t[k]);
      ASSERT_EQ(s.v, kept.trace.v[k]);
      ASSERT_EQ(s.i1, kept.trace.i1[k]);
      ASSERT_EQ(s.i2, kept.trace.i2[k]);
      ASSERT_EQ(s.z, kept.trace.z[k]);
      ASSERT_EQ(s.zdot, kept.trace.zdot[k]);
    }
    EXPECT_EQ(r.peak_height, kept.peak_height);
    EXPECT_EQ(r.mean_height, kept.mean_height);
    EXPECT_EQ(r.energy.Imbalance(), kept.energy.Imbalance());
    EXPECT_EQ(r.liftoff_time, kept.liftoff_time);
  }
}

TEST(RingSimulation, LeavingTheTableRangeIsAnError) {
  // A table M(z) that ends at 5 cm while the ring rises to ~14 cm (the peak of the Table 1
  // transient): the run must stop with a SolverError, not extrapolate.
  const RingModel ref = Table1Model();
  RingModel model = ref;
  std::vector<double> z, m;
  for (int k = 0; k <= 10; ++k) {
    z.push_back(0.005 * k);
    m.push_back(EvaluateMz(ref.mutual_inductance, ref.parameters, ref.omega(), z.back()).M);
  }
  model.mutual_inductance.kind = MzKind::kTable;
  model.mutual_inductance.curve = std::make_shared<MzCurve>(MzCurve::Monotone(z, m));
  model.mutual_inductance.source = "test table";
  EXPECT_THROW(
      {
        try {
          SimulateRing(model, Options(1.0, 1e-8));
        } catch (const SolverError& e) {
          EXPECT_NE(std::string(e.what()).find("left the modelled range"), std::string::npos);
          throw;
        }
      },
      SolverError);
}

}  // namespace
}  // namespace maglev
