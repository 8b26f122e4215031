#include "tuned_lc/envelope_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace maglev {

std::vector<double> TunedLcEnvelopeEquilibrium(const TunedLcParameters& p, const TunedLcStatic& st,
                                               const std::optional<TunedLcGains>& gains) {
  std::vector<double> y = {st.A_e, 0.0, st.B_e, 0.0, p.x_e, 0.0};
  if (gains) y.push_back(0.0);
  return y;
}

Eigen::MatrixXd TunedLcEnvelopeJacobian(const TunedLcParameters& p,
                                        const std::optional<TunedLcGains>& gains) {
  using Complex = std::complex<double>;
  const TunedLcStatic st = ComputeTunedLcStatic(p);
  const std::vector<double> y0 = TunedLcEnvelopeEquilibrium(p, st, gains);
  const size_t n = y0.size();
  Eigen::MatrixXd J(n, n);
  std::vector<Complex> y(n), ydot(n);
  for (size_t k = 0; k < n; ++k) {
    const double h = 1e-20 * std::max(1.0, std::abs(y0[k]));
    for (size_t i = 0; i < n; ++i) y[i] = y0[i];
    y[k] += Complex(0.0, h);
    TunedLcEnvelopeRhs<Complex>(p, st, gains, y.data(), ydot.data());
    for (size_t i = 0; i < n; ++i) J(static_cast<long>(i), static_cast<long>(k)) = ydot[i].imag() / h;
  }
  return J;
}

std::vector<std::complex<double>> TunedLcEnvelopeEigenvalues(
    const TunedLcParameters& p, const std::optional<TunedLcGains>& gains) {
  const Eigen::MatrixXd J = TunedLcEnvelopeJacobian(p, gains);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(J, false);
  std::vector<std::complex<double>> ev(solver.eigenvalues().begin(), solver.eigenvalues().end());
  std::sort(ev.begin(), ev.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() < y.imag();
  });
  return ev;
}

}  // namespace maglev
