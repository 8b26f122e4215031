// M(z) and dM/dz from geometry (eqs 8, 9, 11): limits, asymptotics, symmetry, convergence and
// an independent brute-force quadrature.
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>

#include "inductance/filament.h"
#include "inductance/geometry_curve.h"
#include "inductance/spectrum.h"
#include "special/gauss_legendre.h"

namespace maglev {
namespace {

constexpr double kMu0 = 4e-7 * M_PI;

CoilRingGeometry Make(Winding coil, Winding ring) {
  CoilRingGeometry g;
  g.coil = coil;
  g.ring = ring;
  return g;
}

double MAt(const CoilRingGeometry& g, double z, double tol = 1e-10) {
  GeometryCurveOptions o;
  o.rel_tol = tol;
  return ComputeGeometryCurve(g, {z}, o).M[0];
}

// Brute-force 4-D Gauss–Legendre of the filament kernel over both cross-sections (eq 9
// verbatim), composite with `pieces` panels of n points per dimension. Independent of the
// spectral method: it shares only the filament kernel (itself checked against Maxwell's K/E
// form and NASA's values in test_filament.cc).
double BruteForce(const CoilRingGeometry& g, double z, int n, int pieces) {
  const special::GaussRule& rule = special::GaussLegendre(n);
  auto nodes = [&](double lo, double hi) {
    std::vector<std::pair<double, double>> out;
    const double w = (hi - lo) / pieces;
    for (int p = 0; p < pieces; ++p) {
      for (size_t i = 0; i < rule.x.size(); ++i) {
        out.push_back({lo + w * (p + 0.5 * (rule.x[i] + 1)), 0.5 * w * rule.w[i]});
      }
    }
    return out;
  };
  const auto ra = nodes(g.coil.r, g.coil.r_outer()), rb = nodes(g.ring.r, g.ring.r_outer());
  const auto za = nodes(-g.coil.w, 0.0), zb = nodes(z, z + g.ring.w);
  double sum = 0.0;
  for (auto [r1, w1] : ra)
    for (auto [r2, w2] : rb)
      for (auto [z1, w3] : za)
        for (auto [z2, w4] : zb) sum += w1 * w2 * w3 * w4 * FilamentMutualInductance(r1, r2, z2 - z1);
  return sum * g.coil.N * g.ring.N / (g.coil.h * g.coil.w * g.ring.h * g.ring.w);
}

// Thin-filament limit: windings of cross-section 1e-5 m x 1e-5 m reduce to filaments at
// their centres up to the second-moment correction ~ (h^2/24) |grad^2 M| / M ~ 1e-9 here.
// Expectation: NASA Ames design study, Appendix A (radii 0.2, 0.25 m; 2.4877e-7 H at 0.1 m,
// printed with ~1e-4 error: tolerance 1.5e-4) and Maxwell's closed form (tolerance 1e-8, from the
// finite-size correction).
TEST(GeometryCurve, ThinFilamentLimit) {
  const double t = 1e-5;
  const CoilRingGeometry g = Make({0.2 - t / 2, t, t, 1.0}, {0.25 - t / 2, t, t, 1.0});
  for (double d : {0.1, 0.2}) {
    const double m = MAt(g, d - t);  // centre-to-centre distance d
    EXPECT_NEAR(m / FilamentMutualInductance(0.2, 0.25, d), 1.0, 1e-8) << d;
  }
  EXPECT_NEAR(MAt(g, 0.1 - t) / 2.4877e-7, 1.0, 1.5e-4);
}

// Thick coils: the spectral method against brute-force 4-D Gauss–Legendre, for (a) radially
// overlapping windings 5 mm apart axially, (b) a ring nested inside the coil bore (axial
// overlap, radially separated), (c) radially overlapping, ring below the coil.
// Brute force with 20 points x 3 panels per dimension converges to ~1e-10 for these
// separations (checked by doubling the panels); tolerance 1e-8 is the accuracy target.
TEST(GeometryCurve, ThickCoilsMatchBruteForce) {
  const CoilRingGeometry over = Make({0.03, 0.01, 0.02, 100.0}, {0.035, 0.01, 0.01, 1.0});
  const CoilRingGeometry nested = Make({0.03, 0.01, 0.02, 100.0}, {0.01, 0.005, 0.01, 3.0});
  struct Case {
    const CoilRingGeometry* g;
    double z;
  } cases[] = {{&over, 0.005}, {&nested, -0.015}, {&over, -0.045}};
  for (const Case& c : cases) {
    const double brute = BruteForce(*c.g, c.z, 20, 3);
    EXPECT_NEAR(MAt(*c.g, c.z) / brute, 1.0, 1e-8) << "z = " << c.z;
  }
}

// Large separation: the multipole expansion of the box-averaged filament formula,
//   M = (mu0 pi N_a N_b / 2) [ <a^2><b^2> (1 + 6<u^2>/d^2)/d^3
//                              - (3/2)(<a^4><b^2> + <a^2><b^4>)/d^5 ] (1 + O(d^-4)),
// from J1(x) = x/2 - x^3/16 in M = mu0 pi a b int J1 J1 e^{-kd} dk, with <.> averages over
// the radial extents, u the axial offset within the boxes (<u^2> = (w_a^2 + w_b^2)/12).
// The neglected terms are ~10 (r/d)^4: at d = 3 m below 1e-6 (tolerance 2e-6), and the
// deviation must fall like d^-4 (ratio 16 between d = 1.5 and 3: accept 12..20). The pure
// dipole term alone is off by ~4e-4 at d = 3 (checked, so the test has teeth).
TEST(GeometryCurve, LargeSeparationDipole) {
  const CoilRingGeometry g = Make({0.03, 0.01, 0.02, 100.0}, {0.035, 0.01, 0.01, 1.0});
  auto moment = [](const Winding& w, int p) {
    return (std::pow(w.r_outer(), p + 1) - std::pow(w.r, p + 1)) / ((p + 1) * w.h);
  };
  const double a2 = moment(g.coil, 2), a4 = moment(g.coil, 4), b2 = moment(g.ring, 2), b4 = moment(g.ring, 4);
  const double u2 = (g.coil.w * g.coil.w + g.ring.w * g.ring.w) / 12.0;
  auto deviation = [&](double d, double* dipole_only) {
    const double expected = 0.5 * kMu0 * M_PI * g.coil.N * g.ring.N *
                            (a2 * b2 * (1 + 6 * u2 / (d * d)) / (d * d * d) -
                             1.5 * (a4 * b2 + a2 * b4) / std::pow(d, 5));
    const double m = MAt(g, d - 0.5 * (g.coil.w + g.ring.w), 1e-11);
    *dipole_only = m / (0.5 * kMu0 * M_PI * g.coil.N * g.ring.N * a2 * b2 / (d * d * d)) - 1.0;
    return m / expected - 1.0;
  };
  double dipole3 = 0.0, dipole15 = 0.0;
  const double dev3 = deviation(3.0, &dipole3), dev15 = deviation(1.5, &dipole15);
  EXPECT_LT(std::abs(dev3), 2e-6);
  EXPECT_GT(dev15 / dev3, 12.0);
  EXPECT_LT(dev15 / dev3, 20.0);
  EXPECT_GT(std::abs(dipole3), 1e-4);
}

// Swapping the roles of coil and ring (reciprocity M_ab = M_ba plus the mirror z -> -z)
// leaves M(z) and dM/dz unchanged, with and without a core. Tolerance 1e-9: both runs are
// converged to 1e-10.
TEST(GeometryCurve, SwapCoilAndRing) {
  CoilRingGeometry g = Make({0.021, 0.03, 0.08, 1140.0}, {0.0215, 0.012, 0.015, 1.0});
  for (bool core : {false, true}) {
    if (core) g.core = Core{0.02, 300.0, 0.0, 0.0};
    CoilRingGeometry s = g;
    std::swap(s.coil, s.ring);
    GeometryCurveOptions o;
    o.rel_tol = 1e-10;
    const GeometryCurve a = ComputeGeometryCurve(g, {0.0, 0.004, 0.05}, o);
    const GeometryCurve b = ComputeGeometryCurve(s, {0.0, 0.004, 0.05}, o);
    for (size_t i = 0; i < a.z.size(); ++i) {
      EXPECT_NEAR(a.M[i] / b.M[i], 1.0, 1e-9) << a.z[i];
      EXPECT_NEAR(a.dM_dz[i] / b.dM_dz[i], 1.0, 1e-9) << a.z[i];
    }
  }
}

// Quadrature convergence and an honest error estimate: a loose run (1e-6) differs from a
// tight one (1e-12) by no more than the loose run's own estimate, which meets its target;
// the tight run meets 1e-10 at every z including contact (z = 0, radial overlap: the
// algebraic k-tail handled by the analytic model).
TEST(GeometryCurve, QuadratureConvergesAndEstimateIsHonest) {
  CoilRingGeometry g = Make({0.021, 0.03, 0.08, 1140.0}, {0.0215, 0.012, 0.015, 1.0});
  g.core = Core{0.02, 300.0, 0.0, 0.0};
  const std::vector<double> z = {0.0, 1e-4, 0.01, 0.1, 0.3};
  GeometryCurveOptions loose, tight;
  loose.rel_tol = 1e-6;
  tight.rel_tol = 1e-12;
  const GeometryCurve a = ComputeGeometryCurve(g, z, loose);
  const GeometryCurve b = ComputeGeometryCurve(g, z, tight);
  EXPECT_TRUE(a.converged) << a.BriefReport();
  EXPECT_LE(b.max_rel_error, 1e-10) << b.BriefReport();
  for (size_t i = 0; i < z.size(); ++i) {
    EXPECT_LE(std::abs(a.M[i] - b.M[i]), a.rel_error[i] * std::abs(b.M[i]) + 1e-12 * std::abs(b.M[i])) << z[i];
    const double floor = std::max(std::abs(b.dM_dz[i]), std::abs(b.M[i]) / 0.08);
    EXPECT_LE(std::abs(a.dM_dz[i] - b.dM_dz[i]), a.rel_error[i] * floor + 1e-12 * floor) << z[i];
  }
}

// dM/dz from the same integrals against a 4-point central difference of M
// (error (h^4/30) M^(5) ~ 1e-12 relative for h = 1e-4 m, plus 1e-12 * M / h ~ 1e-9 from the
// M accuracy): tolerance 1e-7.
TEST(GeometryCurve, SlopeMatchesFiniteDifferences) {
  CoilRingGeometry g = Make({0.021, 0.03, 0.08, 1140.0}, {0.0215, 0.012, 0.015, 1.0});
  g.core = Core{0.02, 300.0, 0.0, 0.0};
  const double h = 1e-4;
  for (double z : {0.002, 0.03, 0.2}) {
    GeometryCurveOptions o;
    o.rel_tol = 1e-13;
    const GeometryCurve c = ComputeGeometryCurve(g, {z - 2 * h, z - h, z, z + h, z + 2 * h}, o);
    const double fd = (c.M[0] - 8 * c.M[1] + 8 * c.M[3] - c.M[4]) / (12 * h);
    EXPECT_NEAR(c.dM_dz[2] / fd, 1.0, 1e-7) << z;
  }
}

// Core limits. mu_r = 1: the reflection coefficient is exactly zero (laminated form), so
// M_core = 0 and M equals the air value. mu_r -> infinity: rho(k) -> I0(kR)/K0(kR) pointwise
// (5e-6 at mu_r = 1e9: the approach is O(1/(mu_r (kR)^2 ln(1/kR))) ~ 1e-6 at kR = 0.02),
// increasing in mu_r; M_core
// grows without bound like sqrt(mu_r / ln mu_r) (flux carried along an infinite core; see
// the doc): the local growth exponent d ln M / d ln mu_r between mu_r = 1e6 and 1e8 lies in
// (0.4, 0.5), approaching 1/2 from below.
TEST(GeometryCurve, CoreLimits) {
  CoilRingGeometry g = Make({0.021, 0.03, 0.08, 1140.0}, {0.0215, 0.012, 0.015, 1.0});
  const double air = MAt(g, 0.01);
  g.core = Core{0.02, 1.0, 0.0, 0.0};
  const GeometryCurve unit = ComputeGeometryCurve(g, {0.01});
  EXPECT_EQ(unit.M_core[0], 0.0);
  EXPECT_NEAR(unit.M[0] / air, 1.0, 2e-9);  // both converged to 1e-9

  for (double k : {1.0, 30.0, 400.0}) {
    g.core->mu_r = 1e9;
    const double x = k * 0.02;
    const double limit = boost::math::cyl_bessel_i(0, x) / boost::math::cyl_bessel_k(0, x);
    EXPECT_NEAR(CoilRingSpectrum(g).Reflection(k).real() / limit, 1.0, 5e-6) << k;
    g.core->mu_r = 1e3;
    const double r3 = CoilRingSpectrum(g).Reflection(k).real();
    g.core->mu_r = 1e4;
    EXPECT_GT(CoilRingSpectrum(g).Reflection(k).real(), r3);
    EXPECT_LT(r3, limit);
  }
  auto core_at = [&](double mu) {
    g.core->mu_r = mu;
    return ComputeGeometryCurve(g, {0.01}).M_core[0];
  };
  const double m6 = core_at(1e6), m8 = core_at(1e8);
  const double exponent = std::log(m8 / m6) / std::log(100.0);
  EXPECT_GT(exponent, 0.4);
  EXPECT_LT(exponent, 0.5);
  EXPECT_GT(core_at(1e3), core_at(1e2));
}

// Conducting core: sigma -> 0 recovers the laminated result (continuity, 1e-8 at
// sigma = 1e-6 S/m, where the eddy term omega mu sigma R^2 ~ 1e-13); at sigma = 1e6 S/m,
// 50 Hz (skin depth ~0.4 mm with mu_r = 1000, much less than R) eddy currents screen the
// core: Re M_core drops below the laminated value, and the loss part is nonzero.
TEST(GeometryCurve, ConductingCore) {
  CoilRingGeometry g = Make({0.021, 0.03, 0.08, 1140.0}, {0.0215, 0.012, 0.015, 1.0});
  g.core = Core{0.02, 1000.0, 0.0, 0.0};
  const GeometryCurve laminated = ComputeGeometryCurve(g, {0.02});
  g.core->sigma = 1e-6;
  g.core->f = 50.0;
  const GeometryCurve tiny = ComputeGeometryCurve(g, {0.02});
  EXPECT_NEAR(tiny.M_core[0] / laminated.M_core[0], 1.0, 1e-8);
  EXPECT_LT(std::abs(tiny.M_core_imag[0]), 1e-8 * laminated.M_core[0]);
  g.core->sigma = 1e6;
  const GeometryCurve eddy = ComputeGeometryCurve(g, {0.02});
  EXPECT_LT(eddy.M_core[0], 0.5 * laminated.M_core[0]);
  EXPECT_GT(std::abs(eddy.M_core_imag[0]), 1e-3 * laminated.M_core[0]);
  EXPECT_TRUE(eddy.converged) << eddy.BriefReport();
}

// The large-k coefficients of W for windings sharing a radial interval, W ~ A2/k^2 + A3/k^3,
// against the spectrum itself at k = 1e5, 1e6 /m (k^2 W -> A2 and k^3 (W - A2/k^2) -> A3 with
// O(1/k) corrections: tolerances 1e-3 and 2e-2 at k h ~ 1e3). The inner edges are aligned
// (a = b), which makes A3 nonzero (with the ring's radial extent strictly inside the coil's,
// the corner terms cancel and A3 = 0).
TEST(Spectrum, LargeKCoefficients) {
  const CoilRingSpectrum s(Make({0.021, 0.03, 0.08, 1.0}, {0.021, 0.012, 0.015, 1.0}));
  ASSERT_NE(s.A3(), 0.0);
  for (double k : {1e5, 1e6}) {
    const double w = s.Air(k);
    EXPECT_NEAR(k * k * w / s.A2(), 1.0, 1e-3) << k;
    EXPECT_NEAR(k * k * k * (w - s.A2() / (k * k)) / s.A3(), 1.0, 2e-2) << k;
  }
}

// The spectrum W(k) against a direct 2-D quadrature of its definition
// int int r r' I1(k r<) K1(k r>) dr dr' over both radial extents (composite Gauss–Legendre,
// 40 points per smooth segment: split at the other winding's edges and at r = r', where the
// kernel has a kink), for partially overlapping windings at several k. Tolerance 1e-11.
TEST(Spectrum, AirMatchesDirectQuadrature) {
  const CoilRingGeometry g = Make({0.02, 0.03, 0.08, 1.0}, {0.03, 0.03, 0.015, 1.0});
  const CoilRingSpectrum s(g);
  const special::GaussRule& rule = special::GaussLegendre(40);
  auto gl = [&](double lo, double hi, const auto& f) {
    double sum = 0.0;
    for (size_t i = 0; i < rule.x.size(); ++i) sum += rule.w[i] * f(0.5 * (lo + hi) + 0.5 * (hi - lo) * rule.x[i]);
    return 0.5 * (hi - lo) * sum;
  };
  for (double k : {0.1, 10.0, 150.0}) {
    auto kernel = [k](double r, double rp) {
      const double lo = std::min(r, rp), hi = std::max(r, rp);
      return r * rp * boost::math::cyl_bessel_i(1, k * lo) * boost::math::cyl_bessel_k(1, k * hi);
    };
    auto inner = [&](double r) {
      auto f = [&](double rp) { return kernel(r, rp); };
      const double lo = g.ring.r, hi = g.ring.r_outer();
      if (r <= lo || r >= hi) return gl(lo, hi, f);
      return gl(lo, r, f) + gl(r, hi, f);
    };
    const double direct = gl(g.coil.r, g.ring.r, inner) + gl(g.ring.r, g.coil.r_outer(), inner);
    EXPECT_NEAR(s.Air(k) / direct, 1.0, 1e-11) << k;
  }
}

// The analytic transform of the large-k model against numerical quadrature of
// int_0^inf cos(k s) model(k)/k^2 dk (Gauss–Kronrod on panels of width kappa up to
// 4000 kappa, then octaves; the integrand falls as k^-4), and of -k sin(k s) model/k^2 for
// the slope (k^-3, oscillating: truncation ~1e-9). Tolerances 1e-8 (the oscillating reference is
// truncated at 4000 kappa, ~3e-9) and 1e-6.
TEST(Spectrum, ModelTransformMatchesQuadrature) {
  const CoilRingSpectrum s(Make({0.021, 0.03, 0.08, 1.0}, {0.021, 0.012, 0.015, 1.0}));
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  for (double sd : {0.0, 0.01, 0.1}) {
    auto f = [&](double k) { return std::cos(k * sd) * s.AirModel(k) / (k * k); };
    auto g = [&](double k) { return -k * std::sin(k * sd) * s.AirModel(k) / (k * k); };
    double direct = 0, slope = 0;
    const double kap = s.kappa();
    for (double lo = 0; lo < 4000 * kap; lo += kap) {
      direct += GK::integrate(f, std::max(lo, 1e-9), lo + kap, 5, 1e-14);
      slope += GK::integrate(g, std::max(lo, 1e-9), lo + kap, 5, 1e-14);
    }
    if (sd == 0.0) {
      for (double lo = 4000 * kap; lo < 1e9 * kap; lo *= 2) direct += GK::integrate(f, lo, 2 * lo, 5, 1e-14);
    }
    EXPECT_NEAR(s.ModelTransform(sd) / direct, 1.0, 1e-8) << sd;
    if (sd > 0) {
      EXPECT_NEAR(s.ModelTransformSlope(sd) / slope, 1.0, 1e-6) << sd;
    }
  }
}

}  // namespace
}  // namespace maglev
