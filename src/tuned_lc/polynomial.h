// Real polynomials with ascending coefficients (c[k] multiplies s^k) and their complex roots.
// Arithmetic on them: boost::math::tools::polynomial (characteristic.cc).
#pragma once

#include <complex>
#include <vector>

namespace maglev {

using Polynomial = std::vector<double>;

// All roots of `a` (leading coefficient nonzero): eigenvalues of the companion matrix of the
// polynomial in z = s / S, with S = |a_0 / a_N|^(1/N) so the scaled coefficients are balanced,
// then Newton polishing on the unscaled polynomial (kept only while the residual drops).
// Sorted by decreasing real part, then by increasing imaginary part.
// Throws std::logic_error for the zero polynomial.
std::vector<std::complex<double>> PolynomialRoots(const Polynomial& a);

}  // namespace maglev
