// The templated right-hand side of Thomson's jumping ring, eqs 5–7 of Maximov et al. (2020):
//   l1 i1' + M i2' = V − R1 i1 − M'(z) ż i2          (5)  [d(M i2)/dt = M i2' + M' ż i2]
//   M i1' + l2 i2' =   − R2 i2 − M'(z) ż i1          (6)
//   m z̈ = i1 i2 M'(z) − β ż − m g                    (7)
// State x = (i1 [A], i2 [A], z [m], ż [m/s]). One copy serves double (simulation) and
// ceres::Jet (exact Jacobians and parameter sensitivities).
#pragma once

#include "ring/mutual_inductance.h"
#include "ring/ring_parameters.h"

namespace maglev {

constexpr int kRingStates = 4;
enum RingState : int { kI1 = 0, kI2 = 1, kZ = 2, kZdot = 3 };

// Contact mode: the ring either flies or rests on the coil top, where the contact force
// holds z and ż fixed (lift-off and landing are events of the simulation, not clamps here).
enum class RingContact { kResting, kFlying };

// Lifting force i1 i2 dM/dz (N), eq 7; positive pushes the ring up.
template <typename T>
T RingLiftingForce(const MzModel& mz, const RingParameters<T>& p, double omega, const T* x) {
  return x[kI1] * x[kI2] * EvaluateMz(mz, p, omega, x[kZ]).dM;
}

template <typename T>
void RingRhs(const MzModel& mz, const RingParameters<T>& p, double omega, RingContact contact,
             const T& voltage, const T* x, T* xdot) {
  const T& i1 = x[kI1];
  const T& i2 = x[kI2];
  const bool flying = contact == RingContact::kFlying;
  const T zdot = flying ? x[kZdot] : T(0.0);
  const MzValue<T> m = EvaluateMz(mz, p, omega, x[kZ]);
  const T e1 = voltage - p[kR1] * i1 - m.dM * zdot * i2;  // right-hand side of (5)
  const T e2 = -p[kR2] * i2 - m.dM * zdot * i1;           // right-hand side of (6)
  const T det = p[kL1] * p[kL2] - m.M * m.M;              // > 0 for a physical model
  xdot[kI1] = (p[kL2] * e1 - m.M * e2) / det;
  xdot[kI2] = (p[kL1] * e2 - m.M * e1) / det;
  if (flying) {
    xdot[kZ] = zdot;
    xdot[kZdot] = (i1 * i2 * m.dM - p[kBeta] * zdot) / p[kMass] - p[kGravity];
  } else {
    xdot[kZ] = T(0.0);
    xdot[kZdot] = T(0.0);
  }
}

// Dense Jacobian d(xdot)/dx, column-major 4×4, from the templated RHS with ceres::Jet.
void RingStateJacobian(const MzModel& mz, const RingParameters<double>& p, double omega,
                       RingContact contact, double voltage, const double* x, double* jac);

}  // namespace maglev
