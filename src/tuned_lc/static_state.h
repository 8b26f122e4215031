// The static (equilibrium) state of the tuned-LC suspension, eqs 7-11.
#pragma once


#include "tuned_lc/model.h"

namespace maglev {

struct TunedLcStatic {
  double omega = 0.0;  // supply angular frequency 2 pi f [rad/s]
  double L_e = 0.0;    // L(x_e) [H]
  double K_x = 0.0;    // dL/dx at x_e [H/m] (< 0)
  double K_2x = 0.0;   // d2L/dx2 at x_e [H/m^2]
  double rho = 0.0;    // 1/(C omega) - L_e omega [ohm], eq 9 (< 0 above resonance)
  double A_e = 0.0;    // coefficient of sin(omega t) [A], eq 9: E R / (rho^2 + R^2)
  double B_e = 0.0;    // coefficient of cos(omega t) [A], eq 9: E rho / (rho^2 + R^2)
  double F_e = 0.0;    // mean attractive force -K_x (A_e^2 + B_e^2) / 4 [N], eq 10
  double x_0 = 0.0;    // spring: gap at which the leaf spring is relaxed, x_e + F_e/K_s [m]
  double weight_mismatch = 0.0;  // gravity: F_e - m g [N] (0 up to rounding)
};

TunedLcStatic ComputeTunedLcStatic(const TunedLcParameters& p);

}  // namespace maglev
