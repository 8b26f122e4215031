#include "ring/ring_equilibrium.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ring_test_models.h"

namespace maglev {
namespace {

using testing::Table1Model;
using testing::Table1SemiEmpiricalModel;
using testing::WeakCoupling;

TEST(RingEquilibrium, PerturbationHeightsMatchThePaper) {
  // Published: Maximov et al. (2020) §5.3 report equilibrium heights 0.0794 m (120 V) and
  // 0.147 m (180 V) from eq 44 with the Table 1 exponential M(z); printed to 3 digits, so
  // the tolerance is half a unit of the last printed digit plus rounding of Table 1.
  const RingModel model = Table1Model();
  EXPECT_NEAR(*SolveRingEquilibrium(model, 120.0).z0_perturbation, 0.0794, 1e-4);
  EXPECT_NEAR(*SolveRingEquilibrium(model, 180.0).z0_perturbation, 0.147, 1e-3);
}

TEST(RingEquilibrium, SemiEmpiricalModelInvertsItsVoltageLine) {
  // Expectation: eq 52 was built from eq 44 with V_rms = γ z + δ (eq 50), so eq 44 with the
  // semi-empirical M(z) must return z0 = (V_rms − δ)/γ exactly (closed form), to the
  // bracketing tolerance.
  const RingModel model = Table1SemiEmpiricalModel();
  for (double v : {60.0, 120.0, 180.0}) {
    const double expected = (v - model.parameters[kMz1]) / model.parameters[kMz0];
    EXPECT_NEAR(*SolveRingEquilibrium(model, v).z0_perturbation, expected, 1e-12) << v;
  }
}

TEST(RingEquilibrium, ReportsWhenTheVoltageCannotLiftTheRing) {
  const RingEquilibrium eq = SolveRingEquilibrium(Table1Model(), 20.0);
  EXPECT_FALSE(eq.z0_perturbation.has_value());
  EXPECT_FALSE(eq.z0_periodic.has_value());
  EXPECT_NE(eq.perturbation_note.find("cannot lift"), std::string::npos) << eq.perturbation_note;
}

TEST(RingEquilibrium, MeanForceBalancesTheWeight) {
  // At each reported height the corresponding mean force must equal m g (the equation the
  // root finder solves, checked independently of its internals) to 1e-9 relative.
  const RingEquilibrium eq = SolveRingEquilibrium(Table1Model(), 150.0);
  EXPECT_NEAR(eq.mean_force, eq.weight, 1e-9 * eq.weight);
  EXPECT_NEAR(eq.mean_force_exact, eq.weight, 1e-9 * eq.weight);
}

TEST(RingEquilibrium, FirstOrderFormulasConvergeToExactInWeakCoupling) {
  // Eqs 44, 55, 56 are first order in M; their errors relative to the exact phasor solution
  // are O(k²) with k² = ω²M²/|Z1 Z2|. Scaling M by s must shrink them ~s²: we require at
  // least a 50-fold drop for s = 0.1 (ideal 100), and agreement to 1e-3 at s = 0.1.
  const RingModel strong = Table1Model();
  const RingModel weak = WeakCoupling(strong, 0.1);
  const RingEquilibrium a = SolveRingEquilibrium(strong, strong.supply.V_rms);
  const RingEquilibrium b = SolveRingEquilibrium(weak, weak.supply.V_rms);
  auto rel = [](double x, double y) { return std::fabs(x - y) / std::fabs(y); };
  const double ea = rel(*a.z0_perturbation, *a.z0_periodic);
  const double eb = rel(*b.z0_perturbation, *b.z0_periodic);
  EXPECT_LT(eb, ea / 50.0);
  EXPECT_LT(eb, 1e-3);
  EXPECT_LT(rel(b.i2_rms, b.i2_rms_exact), 1e-3);
  EXPECT_LT(rel(b.i1_rms, b.i1_rms_exact), 1e-3);
}

TEST(RingEquilibrium, PerturbationWaveformsApproachExactOnes) {
  // Eqs 47–49 against the exact periodic solution over one period, in weak coupling (s = 0.1):
  // currents agree to 1e-3 of their amplitude, and the height ripples to 1e-2 of the ripple.
  const RingModel weak = WeakCoupling(Table1Model(), 0.1);
  const RingEquilibrium eq = SolveRingEquilibrium(weak, weak.supply.V_rms);
  const RingWaveforms w = EquilibriumWaveforms(weak, eq, 101);
  ASSERT_EQ(w.names.size(), 8u);
  double i1_amp = 0, i2_amp = 0, di1 = 0, di2 = 0, dz = 0;
  for (size_t k = 0; k < w.columns[0].size(); ++k) {
    i1_amp = std::max(i1_amp, std::fabs(w.columns[5][k]));
    i2_amp = std::max(i2_amp, std::fabs(w.columns[6][k]));
    di1 = std::max(di1, std::fabs(w.columns[2][k] - w.columns[5][k]));
    di2 = std::max(di2, std::fabs(w.columns[3][k] - w.columns[6][k]));
    // Compare the ripples about their own means (the means differ by the height error).
    dz = std::max(dz, std::fabs((w.columns[4][k] - *eq.z0_perturbation) -
                                (w.columns[7][k] - *eq.z0_periodic)));
  }
  EXPECT_LT(di1, 1e-3 * i1_amp);
  EXPECT_LT(di2, 1e-3 * i2_amp);
  EXPECT_LT(dz, 1e-2 * eq.ripple_amplitude);
  // The ripple amplitude is g/(4ω²) when I2 ≈ −jωM I1/(jωl2): the force's 2ω part equals its
  // mean, m g, and m z̈ ≈ m g cos(2ωt). Check that closed form to 2 %.
  const double w0 = weak.omega();
  EXPECT_NEAR(eq.ripple_amplitude, weak.parameters[kGravity] / (4 * w0 * w0),
              0.02 * eq.ripple_amplitude);
}

}  // namespace
}  // namespace maglev
