#include "special/bessel_integrals.h"

#include <cmath>

#include "special/precondition.h"
#include "special/scaled_bessel.h"
#include "special/struve.h"

namespace maglev::special {
namespace {
constexpr double kSmall = 2.0;  // below: closed form with L_nu; above: the I_nu - L_nu forms
}

double ScaledIntegralTK1Tail(double x) {
  Require(x > 0.0, "ScaledIntegralTK1Tail: needs x > 0.0");
  if (x <= kSmall) return std::exp(x) * (0.5 * M_PI - IntegralTK1(x));
  const BesselMinusStruve d = BesselIMinusStruveL(x);
  return 0.5 * M_PI * x * (ScaledBesselK(1, x) * d.d0 + ScaledBesselK(0, x) * d.d1);
}

double IntegralTK1(double x) {
  Require(x >= 0.0, "IntegralTK1: needs x >= 0.0");
  if (x == 0.0) return 0.0;
  if (x > kSmall) return 0.5 * M_PI - std::exp(-x) * ScaledIntegralTK1Tail(x);
  return 0.5 * M_PI * x * std::exp(-x) *
         (ScaledBesselK(1, x) * StruveL0(x) + ScaledBesselK(0, x) * StruveL1(x));
}

double ScaledIntegralTI1(double x) {
  Require(x >= 0.0, "ScaledIntegralTI1: needs x >= 0.0");
  if (x <= kSmall) {
    // t I1(t) = sum_m 2 (t/2)^(2m+2) / (m! (m+1)!)  =>  int_0^x = sum_m 4 (x/2)^(2m+3) / ((2m+3) m! (m+1)!)
    const double h = 0.5 * x, h2 = h * h;
    double coef = 4.0 * h * h2;  // 4 (x/2)^(2m+3) / (m! (m+1)!) at m = 0
    double sum = coef / 3.0;
    for (int m = 1; m < 60; ++m) {
      coef *= h2 / (m * (m + 1.0));
      const double term = coef / (2.0 * m + 3.0);
      sum += term;
      if (term < 1e-18 * sum) break;
    }
    return std::exp(-x) * sum;
  }
  const BesselMinusStruve d = BesselIMinusStruveL(x);
  return 0.5 * M_PI * x * (ScaledBesselI(0, x) * d.d1 - ScaledBesselI(1, x) * d.d0);
}

}  // namespace maglev::special
