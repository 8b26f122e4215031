#include "special/struve.h"

#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <vector>

#include "special/gauss_legendre.h"
#include "special/precondition.h"

namespace maglev::special {
namespace {

constexpr double kSeriesTo = 2.0;
constexpr double kAsymptoticFrom = 40.0;

// The even terms (x/2)^(2m+nu)/(m! (m+nu)!) of I_nu (A&S 9.6.10) and the odd terms
// (x/2)^(2m+1+nu)/(Gamma(m+3/2) Gamma(m+3/2+nu)) of L_nu (A&S 12.2.1), by recurrence.
// Returns I_nu - L_nu (an alternating series) or, with struve_only, L_nu.
double PowerSeries(int nu, double x, bool struve_only) {
  const double h = 0.5 * x, h2 = h * h;
  double even = (nu == 0) ? 1.0 : h;                                  // m = 0 term of I_nu
  double odd = (nu == 0) ? 4.0 * h / M_PI : 8.0 * h2 / (3.0 * M_PI);  // m = 0 term of L_nu
  double sum = struve_only ? odd : even - odd;
  for (int m = 0; m < 100; ++m) {
    even *= h2 / ((m + 1.0) * (m + 1.0 + nu));
    odd *= h2 / ((m + 1.5) * (m + 1.5 + nu));
    sum += struve_only ? odd : even - odd;
    if (even + odd < 1e-18 * std::abs(sum)) break;
  }
  return sum;
}

// The 64-point Gauss–Legendre rule mapped to [0, pi/2], with cos t and sin^2 t at its nodes.
struct AngleRule {
  std::vector<double> w, cos_t, sin2_t;
  AngleRule() {
    const GaussRule& rule = GaussLegendre(64);
    for (size_t i = 0; i < rule.x.size(); ++i) {
      const double t = 0.25 * M_PI * (rule.x[i] + 1.0);
      w.push_back(0.25 * M_PI * rule.w[i]);
      cos_t.push_back(std::cos(t));
      sin2_t.push_back(std::sin(t) * std::sin(t));
    }
  }
};

BesselMinusStruve DifferenceIntegral(double x) {
  static const AngleRule rule;
  double s0 = 0.0, s1 = 0.0;  // int_0^{pi/2} exp(-x cos t) {1, sin^2 t} dt
  for (size_t i = 0; i < rule.w.size(); ++i) {
    const double e = rule.w[i] * std::exp(-x * rule.cos_t[i]);
    s0 += e;
    s1 += e * rule.sin2_t[i];
  }
  return {(2.0 / M_PI) * s0, (2.0 * x / M_PI) * s1};
}

BesselMinusStruve DifferenceAsymptotic(double x) {
  // c_m = (2m)!/(4^m m!^2) (coefficients of (1-t^2)^(-1/2)); d_m = -c_m/(2m-1) for (1-t^2)^(1/2).
  // Term m of I0 - L0: c_m (2m)!/x^(2m+1); of I1 - L1: d_m (2m)!/x^(2m) (times 2/pi).
  double c = 1.0, fact = 1.0, xpow = 1.0;  // c_m, (2m)!, x^(2m)
  double s0 = 1.0 / x, s1 = 1.0;
  double last = 1.0;
  for (int m = 1; m < 60; ++m) {
    c *= (2.0 * m - 1.0) / (2.0 * m);
    fact *= (2.0 * m - 1.0) * (2.0 * m);
    xpow *= x * x;
    const double r = c * fact / xpow;  // c_m (2m)!/x^(2m)
    if (r > last) break;                // the asymptotic series started to diverge
    last = r;
    s0 += r / x;
    s1 -= r / (2.0 * m - 1.0);
    if (r < 1e-17) break;
  }
  return {(2.0 / M_PI) * s0, (2.0 / M_PI) * s1};
}

}  // namespace

BesselMinusStruve BesselIMinusStruveL(double x) {
  Require(x >= 0.0, "BesselIMinusStruveL: needs x >= 0.0");
  if (x == 0.0) return {1.0, 0.0};
  if (x <= kSeriesTo) return {PowerSeries(0, x, false), PowerSeries(1, x, false)};
  if (x <= kAsymptoticFrom) return DifferenceIntegral(x);
  return DifferenceAsymptotic(x);
}

double StruveL0(double x) {
  Require(x >= 0.0, "StruveL0: needs x >= 0.0");
  if (x <= kSeriesTo) return PowerSeries(0, x, true);
  return boost::math::cyl_bessel_i(0, x) - BesselIMinusStruveL(x).d0;
}

double StruveL1(double x) {
  Require(x >= 0.0, "StruveL1: needs x >= 0.0");
  if (x <= kSeriesTo) return PowerSeries(1, x, true);
  return boost::math::cyl_bessel_i(1, x) - BesselIMinusStruveL(x).d1;
}

}  // namespace maglev::special
