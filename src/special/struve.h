// Modified Struve functions L0, L1 (A&S 12.2) and the differences I_nu - L_nu, which are
// small where I_nu and L_nu are both huge (I0(x) - L0(x) ~ 2/(pi x)) and lose every digit
// when formed by subtraction. The differences are computed directly:
//   x <= 2       alternating power series of I_nu - L_nu (loses < 1 digit there);
//   2 < x <= 40  the integral I_nu - L_nu = (2 (x/2)^nu / (sqrt(pi) Gamma(nu+1/2)))
//                  * int_0^{pi/2} exp(-x cos t) sin^{2nu} t dt      (DLMF 11.5.2 with 10.32.2),
//                by a 64-point Gauss–Legendre rule (converged to rounding for x <= 40);
//   x > 40       the asymptotic series I0 - L0 ~ (2/pi) sum c_m (2m)!/x^(2m+1),
//                I1 - L1 ~ (2/pi) sum d_m (2m)!/x^(2m), from expanding (1 - t^2)^(nu - 1/2).
#pragma once

namespace maglev::special {

// I0(x) - L0(x) and I1(x) - L1(x) for x >= 0, both in one call (they share the work).
struct BesselMinusStruve {
  double d0;
  double d1;
};
BesselMinusStruve BesselIMinusStruveL(double x);

// L0(x), L1(x) for x >= 0 (power series for x <= 2, I_nu - (I_nu - L_nu) above).
double StruveL0(double x);
double StruveL1(double x);

}  // namespace maglev::special
