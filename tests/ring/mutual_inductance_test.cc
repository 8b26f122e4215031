#include "ring/mutual_inductance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ring/ring_dynamics.h"
#include "ring_test_models.h"

namespace maglev {
namespace {

using testing::Table1Model;
using testing::Table1SemiEmpiricalModel;

// Central differences have truncation error ~h² f'''/6 and rounding ~eps f/h; with h = 1e-6 m
// on curves that vary over centimetres both are below 1e-7 relative.
constexpr double kStep = 1e-6;
constexpr double kFdTolerance = 1e-6;

void ExpectDerivativesMatchFiniteDifferences(const RingModel& model, double z) {
  const auto& p = model.parameters;
  const double w = model.omega();
  auto M = [&](double zz) { return EvaluateMz(model.mutual_inductance, p, w, zz).M; };
  auto dM = [&](double zz) { return EvaluateMz(model.mutual_inductance, p, w, zz).dM; };
  const double fd1 = (M(z + kStep) - M(z - kStep)) / (2 * kStep);
  const double fd2 = (dM(z + kStep) - dM(z - kStep)) / (2 * kStep);
  EXPECT_NEAR(dM(z), fd1, kFdTolerance * std::fabs(fd1)) << "z = " << z;
  EXPECT_NEAR(MzSecondDerivative(model.mutual_inductance, p, w, z), fd2,
              kFdTolerance * std::fabs(fd2)) << "z = " << z;
}

TEST(MutualInductance, ExponentialDerivativesMatchFiniteDifferences) {
  for (double z : {0.001, 0.05, 0.15, 0.3}) ExpectDerivativesMatchFiniteDifferences(Table1Model(), z);
}

TEST(MutualInductance, SemiEmpiricalDerivativesMatchFiniteDifferences) {
  for (double z : {0.001, 0.05, 0.15, 0.3})
    ExpectDerivativesMatchFiniteDifferences(Table1SemiEmpiricalModel(), z);
}

TEST(MutualInductance, SemiEmpiricalSatisfiesItsDefiningEquation) {
  // Eq 51: dM²/dz = −2 m g |Z1|²|Z2|² / (ω² l2 V_rms(z)²) with V_rms(z) = γ z + δ (eq 50).
  const RingModel model = Table1SemiEmpiricalModel();
  const auto& p = model.parameters;
  const double w = model.omega();
  const double z = 0.08;
  const MzValue<double> m = EvaluateMz(model.mutual_inductance, p, w, z);
  const double z1sq = p[kR1] * p[kR1] + w * w * p[kL1] * p[kL1];
  const double z2sq = p[kR2] * p[kR2] + w * w * p[kL2] * p[kL2];
  const double v = p[kMz0] * z + p[kMz1];
  const double expected = -2 * p[kMass] * p[kGravity] * z1sq * z2sq / (w * w * p[kL2] * v * v);
  EXPECT_NEAR(2 * m.M * m.dM, expected, 1e-12 * std::fabs(expected));  // algebraic identity
}

TEST(MutualInductance, MonotoneTableInterpolatesAndStaysMonotone) {
  // Nodes of the Table 1 exponential on a 1 cm grid.
  const RingModel ref = Table1Model();
  std::vector<double> z, m;
  for (int k = 0; k <= 30; ++k) {
    z.push_back(0.01 * k);
    m.push_back(EvaluateMz(ref.mutual_inductance, ref.parameters, ref.omega(), z.back()).M);
  }
  const MzCurve curve = MzCurve::Monotone(z, m);
  double prev = INFINITY;
  for (double zz = 0.0; zz <= 0.3; zz += 0.0007) {
    double v = 0, dv = 0, d2v = 0;
    curve.Evaluate(zz, &v, &dv, &d2v);
    EXPECT_LT(v, prev + 1e-18);  // Fritsch–Carlson keeps decreasing data decreasing
    prev = v;
    const double exact = EvaluateMz(ref.mutual_inductance, ref.parameters, ref.omega(), zz).M;
    // Cubic interpolation error on a 1 cm grid of a curve with decay length 4.4 cm (1/β2):
    // about h⁴ β2⁴/384 ≈ 7e-5 relative; 1e-3 leaves margin for the limited slopes.
    EXPECT_NEAR(v, exact, 1e-3 * exact) << "z = " << zz;
  }
  double v = 0, dv = 0, d2v = 0;
  curve.Evaluate(0.05, &v, &dv, &d2v);
  EXPECT_DOUBLE_EQ(v, m[5]);  // a Hermite curve passes through its nodes
}

TEST(RingDynamics, StateJacobianMatchesFiniteDifferences) {
  const RingModel model = Table1Model();
  const auto& p = model.parameters;
  const double w = model.omega();
  const double x[kRingStates] = {6.0, -70.0, 0.07, 0.3};
  for (RingContact contact : {RingContact::kFlying, RingContact::kResting}) {
    double jac[kRingStates * kRingStates];
    RingStateJacobian(model.mutual_inductance, p, w, contact, 100.0, x, jac);
    for (int col = 0; col < kRingStates; ++col) {
      const double h = 1e-6 * std::max(1.0, std::fabs(x[col]));
      double xp[kRingStates], xm[kRingStates], fp[kRingStates], fm[kRingStates];
      std::copy(x, x + kRingStates, xp);
      std::copy(x, x + kRingStates, xm);
      xp[col] += h;
      xm[col] -= h;
      RingRhs<double>(model.mutual_inductance, p, w, contact, 100.0, xp, fp);
      RingRhs<double>(model.mutual_inductance, p, w, contact, 100.0, xm, fm);
      for (int row = 0; row < kRingStates; ++row) {
        const double fd = (fp[row] - fm[row]) / (2 * h);
        // Tolerance near sqrt(step) scaled by the entry (Pinocchio convention), plus an
        // absolute floor for entries that vanish analytically.
        EXPECT_NEAR(jac[row + kRingStates * col], fd, 1e-5 * std::fabs(fd) + 1e-6)
            << "row " << row << " col " << col;
      }
    }
  }
}

}  // namespace
}  // namespace maglev
