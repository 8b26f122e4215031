// The ratio I1(z)/I0(z) for complex z with Re z >= 0: all the core model of eq 11 needs
// of complex-argument Bessel functions (beta R with beta = sqrt(k^2 + j omega mu sigma)).
//   |z| <= 50: the continued fraction I1/I0 = 1/(2/z + 1/(4/z + 1/(6/z + ...))) (A&S 9.6.26
//              recurrence), evaluated by the modified Lentz algorithm;
//   |z| > 50:  the ratio of the Hankel expansions of I1 and I0 (A&S 9.7.1); the neglected
//              exp(-2z) terms are below 1e-30 for |arg z| <= pi/4.
#pragma once

#include <complex>

namespace maglev::special {

std::complex<double> BesselI1OverI0(std::complex<double> z);

}  // namespace maglev::special
