// Integrals of t K1(t) and t I1(t) in closed form through the modified Struve functions
// (used for the radial integrals of eqs 9 and 11 over a winding's radial thickness):
//   int_0^x t K1(t) dt = (pi x / 2) [K1(x) L0(x) + K0(x) L1(x)]           -> pi/2 as x -> inf
//   int_x^inf t K1(t) dt = (pi x / 2) [K1(x) (I0 - L0)(x) + K0(x) (I1 - L1)(x)]
//   int_0^x t I1(t) dt = (pi x / 2) [I1(x) L0(x) - I0(x) L1(x)]
//                      = (pi x / 2) [I0(x) (I1 - L1)(x) - I1(x) (I0 - L0)(x)]
// The tail form follows from the first by the Wronskian I0 K1 + I1 K0 = 1/x; it has no
// cancellation at large x, where pi/2 - int_0^x would lose everything.
#pragma once

namespace maglev::special {

// int_0^x t K1(t) dt, x >= 0.
double IntegralTK1(double x);
// exp(x) * int_x^inf t K1(t) dt, x > 0.
double ScaledIntegralTK1Tail(double x);
// exp(-x) * int_0^x t I1(t) dt, x >= 0 (power series below x = 2).
double ScaledIntegralTI1(double x);

}  // namespace maglev::special
