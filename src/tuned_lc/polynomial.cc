#include "tuned_lc/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace maglev {

namespace {

// b(s) and b'(s) in one pass of Horner's rule (b ascending, degree >= 1).
void EvaluateWithSlope(const Polynomial& b, std::complex<double> s, std::complex<double>* value,
                       std::complex<double>* slope) {
  std::complex<double> v = b.back(), d = 0.0;
  for (size_t k = b.size() - 1; k-- > 0;) {
    d = d * s + v;
    v = v * s + b[k];
  }
  *value = v;
  *slope = d;
}

// The eigenvalues of the scaled companion matrix of b (degree N): z^N = −Σ c_k z^k with
// c_k = b_k S^k / (b_N S^N), first row −c_{N−1} … −c_0, ones below the diagonal. `Matrix` is a
// fixed-capacity type for the small degrees of the rigs (no heap allocation per call), or MatrixXd.
template <class Matrix>
std::vector<std::complex<double>> CompanionEigenvalues(const Polynomial& b, double S, int N) {
  Matrix companion = Matrix::Zero(N, N);
  for (int k = 0; k < N; ++k) companion(0, N - 1 - k) = -b[static_cast<size_t>(k)] * std::pow(S, k - N) / b[static_cast<size_t>(N)];
  for (int k = 1; k < N; ++k) companion(k, k - 1) = 1.0;
  Eigen::EigenSolver<Matrix> solver(companion, /*computeEigenvectors=*/false);
  std::vector<std::complex<double>> z(static_cast<size_t>(N));
  for (int k = 0; k < N; ++k) z[static_cast<size_t>(k)] = solver.eigenvalues()[k];
  return z;
}

}  // namespace

std::vector<std::complex<double>> PolynomialRoots(const Polynomial& input) {
  Polynomial a = input;
  while (!a.empty() && a.back() == 0.0) a.pop_back();
  if (a.empty()) throw std::logic_error("PolynomialRoots: the zero polynomial has no roots");
  // Roots at s = 0 (trailing zero coefficients) are exact.
  std::vector<std::complex<double>> roots;
  size_t lead_zeros = 0;
  while (lead_zeros + 1 < a.size() && a[lead_zeros] == 0.0) ++lead_zeros;
  roots.assign(lead_zeros, 0.0);
  const Polynomial b(a.begin() + static_cast<long>(lead_zeros), a.end());
  const int N = static_cast<int>(b.size()) - 1;
  if (N >= 1) {
    const double S = std::pow(std::abs(b[0] / b[N]), 1.0 / N);
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 12, 12>;
    const std::vector<std::complex<double>> z =
        N <= 12 ? CompanionEigenvalues<Small>(b, S, N) : CompanionEigenvalues<Eigen::MatrixXd>(b, S, N);
    for (int k = 0; k < N; ++k) {
      // Newton's iteration polishes each eigenvalue while it lowers |b(s)| (compared squared).
      std::complex<double> s = z[static_cast<size_t>(k)] * S, value, slope;
      EvaluateWithSlope(b, s, &value, &slope);
      double residual = std::norm(value);
      for (int it = 0; it < 8 && residual > 0.0; ++it) {
        if (slope == 0.0) break;
        const std::complex<double> next = s - value / slope;
        std::complex<double> next_value, next_slope;
        EvaluateWithSlope(b, next, &next_value, &next_slope);
        const double r = std::norm(next_value);
        if (!(r < residual)) break;
        s = next;
        residual = r;
        value = next_value;
        slope = next_slope;
      }
      // A real polynomial's real roots come out real up to rounding.
      if (std::abs(s.imag()) <= 1e-12 * std::abs(s)) s = s.real();
      roots.push_back(s);
    }
  }
  std::sort(roots.begin(), roots.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() < y.imag();
  });
  return roots;
}

}  // namespace maglev
