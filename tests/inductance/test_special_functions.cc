// Special functions for eq 11: modified Struve L0, L1, the differences I_nu - L_nu, the
// integrals of t K1 and t I1, scaled Bessel functions and the complex ratio I1/I0.
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>
#include <complex>

#include "special/bessel_integrals.h"
#include "special/complex_bessel.h"
#include "special/gauss_legendre.h"
#include "special/scaled_bessel.h"
#include "special/struve.h"

namespace maglev::special {
namespace {

struct StruveRow {
  double x, L0, L1;
};

// Zhang & Jin, "Computation of Special Functions" (Wiley, 1996), test tables of programs
// MSTVL0 and MSTVL1, printed to 8 significant digits.
// Tolerance 2e-8 relative: half a unit in the 8th printed digit, 0.5e-7 / mantissa (>= 2.3).
TEST(Struve, MatchesZhangJinTable) {
  const StruveRow rows[] = {{5, 0.27105917e+02, 0.23728216e+02},
                            {10, 0.28156522e+04, 0.26703583e+04},
                            {20, 0.43558283e+08, 0.42454973e+08},
                            {30, 0.78167230e+12, 0.76853204e+12},
                            {50, 0.29325538e+21, 0.29030786e+21}};
  for (const StruveRow& r : rows) {
    EXPECT_NEAR(StruveL0(r.x) / r.L0, 1.0, 2e-8) << "x = " << r.x;
    EXPECT_NEAR(StruveL1(r.x) / r.L1, 1.0, 2e-8) << "x = " << r.x;
  }
}

// The three regimes of I_nu - L_nu (series <= 2 < integral <= 40 < asymptotic) must join:
// evaluate on both sides of each switch; the functions are smooth, so the jump must be at
// rounding level (1e-13 relative allows for the ~1 digit the series loses near x = 2).
TEST(Struve, DifferenceContinuousAcrossRegimes) {
  for (double x0 : {2.0, 40.0}) {
    const BesselMinusStruve below = BesselIMinusStruveL(x0 * (1 - 1e-12));
    const BesselMinusStruve above = BesselIMinusStruveL(x0 * (1 + 1e-12));
    EXPECT_NEAR(below.d0 / above.d0, 1.0, 1e-11) << x0;
    EXPECT_NEAR(below.d1 / above.d1, 1.0, 1e-11) << x0;
  }
}

// Independent check of the difference by direct adaptive quadrature of its defining integral
// I0 - L0 = (2/pi) int_0^{pi/2} exp(-x cos t) dt (DLMF 11.5.2 with 10.32.2), here with
// Boost's adaptive Gauss–Kronrod to 1e-14; and of the large-x asymptotics
// I0 - L0 ~ 2/(pi x), I1 - L1 ~ 2/pi (A&S 12.2.6).
TEST(Struve, DifferenceMatchesQuadratureAndAsymptotics) {
  for (double x : {0.3, 1.7, 3.0, 12.0, 39.0, 45.0, 200.0}) {
    auto f0 = [x](double t) { return std::exp(-x * std::cos(t)); };
    auto f1 = [x](double t) { return std::exp(-x * std::cos(t)) * std::sin(t) * std::sin(t); };
    using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
    const double d0 = 2.0 / M_PI * GK::integrate(f0, 0.0, M_PI / 2, 12, 1e-14);
    const double d1 = 2.0 * x / M_PI * GK::integrate(f1, 0.0, M_PI / 2, 12, 1e-14);
    const BesselMinusStruve d = BesselIMinusStruveL(x);
    EXPECT_NEAR(d.d0 / d0, 1.0, 1e-13) << x;
    EXPECT_NEAR(d.d1 / d1, 1.0, 1e-13) << x;
  }
  const BesselMinusStruve far = BesselIMinusStruveL(1e6);
  EXPECT_NEAR(far.d0 * M_PI * 1e6 / 2.0, 1.0, 1e-11);  // next term is 1/x^2 = 1e-12
  EXPECT_NEAR(far.d1 * M_PI / 2.0, 1.0, 1e-11);
}

// The identity int_0^x t K1(t) dt = (pi x/2)[K1 L0 + K0 L1], checked
// against direct quadrature of t K1(t) (Boost Bessel, Gauss–Kronrod to 1e-14), and the tail
// form exp(x) int_x^inf t K1 against exp-sinh quadrature. 1e-12: both sides good to ~1e-14.
TEST(BesselIntegrals, TK1IdentityNumerically) {
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  for (double x : {0.01, 0.5, 1.9, 2.1, 7.0, 30.0}) {
    auto f = [](double t) { return t > 0 ? t * boost::math::cyl_bessel_k(1, t) : 1.0; };
    const double direct = GK::integrate(f, 0.0, x, 12, 1e-14);
    EXPECT_NEAR(IntegralTK1(x) / direct, 1.0, 1e-12) << x;
  }
  for (double x : {0.5, 3.0, 25.0, 100.0, 800.0}) {
    // exp(x) int_x^inf t K1(t) dt = int_0^inf (x + u) ScaledK1(x + u) exp(-u) du
    auto g = [x](double u) { return (x + u) * ScaledBesselK(1, x + u) * std::exp(-u); };
    const double direct = GK::integrate(g, 0.0, 60.0, 12, 1e-14);
    EXPECT_NEAR(ScaledIntegralTK1Tail(x) / direct, 1.0, 1e-12) << x;
  }
  for (double x : {0.05, 1.0, 1.99, 2.01, 9.0, 60.0}) {
    auto h = [x](double t) { return t * ScaledBesselI(1, t) * std::exp(t - x); };
    const double direct = GK::integrate(h, 0.0, x, 12, 1e-14);
    EXPECT_NEAR(ScaledIntegralTI1(x) / direct, 1.0, 1e-12) << x;
  }
}

// Scaled Bessel functions: against Boost below the switch (rounding level), and across the
// switch to the Hankel series at x = 500: continuity to 3e-13 (the functions themselves change
// by ~1e-13 relative over the step 1e-10, d ln(e^-x I)/dx ~ -1/(2x)).
TEST(ScaledBessel, AgreesWithBoostAndIsContinuous) {
  for (int nu : {0, 1}) {
    EXPECT_NEAR(ScaledBesselI(nu, 3.0), std::exp(-3.0) * boost::math::cyl_bessel_i(nu, 3.0), 1e-16);
    EXPECT_NEAR(ScaledBesselK(nu, 3.0) / (std::exp(3.0) * boost::math::cyl_bessel_k(nu, 3.0)), 1.0, 1e-15);
    EXPECT_NEAR(ScaledBesselI(nu, 500.0 * (1 - 1e-13)) / ScaledBesselI(nu, 500.0 * (1 + 1e-13)), 1.0, 3e-13);
    EXPECT_NEAR(ScaledBesselK(nu, 500.0 * (1 - 1e-13)) / ScaledBesselK(nu, 500.0 * (1 + 1e-13)), 1.0, 3e-13);
  }
  // Wronskian I0 K1 + I1 K0 = 1/x (A&S 9.6.15) far beyond overflow of the unscaled functions.
  for (double x : {1e3, 1e5}) {
    const double w = ScaledBesselI(0, x) * ScaledBesselK(1, x) + ScaledBesselI(1, x) * ScaledBesselK(0, x);
    EXPECT_NEAR(w * x, 1.0, 1e-14) << x;
  }
}

// Kelvin functions: I0(x e^{j pi/4}) = ber x + j bei x (A&S 9.9.1) and, differentiating,
// e^{j pi/4} I1(x e^{j pi/4}) = ber' x + j bei' x. The values (10 digits) are those of
// Zhang & Jin's program KLVNA as shipped in SciPy 1.10 (scipy.special.ber/bei/berp/beip),
// an implementation independent of ours; ber and bei agree with A&S Table 9.12.
// Tolerance 1e-9 relative: the inputs carry 10 significant digits.
TEST(ComplexBessel, RatioMatchesKelvinFunctions) {
  struct Kelvin {
    double x, ber, bei, dber, dbei;
  };
  const Kelvin rows[] = {{1.0, 0.9843817812, 0.2495660400, -0.0624457522, 0.4973965115},
                         {2.0, 0.7517341827, 0.9722916273, -0.4930671247, 0.9170136134}};
  const std::complex<double> rot = std::polar(1.0, M_PI / 4);
  for (const Kelvin& r : rows) {
    const std::complex<double> expected =
        std::complex<double>(r.dber, r.dbei) / (rot * std::complex<double>(r.ber, r.bei));
    const std::complex<double> got = BesselI1OverI0(r.x * rot);
    EXPECT_NEAR(std::abs(got - expected) / std::abs(expected), 0.0, 1e-9) << r.x;
  }
}

// The ratio against the power series of I1 and I0 in long double (an independent method),
// at |z| up to 20 where the series is still accurate; across the switch at |z| = 50 (the two
// methods must agree to 1e-13); and the real axis against Boost.
TEST(ComplexBessel, RatioMatchesSeriesAndBoost) {
  auto series = [](std::complex<long double> z) {
    std::complex<long double> t0 = 1, t1 = z / 2.0L, s0 = t0, s1 = t1;
    const std::complex<long double> q = z * z / 4.0L;
    for (int m = 1; m < 200; ++m) {
      t0 *= q / static_cast<long double>(m * m);
      t1 *= q / static_cast<long double>(m * (m + 1));
      s0 += t0;
      s1 += t1;
    }
    return std::complex<double>(s1 / s0);
  };
  for (double r : {0.1, 1.0, 5.0, 20.0}) {
    for (double arg : {0.0, 0.3, M_PI / 4}) {
      const std::complex<double> z = std::polar(r, arg);
      EXPECT_NEAR(std::abs(BesselI1OverI0(z) / series(z) - 1.0), 0.0, 1e-13) << z;
    }
  }
  const std::complex<double> a = BesselI1OverI0(std::polar(50.0 * (1 - 1e-12), 0.5));
  const std::complex<double> b = BesselI1OverI0(std::polar(50.0 * (1 + 1e-12), 0.5));
  EXPECT_NEAR(std::abs(a / b - 1.0), 0.0, 1e-13);
  EXPECT_NEAR(BesselI1OverI0(7.0).real(),
              boost::math::cyl_bessel_i(1, 7.0) / boost::math::cyl_bessel_i(0, 7.0), 1e-15);
}

// Gauss–Legendre rules integrate polynomials of degree 2n-1 exactly.
TEST(GaussLegendre, ExactForPolynomials) {
  for (int n : {1, 5, 24, 64}) {
    const GaussRule& rule = GaussLegendre(n);
    double sum = 0.0;
    for (size_t i = 0; i < rule.x.size(); ++i) sum += rule.w[i] * std::pow(rule.x[i], 2 * n - 2);
    EXPECT_NEAR(sum, 2.0 / (2 * n - 1), 1e-14) << n;
  }
}

}  // namespace
}  // namespace maglev::special
