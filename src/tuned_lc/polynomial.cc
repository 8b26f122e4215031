#include "tuned_lc/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace maglev {

namespace {

// b(s) and b'(s) in one pass of Horner's rule (b ascending, degree N >= 1).
void EvaluateWithSlope(const double* b, int N, std::complex<double> s, std::complex<double>* value,
                       std::complex<double>* slope) {
  std::complex<double> v = b[N], d = 0.0;
  for (int k = N; k-- > 0;) {
    d = d * s + v;
    v = v * s + b[k];
  }
  *value = v;
  *slope = d;
}

// The eigenvalues z[0..N) of the scaled companion matrix of b (degree N): z^N = −Σ c_k z^k with
// c_k = b_k S^k / (b_N S^N), first row −c_{N−1} … −c_0, ones below the diagonal. `Matrix` is a
// fixed-capacity type for the small degrees of the rigs (no heap allocation per call), or MatrixXd.
// The companion matrix is already upper Hessenberg, so the real Schur form starts from it
// directly: Eigen's Householder reduction of a Hessenberg matrix is the identity (every
// reflector has a zero tail), so skipping it changes no bit. As in Eigen::EigenSolver, the
// matrix is divided by its largest |entry| for the iteration and T multiplied back, and each
// 2x2 block of T gives the pair (T11 + T00)/2 ± i sqrt|p^2 + T10 T01|, p = (T00 − T11)/2.
template <class Matrix>
void CompanionEigenvalues(const double* b, double S, int N, std::complex<double>* z) {
  Matrix companion = Matrix::Zero(N, N);
  for (int k = 0; k < N; ++k) companion(0, N - 1 - k) = -b[k] * std::pow(S, k - N) / b[N];
  for (int k = 1; k < N; ++k) companion(k, k - 1) = 1.0;
  const double scale = companion.cwiseAbs().maxCoeff();  // >= 1: the subdiagonal ones
  Eigen::RealSchur<Matrix> schur(N);
  schur.computeFromHessenberg(companion / scale, companion, /*computeU=*/false);
  if (schur.info() != Eigen::Success)
    throw std::runtime_error("polynomial roots: the QR iteration of the degree-" + std::to_string(N) +
                             " companion matrix did not converge");
  const Matrix T = schur.matrixT() * scale;
  for (int i = 0; i < N; ++i) {
    if (i == N - 1 || T(i + 1, i) == 0.0) {
      z[i] = T(i, i);
      continue;
    }
    const double p = 0.5 * (T(i, i) - T(i + 1, i + 1));
    const double t0 = T(i + 1, i), t1 = T(i, i + 1);
    const double largest = std::max(std::abs(p), std::max(std::abs(t0), std::abs(t1)));
    const double p0 = p / largest;
    const double w = largest * std::sqrt(std::abs(p0 * p0 + (t0 / largest) * (t1 / largest)));
    z[i] = {T(i + 1, i + 1) + p, w};
    z[i + 1] = {T(i + 1, i + 1) + p, -w};
    ++i;
  }
}

// Roots of b (degree N >= 1, b[0] != 0): companion eigenvalues, each polished by Newton's
// iteration while it lowers |b(s)| (compared squared); real roots come out real to rounding.
// A pair of eigenvalues from one 2x2 block is exactly conjugate, and every step of the polish
// (Horner on real coefficients, the complex quotient, the comparisons) maps conj(s) to the
// conjugate of its result bit for bit, so the lower member is the conjugate of the polished upper.
void CompanionRoots(const double* b, int N, std::complex<double>* roots) {
  const double S = std::pow(std::abs(b[0] / b[N]), 1.0 / N);
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSmallDegree, kMaxSmallDegree>;
  if (N <= kMaxSmallDegree)
    CompanionEigenvalues<Small>(b, S, N, roots);
  else
    CompanionEigenvalues<Eigen::MatrixXd>(b, S, N, roots);
  // The last polished root, before and after its polish.
  std::complex<double> last_start = std::numeric_limits<double>::quiet_NaN(), last_polished = 0.0;
  for (int k = 0; k < N; ++k) {
    if (roots[k] == std::conj(last_start)) {
      roots[k] = std::conj(last_polished);
      continue;
    }
    last_start = roots[k];
    std::complex<double> s = roots[k] * S, value, slope;
    EvaluateWithSlope(b, N, s, &value, &slope);
    double residual = std::norm(value);
    for (int it = 0; it < 8 && residual > 0.0; ++it) {
      if (slope == 0.0) break;
      const std::complex<double> next = s - value / slope;
      std::complex<double> next_value, next_slope;
      EvaluateWithSlope(b, N, next, &next_value, &next_slope);
      const double r = std::norm(next_value);
      if (!(r < residual)) break;
      s = next;
      residual = r;
      value = next_value;
      slope = next_slope;
    }
    if (std::abs(s.imag()) <= 1e-12 * std::abs(s)) s = s.real();
    roots[k] = last_polished = s;
  }
}

}  // namespace

void SmallPolynomialRoots(const double* a, int N, std::complex<double>* roots) {
  if (N < 1 || N > kMaxSmallDegree || a[N] == 0.0)
    throw std::logic_error("SmallPolynomialRoots: need degree 1.." + std::to_string(kMaxSmallDegree) +
                           " and a nonzero leading coefficient, got degree " + std::to_string(N));
  // Roots at s = 0 (trailing zero coefficients) are exact, as in PolynomialRoots.
  int zeros = 0;
  while (a[zeros] == 0.0) roots[zeros++] = 0.0;
  if (zeros < N) CompanionRoots(a + zeros, N - zeros, roots + zeros);
}

std::vector<std::complex<double>> PolynomialRoots(const Polynomial& input) {
  Polynomial a = input;
  while (!a.empty() && a.back() == 0.0) a.pop_back();
  if (a.empty()) throw std::logic_error("PolynomialRoots: the zero polynomial has no roots");
  // Roots at s = 0 (trailing zero coefficients) are exact.
  size_t lead_zeros = 0;
  while (lead_zeros + 1 < a.size() && a[lead_zeros] == 0.0) ++lead_zeros;
  const int N = static_cast<int>(a.size() - lead_zeros) - 1;
  std::vector<std::complex<double>> roots(lead_zeros + static_cast<size_t>(N), 0.0);
  if (N >= 1) CompanionRoots(a.data() + lead_zeros, N, roots.data() + lead_zeros);
  std::sort(roots.begin(), roots.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() < y.imag();
  });
  return roots;
}

}  // namespace maglev
