// Exponentially scaled modified Bessel functions of real argument, orders 0 and 1:
//   ScaledBesselI(nu, x) = exp(-x) I_nu(x),   ScaledBesselK(nu, x) = exp(x) K_nu(x),   x > 0.
// They stay finite where I_nu overflows and K_nu underflows (x > ~700), so ratios such as
// I0(kR)/K0(kR) can be formed as exp(2kR) * (scaled ratio).
#pragma once

namespace maglev::special {

double ScaledBesselI(int nu, double x);  // nu in {0, 1}, x >= 0
double ScaledBesselK(int nu, double x);  // nu in {0, 1}, x > 0

}  // namespace maglev::special
