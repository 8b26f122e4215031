// The only translation unit of maglev_core that instantiates the ring model on ceres::Jet.
#include <ceres/jet.h>

#include "ring/ring_dynamics.h"

namespace maglev {

void RingStateJacobian(const MzModel& mz, const RingParameters<double>& p, double omega,
                       RingContact contact, double voltage, const double* x, double* jac) {
  using Jet = ceres::Jet<double, kRingStates>;
  Jet xj[kRingStates], fj[kRingStates];
  for (int i = 0; i < kRingStates; ++i) xj[i] = Jet(x[i], i);
  const RingParameters<Jet> pj = CastParameters<Jet>(p);
  RingRhs<Jet>(mz, pj, omega, contact, Jet(voltage), xj, fj);
  for (int row = 0; row < kRingStates; ++row)
    for (int col = 0; col < kRingStates; ++col) jac[row + kRingStates * col] = fj[row].v[col];
}

}  // namespace maglev
