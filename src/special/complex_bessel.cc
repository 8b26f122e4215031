#include "special/complex_bessel.h"

#include <boost/math/tools/fraction.hpp>
#include <cmath>
#include <cstdint>

#include "special/precondition.h"

namespace maglev::special {
namespace {

using Complex = std::complex<double>;

// b_n = 2n/z, n = 1, 2, ... for boost::math::tools::continued_fraction_b.
struct RatioTerms {
  using result_type = Complex;
  Complex inv;
  int n = 0;
  Complex operator()() { return 2.0 * (++n) * inv; }
};

Complex ContinuedFraction(Complex z) {
  // I1/I0 = 1 / f with f = b1 + 1/(b2 + 1/(b3 + ...)), b_n = 2n/z (modified Lentz, Boost).
  RatioTerms terms{1.0 / z};
  std::uintmax_t max_terms = 100000;
  return 1.0 / boost::math::tools::continued_fraction_b(terms, 1e-16, max_terms);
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
  Require(z.real() >= 0.0, "BesselI1OverI0: needs Re z >= 0");
  if (std::abs(z) == 0.0) return 0.0;
  if (std::abs(z) <= 50.0) return ContinuedFraction(z);
  return HankelRatio(z);
}

}  // namespace maglev::special
