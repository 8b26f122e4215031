// Filon-type integration of a Chebyshev series against e^{i omega t}: the modified moments
//   mu_n(omega) = int_{-1}^{1} T_n(t) e^{i omega t} dt
// by forward recurrence (stable for n <= omega; derived from 2 T_n = T'_{n+1}/(n+1) -
// T'_{n-1}/(n-1) and integration by parts), so int p(t) e^{i omega t} dt = sum_n c_n mu_n
// is exact for the interpolant p however many oscillations the panel holds.
#pragma once

#include <complex>
#include <vector>

namespace maglev::detail {

// mu_0 .. mu_{count-1}; requires omega >= count (checked by the caller).
void ChebyshevFourierMoments(double omega, int count, std::vector<std::complex<double>>* mu);

}  // namespace maglev::detail
