#include "special/scaled_bessel.h"

#include <boost/math/special_functions/bessel.hpp>
#include <cmath>

#include "special/precondition.h"

namespace maglev::special {
namespace {

// Evaluate in double: Boost's default promotes to long double, ~5x slower for no gain here.
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;

// Below this argument Boost's unscaled functions times exp(+-x) are exact to rounding
// (exp(500) ~ 1e217 is representable); above, the Hankel expansion (A&S 9.7.1, 9.7.2)
// converges to machine precision within ~12 terms.
constexpr double kAsymptoticFrom = 500.0;

// sum_k s^k a_k(nu) / x^k with a_k = prod_{j=1..k} (4 nu^2 - (2j-1)^2) / (k! 8^k); s = -1 for I, +1 for K.
double HankelSeries(int nu, double x, double sign) {
  const double mu = 4.0 * nu * nu;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 40; ++k) {
    term *= sign * (mu - (2.0 * k - 1.0) * (2.0 * k - 1.0)) / (8.0 * k * x);
    sum += term;
    if (std::abs(term) < 1e-17 * std::abs(sum)) break;
  }
  return sum;
}

}  // namespace

double ScaledBesselI(int nu, double x) {
  Require((nu == 0 || nu == 1) && x >= 0.0, "ScaledBesselI: needs nu in {0, 1} and x >= 0");
  if (x < kAsymptoticFrom) return std::exp(-x) * boost::math::cyl_bessel_i(nu, x, DoublePolicy());
  return HankelSeries(nu, x, -1.0) / std::sqrt(2.0 * M_PI * x);
}

double ScaledBesselK(int nu, double x) {
  Require((nu == 0 || nu == 1) && x > 0.0, "ScaledBesselK: needs nu in {0, 1} and x > 0");
  if (x < kAsymptoticFrom) return std::exp(x) * boost::math::cyl_bessel_k(nu, x, DoublePolicy());
  return HankelSeries(nu, x, 1.0) * std::sqrt(M_PI / (2.0 * x));
}

}  // namespace maglev::special
