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
// Throws std::logic_error for the zero polynomial, std::runtime_error if the QR iteration of
// the companion matrix does not converge.
std::vector<std::complex<double>> PolynomialRoots(const Polynomial& a);

// The largest degree SmallPolynomialRoots takes.
constexpr int kMaxSmallDegree = 12;

// The same roots, unsorted, of a[0] + a[1] s + ... + a[N] s^N with 1 <= N <= kMaxSmallDegree
// and a[N] != 0, written to roots[0..N) without heap allocation (the gain design's objective
// calls it ~10^4 times). Same arithmetic as PolynomialRoots, so the same values. Throws
// std::logic_error for a degree outside that range or a zero a[N], std::runtime_error if the QR
// iteration does not converge.
void SmallPolynomialRoots(const double* a, int N, std::complex<double>* roots);

}  // namespace maglev
