// Mutual inductance of two coaxial circular filaments (the kernel of eq 9), in a form that
// keeps full relative accuracy at every separation.
//
// Maxwell: M = mu0 sqrt(a b) [(2/k - k) K(k) - (2/k) E(k)],  k^2 = 4ab / ((a+b)^2 + d^2),
// loses ~2 log10(1/k) digits as k -> 0 (M ~ k^3 from O(1) terms). With the Landen modulus
// k1 = (1 - k')/(1 + k') = 4ab/(rho1 + rho2)^2 (rho1, rho2 the least and greatest distances
// between the filaments) Maxwell's second form is M = 2 mu0 sqrt(ab/k1) [K(k1) - E(k1)], and
// K - E = (k1^2/3) R_D(0, 1 - k1^2, 1) (Carlson), so
//   M = (2 mu0 / 3) sqrt(a b) k1^(3/2) R_D(0, 1 - k1^2, 1),  1 - k1^2 = 4 rho1 rho2/(rho1 + rho2)^2,
// with no subtraction anywhere.
#pragma once

namespace maglev {

// a, b: radii (m, > 0); d: axial separation (m). Returns H. Infinite if a == b and d == 0.
double FilamentMutualInductance(double a, double b, double d);

}  // namespace maglev
