// The contact events of the jumping ring, shared by SimulateRing and the identification's
// sensitivity model so that both switch modes by one rule:
//   resting → flying  (lift-off) when the instantaneous lifting force i1 i2 M'(z) rises to m g;
//   flying  → resting (landing)  when z falls to 0: inelastic, z = ż = 0, and the ring rests
//                                 unless the lifting force at that instant already exceeds m g.
// All event functions are detected falling through zero.
#pragma once

#include <cmath>

#include "ring/ring_dynamics.h"

namespace maglev {

enum RingEvent : int {
  kTouchdown = 0,  // flying: z → 0 (landing); resting: m g − F → 0 (lift-off)
  kApex = 1,       // flying: ż → 0 from above (a local maximum of z)
  kRangeEnd = 2,   // flying: z_max − z → 0 (the ring leaves the range of M(z))
  kNumRingEvents = 3
};

// Event functions g_k(x) for the current contact mode; z_max is the top of M(z)'s range
// (+inf for closed forms). Templated so that sensitivities can differentiate them.
template <typename T>
void RingEventFunctions(const MzModel& mz, const RingParameters<T>& p, double omega,
                        RingContact contact, const T* x, T* g) {
  const double z_max = mz.z_max();
  if (contact == RingContact::kFlying) {
    g[kTouchdown] = x[kZ];
    g[kApex] = x[kZdot];
    g[kRangeEnd] = std::isfinite(z_max) ? z_max - x[kZ] : T(1.0);
  } else {
    g[kTouchdown] = p[kMass] * p[kGravity] - RingLiftingForce<T>(mz, p, omega, x);
    g[kApex] = T(1.0);
    g[kRangeEnd] = T(1.0);
  }
}

// Lift-off: the state is continuous (ż = 0 at the instant); only the mode changes.
inline RingContact RingLiftOff(double* x) {
  x[kZdot] = 0.0;
  return RingContact::kFlying;
}

// Inelastic landing on the coil top: z = ż = 0 in place; returns the mode after the impact.
inline RingContact RingLand(const MzModel& mz, const RingParameters<double>& p, double omega,
                            double* x) {
  x[kZ] = 0.0;
  x[kZdot] = 0.0;
  const double lift = RingLiftingForce<double>(mz, p, omega, x);
  return lift <= p[kMass] * p[kGravity] ? RingContact::kResting : RingContact::kFlying;
}

}  // namespace maglev
