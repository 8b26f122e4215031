#include "tuned_lc/static_state.h"

#include "tuned_lc/dynamics.h"

#include <cmath>

namespace maglev {

TunedLcStatic ComputeTunedLcStatic(const TunedLcParameters& p) {
  // Eqs 7-11 (TunedLcEquilibriumOrbit in dynamics.h, shared with the simulation and the
  // identification's sensitivities).
  const TunedLcDynamics<double> d = MakeTunedLcDynamics<double>(p);
  const TunedLcOrbit<double> o = TunedLcEquilibriumOrbit(d);
  TunedLcStatic s;
  s.omega = d.omega;
  s.L_e = o.L_e;
  s.K_x = o.K_x;
  s.K_2x = p.inductance.d2L(p.x_e);
  s.rho = o.rho;
  s.A_e = o.A_e;
  s.B_e = o.B_e;
  s.F_e = o.F_e;
  if (p.restoring == TunedLcRestoring::kSpring) {
    s.x_0 = o.x_0;
  } else {
    s.weight_mismatch = s.F_e - p.m * p.g;
  }
  return s;
}

}  // namespace maglev
