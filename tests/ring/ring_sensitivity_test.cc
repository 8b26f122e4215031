// The identification's Jacobian: forward sensitivities ∂x(t_k)/∂log p_j against central
// finite differences of whole simulations (in this test only), including a run with a
// landing and a second lift-off, where the event jumps of the sensitivities matter. Every test
// runs with both integrators: DOP853 (S carried outside the error test) and CVODES Adams (S in
// the error test).
#include "ring/ring_sensitivity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ring_test_models.h"
#include "ring/ring_dynamics.h"
#include "ring/ring_simulation.h"

namespace maglev {
namespace {

const std::vector<int> kAllSlots = {kR1, kL1, kR2, kL2, kMass, kBeta, kMz0, kMz1, kMz2, kMz3};

std::vector<double> Times(double duration, int n) {
  std::vector<double> t;
  for (int k = 0; k <= n; ++k) t.push_back(duration * k / n);
  return t;
}

class RingSensitivity : public ::testing::TestWithParam<RingIntegrator> {};

RingSensitivityOptions Tight(bool sens, RingIntegrator integrator) {
  RingSensitivityOptions o;
  o.integrator = integrator;
  o.ode.rtol = 1e-11;
  o.ode.atol = {1e-11, 1e-10, 1e-13, 1e-12};
  o.sensitivities = sens;
  return o;
}

// Central differences in θ = log p with step h = 1e-3: truncation error O(h²) ~ 1e-6 of the
// column, plus the integration noise of the two runs, ~ rtol · |x_i| / h (with a factor 20
// for its growth over the run). The tolerance is 1e-4 of each column's peak on top of that.
void CheckAgainstFiniteDifferences(const RingModel& model, double duration, int outputs,
                                    RingIntegrator integrator) {
  const std::vector<double> times = Times(duration, outputs);
  const RingSensitivityResult s = SimulateRingSensitivities(model, kAllSlots, times, Tight(true, integrator));
  const size_t P = kAllSlots.size();
  const double h = 1e-3;
  for (size_t j = 0; j < P; ++j) {
    RingModel plus = model, minus = model;
    plus.parameters[static_cast<size_t>(kAllSlots[j])] *= std::exp(h);
    minus.parameters[static_cast<size_t>(kAllSlots[j])] *= std::exp(-h);
    const RingSensitivityResult a = SimulateRingSensitivities(plus, kAllSlots, times, Tight(false, integrator));
    const RingSensitivityResult b = SimulateRingSensitivities(minus, kAllSlots, times, Tight(false, integrator));
    for (size_t i = 0; i < kRingStates; ++i) {
      double scale = 0.0;  // peak |x_i| over the run
      for (size_t k = 0; k < times.size(); ++k) scale = std::max(scale, std::fabs(s.outputs.Value(k, RingOutputOfState(i))));
      double peak = 0.0, worst = 0.0;
      size_t worst_k = 0;
      for (size_t k = 0; k < times.size(); ++k) {
        const double fd = (a.outputs.Value(k, RingOutputOfState(i)) - b.outputs.Value(k, RingOutputOfState(i))) / (2.0 * h);
        const double exact = s.outputs.Sensitivity(k, RingOutputOfState(i))[j];
        peak = std::max(peak, std::fabs(fd));
        if (std::fabs(exact - fd) > worst) {
          worst = std::fabs(exact - fd);
          worst_k = k;
        }
      }
      EXPECT_LE(worst, 1e-4 * peak + 20.0 * 1e-11 * scale / h)
          << "d x" << i << " / d log p(slot " << kAllSlots[j] << "): worst error " << worst
          << " at t = " << times[worst_k] << " s, column peak " << peak;
    }
  }
}

TEST_P(RingSensitivity, MatchesCentralDifferencesThroughLiftOff) {
  const RingIntegrator integrator = GetParam();
  // 120 V: one lift-off at ~1 ms and a flight towards the equilibrium height.
  RingModel model = testing::Table1Model();
  model.supply.V_rms = 120.0;
  const RingSensitivityResult s = SimulateRingSensitivities(model, kAllSlots, Times(0.3, 60), Tight(false, integrator));
  ASSERT_EQ(s.liftoffs, 1);
  CheckAgainstFiniteDifferences(model, 0.3, 60, integrator);
}

TEST_P(RingSensitivity, MatchesCentralDifferencesThroughLandingAndSecondLiftOff) {
  const RingIntegrator integrator = GetParam();
  // 60 V: the ring hops, lands (inelastic: z = ż = 0, where the current sensitivities jump
  // because the motional EMF vanishes) and lifts off again.
  RingModel model = testing::Table1Model();
  model.supply.V_rms = 60.0;
  const RingSensitivityResult s = SimulateRingSensitivities(model, kAllSlots, Times(1.0, 100), Tight(false, integrator));
  ASSERT_GE(s.landings, 1);
  ASSERT_GE(s.liftoffs, 2);
  CheckAgainstFiniteDifferences(model, 1.0, 100, integrator);
}

TEST_P(RingSensitivity, InitialStateColumnsMatchCentralDifferences) {
  const RingIntegrator integrator = GetParam();
  // A log that starts mid-flight (120 V, the ring 3 cm up and rising, currents on): the columns
  // of the four free initial states (after R1's) against central differences in x0 with
  // h = 1e-6 of each state's scale; truncation O(h²), integration noise rtol |x| / h as in
  // CheckAgainstFiniteDifferences; tolerance 1e-4 of each column's peak on top.
  RingModel model = testing::Table1Model();
  model.supply.V_rms = 120.0;
  const std::vector<double> times = Times(0.2, 80);
  RingSensitivityOptions o = Tight(true, integrator);
  o.initial = {{kI1, 3.0}, {kI2, -50.0}, {kZ, 0.03}, {kZdot, 0.1}};
  const RingSensitivityResult s = SimulateRingSensitivities(model, {kR1}, times, o);
  ASSERT_EQ(s.outputs.num_free, 5u);
  EXPECT_EQ(s.outputs.Value(0, kOutZ), 0.03);  // it starts where it was told, flying
  EXPECT_EQ(s.liftoffs, 0);
  const double scales[kRingStates] = {10.0, 100.0, 0.1, 1.0};  // A, A, m, m/s
  for (size_t q = 0; q < kRingStates; ++q) {
    const double h = 1e-6 * scales[q];
    RingSensitivityOptions plus = Tight(false, integrator), minus = Tight(false, integrator);
    plus.initial = minus.initial = o.initial;
    plus.initial[q].second += h;
    minus.initial[q].second -= h;
    const RingSensitivityResult a = SimulateRingSensitivities(model, {kR1}, times, plus);
    const RingSensitivityResult b = SimulateRingSensitivities(model, {kR1}, times, minus);
    for (size_t i = 0; i < kRingStates; ++i) {
      const size_t out = RingOutputOfState(i);
      double scale = 0.0, peak = 0.0, worst = 0.0;
      for (size_t k = 0; k < times.size(); ++k) {
        scale = std::max(scale, std::fabs(s.outputs.Value(k, out)));
        const double fd = (a.outputs.Value(k, out) - b.outputs.Value(k, out)) / (2.0 * h);
        peak = std::max(peak, std::fabs(fd));
        worst = std::max(worst, std::fabs(s.outputs.Sensitivity(k, out)[1 + q] - fd));
      }
      EXPECT_LE(worst, 1e-4 * peak + 20.0 * 1e-11 * scale / h)
          << "d x" << i << " / d x0_" << q << ": worst " << worst << ", peak " << peak;
    }
  }
}

TEST_P(RingSensitivity, AnInitialStateAtRestIsTheSwitchOnFromRest) {
  const RingIntegrator integrator = GetParam();
  // Given z = 0 (and currents 0) the ring rests on the coil as at switch-on: the same run as
  // without initial states, to the last bit, whatever ż was given.
  RingModel model = testing::Table1Model();
  model.supply.V_rms = 120.0;
  const std::vector<double> times = Times(0.1, 40);
  RingSensitivityOptions o = Tight(false, integrator);
  const RingSensitivityResult from_rest = SimulateRingSensitivities(model, {}, times, o);
  o.initial = {{kZ, 0.0}, {kZdot, 0.5}};
  const RingSensitivityResult given = SimulateRingSensitivities(model, {}, times, o);
  EXPECT_EQ(given.outputs.values, from_rest.outputs.values);
  EXPECT_EQ(given.liftoffs, from_rest.liftoffs);
}

TEST_P(RingSensitivity, StatesMatchSimulateRing) {
  const RingIntegrator integrator = GetParam();
  // The forward model is SimulateRing's: same events, same trajectory (1e-7 m, 1e-5 A).
  RingModel model = testing::Table1Model();
  model.supply.V_rms = 60.0;
  RingSimulationOptions so;
  so.duration = 1.0;
  so.rate = 100.0;
  so.ode.rtol = 1e-10;
  so.ode.atol = {1e-12};
  const RingSimulationResult ref = SimulateRing(model, so);
  const RingSensitivityResult s = SimulateRingSensitivities(model, kAllSlots, ref.trace.t, Tight(true, integrator));
  EXPECT_EQ(s.liftoffs, ref.liftoffs);
  EXPECT_EQ(s.landings, ref.landings);
  for (size_t k = 0; k < ref.trace.t.size(); ++k) {
    EXPECT_NEAR(s.outputs.Value(k, kOutZ), ref.trace.z[k], 1e-7) << ref.trace.t[k];
    EXPECT_NEAR(s.outputs.Value(k, kOutI1), ref.trace.i1[k], 1e-5) << ref.trace.t[k];
  }
}

TEST_P(RingSensitivity, RatesMatchCentralDifferencesInTime) {
  const RingIntegrator integrator = GetParam();
  // The states' rates f(x) reported beside the outputs (a channel delay's derivative) against
  // (x(t + h) − x(t − h)) / 2h, h = 1e-6 s, away from the events: truncation h² x⃛ / 6 (i1'' ~
  // ω² i1) and integration noise ~ rtol |x| / h; tolerance 1e-5 of each rate's peak plus that.
  RingModel model = testing::Table1Model();
  model.supply.V_rms = 120.0;
  std::vector<double> times = {0.0}, plus = {0.0}, minus = {0.0};  // every run starts from rest at 0
  const double h = 1e-6;
  for (int k = 1; k <= 60; ++k) times.push_back(0.01 + 0.3 * k / 60.0 + 1.7e-5);
  for (size_t k = 1; k < times.size(); ++k) plus.push_back(times[k] + h), minus.push_back(times[k] - h);
  const RingSensitivityResult s = SimulateRingSensitivities(model, {}, times, Tight(true, integrator));
  ASSERT_EQ(s.outputs.rates.size(), s.outputs.values.size());
  const RingSensitivityResult a = SimulateRingSensitivities(model, {}, plus, Tight(false, integrator));
  const RingSensitivityResult b = SimulateRingSensitivities(model, {}, minus, Tight(false, integrator));
  for (size_t i = 0; i < kRingStates; ++i) {
    const size_t c = RingOutputOfState(i);
    double peak = 0.0, worst = 0.0, scale = 0.0;
    for (size_t k = 1; k < times.size(); ++k) {
      const double fd = (a.outputs.Value(k, c) - b.outputs.Value(k, c)) / (2.0 * h);
      peak = std::max(peak, std::fabs(fd));
      scale = std::max(scale, std::fabs(s.outputs.Value(k, c)));
      worst = std::max(worst, std::fabs(s.outputs.Rate(k, c) - fd));
    }
    EXPECT_LE(worst, 1e-5 * peak + 20.0 * 1e-11 * scale / h) << "state " << i << ": worst " << worst << ", peak " << peak;
  }
}

// The identification evaluates a trial point with the forward run alone and integrates the
// sensitivities only where Ceres asks for the Jacobian (RigDescription::
// forward_run_is_exact): that is the same cost function only if, with DOP853, the forward
// run's states are bit for bit those of the sensitivity run (S is carried outside the error
// test, so the steps cannot differ; the state rates must be computed alike). Expectation: exact
// equality, through lift-off, landing and a second lift-off at the fit's own tolerances.
TEST(RingSensitivityDop853, TheForwardRunIsBitForBitTheSensitivityRunsStates) {
  for (const double V_rms : {60.0, 120.0}) {
    RingModel model = testing::Table1Model();
    model.supply.V_rms = V_rms;
    RingSensitivityOptions o;
    o.integrator = RingIntegrator::kDop853;
    o.ode.rtol = 1e-9;
    o.ode.atol = {1e-9 * 40.0, 1e-9 * 900.0, 1e-9 * 0.1, 1e-9 * 1.0};
    o.free_scale = {10.6, 0.035, 1e-4, 1e-6, 0.004, 0.45, 4e-4, 1e-4, 4.8, 20.0};
    const std::vector<double> times = Times(1.0, 5000);
    o.sensitivities = true;
    const RingSensitivityResult with = SimulateRingSensitivities(model, kAllSlots, times, o);
    o.sensitivities = false;
    const RingSensitivityResult without = SimulateRingSensitivities(model, kAllSlots, times, o);
    if (V_rms == 60.0) {
      ASSERT_GE(with.landings, 1);
    }
    EXPECT_EQ(with.liftoffs, without.liftoffs) << V_rms;
    EXPECT_EQ(with.statistics.steps, without.statistics.steps) << V_rms;
    ASSERT_EQ(with.outputs.values.size(), without.outputs.values.size());
    size_t differing = 0;
    for (size_t k = 0; k < with.outputs.values.size(); ++k) differing += with.outputs.values[k] != without.outputs.values[k];
    EXPECT_EQ(differing, 0u) << V_rms << " V: outputs that differ";
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, RingSensitivity,
                         ::testing::Values(RingIntegrator::kDop853, RingIntegrator::kCvodes),
                         [](const ::testing::TestParamInfo<RingIntegrator>& param_info) {
                           return param_info.param == RingIntegrator::kDop853 ? "Dop853" : "Cvodes";
                         });

}  // namespace
}  // namespace maglev
