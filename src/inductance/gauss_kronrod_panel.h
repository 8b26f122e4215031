// One 31-point Gauss–Kronrod panel for a vector-valued integrand: the Kronrod estimate and
// |Kronrod - embedded 15-point Gauss| per component (a conservative error estimate).
#pragma once

#include <array>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

namespace maglev::detail {

template <size_t Dim>
struct PanelResult {
  std::array<double, Dim> value{};
  std::array<double, Dim> error{};
};

// f(k, out) writes Dim values at k.
template <size_t Dim, class F>
PanelResult<Dim> GaussKronrod31(const F& f, double lo, double hi) {
  using Kronrod = boost::math::quadrature::gauss_kronrod<double, 31>;
  using Gauss = boost::math::quadrature::gauss<double, 15>;
  static const auto& xk = Kronrod::abscissa();  // x >= 0, ascending; Gauss nodes at even index
  static const auto& wk = Kronrod::weights();
  static const auto& wg = Gauss::weights();
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  std::array<double, Dim> kron{}, gauss{}, v{};
  for (size_t i = 0; i < xk.size(); ++i) {
    for (int side = (i == 0 ? 1 : 0); side < 2; ++side) {
      const double x = side == 0 ? mid - half * xk[i] : mid + half * xk[i];
      f(x, v);
      for (size_t c = 0; c < Dim; ++c) {
        kron[c] += wk[i] * v[c];
        if (i % 2 == 0) gauss[c] += wg[i / 2] * v[c];
      }
    }
  }
  PanelResult<Dim> r;
  for (size_t c = 0; c < Dim; ++c) {
    r.value[c] = half * kron[c];
    r.error[c] = half * std::abs(kron[c] - gauss[c]);
  }
  return r;
}

}  // namespace maglev::detail
