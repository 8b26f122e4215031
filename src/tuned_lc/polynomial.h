// Real polynomials with ascending coefficients (c[k] multiplies s^k) and their complex roots.
#pragma once

#include <complex>
#include <vector>

namespace maglev {

using Polynomial = std::vector<double>;

Polynomial Add(const Polynomial& a, const Polynomial& b);
Polynomial Scale(const Polynomial& a, double k);
Polynomial Multiply(const Polynomial& a, const Polynomial& b);
std::complex<double> Evaluate(const Polynomial& a, std::complex<double> s);

// All roots of `a` (leading coefficient nonzero): eigenvalues of the companion matrix of the
// polynomial in z = s / S, with S = |a_0 / a_N|^(1/N) so the scaled coefficients are balanced,
// then Newton polishing on the unscaled polynomial (kept only while the residual drops).
// Sorted by decreasing real part, then by increasing imaginary part.
std::vector<std::complex<double>> PolynomialRoots(const Polynomial& a);

}  // namespace maglev
