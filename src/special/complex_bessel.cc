#include "special/complex_bessel.h"

#include <cassert>
#include <cmath>

namespace maglev::special {
namespace {

using Complex = std::complex<double>;

Complex ContinuedFraction(Complex z) {
  // I1/I0 = 1 / f with f = b1 + 1/(b2 + 1/(b3 + ...)), b_n = 2n/z (modified Lentz).
  constexpr double kTiny = 1e-300;
  const Complex inv = 1.0 / z;
  Complex f = 2.0 * inv;  // b1
  Complex c = f, d = 0.0;
  for (int n = 2; n < 100000; ++n) {
    const Complex b = 2.0 * n * inv;
    d = b + d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + 1.0 / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const Complex delta = c * d;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 / f;
}

Complex HankelRatio(Complex z) {
  // I_nu(z) ~ e^z / sqrt(2 pi z) * sum_k (-1)^k a_k(nu) / z^k
  auto series = [z](int nu) {
    const double mu = 4.0 * nu * nu;
    Complex term = 1.0, sum = 1.0;
    for (int k = 1; k < 60; ++k) {
      term *= -(mu - (2.0 * k - 1.0) * (2.0 * k - 1.0)) / (8.0 * k) / z;
      sum += term;
      if (std::abs(term) < 1e-17 * std::abs(sum)) break;
    }
    return sum;
  };
  return series(1) / series(0);
}

}  // namespace

Complex BesselI1OverI0(Complex z) {
  assert(z.real() >= 0.0);
  if (std::abs(z) == 0.0) return 0.0;
  if (std::abs(z) <= 50.0) return ContinuedFraction(z);
  return HankelRatio(z);
}

}  // namespace maglev::special
