#include "tuned_lc/polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/tools/polynomial.hpp>
#include <boost/math/tools/rational.hpp>
#include <cmath>
#include <stdexcept>

namespace maglev {

namespace {

std::complex<double> Evaluate(const Polynomial& a, std::complex<double> s) {
  return a.empty() ? 0.0 : boost::math::tools::evaluate_polynomial(a.data(), s, a.size());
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
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(N, N);
    for (int k = 0; k < N; ++k) {
      // z^N = -sum c_k z^k with c_k = b_k S^k / (b_N S^N)
      companion(0, N - 1 - k) = -b[k] * std::pow(S, k - N) / b[N];
    }
    for (int k = 1; k < N; ++k) companion(k, k - 1) = 1.0;
    // First row holds -c_{N-1} ... -c_0 (companion(0, j) = -c_{N-1-j}).
    Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
    const Polynomial db = boost::math::tools::polynomial<double>(b.begin(), b.end()).prime().data();
    for (int k = 0; k < N; ++k) {
      std::complex<double> s = solver.eigenvalues()[k] * S;
      double residual = std::abs(Evaluate(b, s));
      for (int it = 0; it < 8 && residual > 0.0; ++it) {
        const std::complex<double> d = Evaluate(db, s);
        if (d == 0.0) break;
        const std::complex<double> next = s - Evaluate(b, s) / d;
        const double r = std::abs(Evaluate(b, next));
        if (!(r < residual)) break;
        s = next;
        residual = r;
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
