#include "inductance/spectrum.h"

#include <algorithm>
#include <boost/math/special_functions/bessel.hpp>
#include <cmath>

#include "special/bessel_integrals.h"
#include "special/complex_bessel.h"
#include "special/gauss_legendre.h"
#include "special/scaled_bessel.h"

namespace maglev {
namespace {

using special::ScaledBesselI;
using special::ScaledBesselK;
constexpr double kMu0 = 4e-7 * M_PI;  // H/m (the CODATA value differs by 5e-10 relative)
constexpr double kSmall = 2.0;        // argument below which the un-scaled forms are used

// Thin intervals (d - c < c/20) at moderate k (k (d - c) <= 20): the closed forms below are
// differences of nearby values (condition number ~ c/(d - c)), so integrate the smooth scaled
// integrands directly with a 20-point Gauss–Legendre rule instead (exact to rounding there).
bool Thin(double c, double d, double k) { return d - c < 0.05 * c && k * (d - c) <= 20.0; }

template <class F>
double Gauss20(double c, double d, const F& f) {
  static const special::GaussRule& rule = special::GaussLegendre(20);
  const double mid = 0.5 * (c + d), half = 0.5 * (d - c);
  double sum = 0.0;
  for (size_t i = 0; i < rule.x.size(); ++i) sum += rule.w[i] * f(mid + half * rule.x[i]);
  return half * sum;
}

// exp(k c) * int_c^d r K1(k r) dr  (m^2).
double ScaledP(double c, double d, double k) {
  if (Thin(c, d, k)) {
    return Gauss20(c, d, [&](double r) { return r * ScaledBesselK(1, k * r) * std::exp(-k * (r - c)); });
  }
  const double x1 = k * c, x2 = k * d;
  if (x1 > kSmall) {
    return (special::ScaledIntegralTK1Tail(x1) -
            special::ScaledIntegralTK1Tail(x2) * std::exp(-(x2 - x1))) / (k * k);
  }
  return std::exp(x1) * (special::IntegralTK1(x2) - special::IntegralTK1(x1)) / (k * k);
}

// exp(-k d) * int_c^d r I1(k r) dr  (m^2).
double ScaledQ(double c, double d, double k) {
  if (Thin(c, d, k)) {
    return Gauss20(c, d, [&](double r) { return r * ScaledBesselI(1, k * r) * std::exp(-k * (d - r)); });
  }
  const double x1 = k * c, x2 = k * d;
  return (special::ScaledIntegralTI1(x2) - special::ScaledIntegralTI1(x1) * std::exp(-(x2 - x1))) /
         (k * k);
}

// T = int_c^d r K1(kr) int_c^r r' I1(kr') dr' dr, half the shared-interval part of W (m^4):
//   T = (1/k^2) [ int_c^d r K1(kr) q(kr) dr - q(kc) int_c^d r K1(kr) dr ],  q(x) = int_0^x t I1,
// where K1(kr) q(kr) = ScaledK1 * ScaledQ1 is smooth and O(1): a 24-point rule is exact to
// rounding (checked against 2-D adaptive quadrature in the tests). Thin intervals: the
// double integral directly (smooth for k (d - c) <= 20).
double SharedHalf(double c, double d, double k) {
  if (Thin(c, d, k)) {
    return Gauss20(c, d, [&](double r) {
      return r * ScaledBesselK(1, k * r) * Gauss20(c, r, [&](double rp) {
               return rp * ScaledBesselI(1, k * rp) * std::exp(-k * (r - rp));
             });
    });
  }
  static const special::GaussRule& rule = special::GaussLegendre(24);
  const double mid = 0.5 * (c + d), half = 0.5 * (d - c);
  double sum = 0.0;
  for (size_t i = 0; i < rule.x.size(); ++i) {
    const double r = mid + half * rule.x[i];
    const double x = k * r;
    sum += rule.w[i] * r * ScaledBesselK(1, x) * special::ScaledIntegralTI1(x);
  }
  sum *= half;
  return (sum - special::ScaledIntegralTI1(k * c) * ScaledP(c, d, k)) / (k * k);
}

}  // namespace

CoilRingSpectrum::CoilRingSpectrum(const CoilRingGeometry& geometry) : geometry_(geometry) {
  const Winding& A = geometry_.coil;
  const Winding& B = geometry_.ring;
  std::vector<double> cuts = {A.r, A.r_outer(), B.r, B.r_outer()};
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  auto pieces_of = [&](const Winding& w) {
    std::vector<Interval> out;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (cuts[i] >= w.r && cuts[i + 1] <= w.r_outer()) out.push_back({cuts[i], cuts[i + 1]});
    }
    return out;
  };
  for (const Interval& p : pieces_of(A)) {
    for (const Interval& q : pieces_of(B)) {
      if (p.c == q.c) {
        pairs_.push_back({true, p, p});
        A2_ += 0.5 * (p.d * p.d - p.c * p.c);  // W_shared ~ (d^2 - c^2)/(2k^2) - (c + d)/(2k^3)
        A3_ -= 0.5 * (p.c + p.d);
      } else {
        const Interval inner = p.c < q.c ? p : q, outer = p.c < q.c ? q : p;
        pairs_.push_back({false, inner, outer});
        if (inner.d == outer.c) A3_ += 0.5 * inner.d;  // touching intervals: W ~ c/(2k^3)
      }
    }
  }
  kappa_ = 2.0 / (A.h + B.h);

  min_length_ = std::min({A.h, A.w, B.h, B.w});
  const double gap = std::max(A.r, B.r) - std::min(A.r_outer(), B.r_outer());
  if (gap > 0.0) min_length_ = std::min(min_length_, gap);
  if (geometry_.core) {
    min_length_ = std::min({min_length_, A.r - geometry_.core->R, B.r - geometry_.core->R});
  }
  max_length_ = std::max({A.r_outer(), B.r_outer(), A.w, B.w});
}

double CoilRingSpectrum::Air(double k) const {
  double sum = 0.0;
  for (const Pair& p : pairs_) {
    if (p.shared) {
      sum += 2.0 * SharedHalf(p.inner.c, p.inner.d, k);
    } else {
      sum += ScaledQ(p.inner.c, p.inner.d, k) * ScaledP(p.outer.c, p.outer.d, k) *
             std::exp(-k * (p.outer.c - p.inner.d));
    }
  }
  return sum;
}

std::complex<double> CoilRingSpectrum::Reflection(double k) const {
  if (!geometry_.core) return 0.0;
  return Core(k) / (ScaledP(geometry_.coil.r, geometry_.coil.r_outer(), k) *
                    ScaledP(geometry_.ring.r, geometry_.ring.r_outer(), k) *
                    std::exp(-k * (geometry_.coil.r + geometry_.ring.r)));
}

std::complex<double> CoilRingSpectrum::Core(double k) const {
  if (!geometry_.core) return 0.0;
  const maglev::Core& core = *geometry_.core;
  const double x = k * core.R;
  const double i0 = ScaledBesselI(0, x), i1 = ScaledBesselI(1, x);
  const double k0 = ScaledBesselK(0, x), k1 = ScaledBesselK(1, x);
  const double m1 = core.mu_r - 1.0;
  // Scaled reflection coefficient rho * exp(-2kR) (eq 11 rederived, see the doc).
  std::complex<double> rho_scaled;
  if (!core.lossy()) {
    // Laminated core (beta = k): rho = (mu_r - 1) I0 I1 / (1/x + (mu_r - 1) I1 K0), by the
    // Wronskian I0 K1 + I1 K0 = 1/x. Exactly 0 for mu_r = 1, positive and pole-free for mu_r > 1.
    rho_scaled = m1 * i0 * i1 / (1.0 / x + m1 * i1 * k0);
  } else {
    const double omega = 2.0 * M_PI * core.f;
    const std::complex<double> beta =
        std::sqrt(std::complex<double>(k * k, omega * kMu0 * core.mu_r * core.sigma));
    const std::complex<double> q = special::BesselI1OverI0(beta * core.R);
    rho_scaled = (core.mu_r * k * q * i0 - beta * i1) / (core.mu_r * k * q * k0 + beta * k1);
  }
  const Winding& A = geometry_.coil;
  const Winding& B = geometry_.ring;
  return rho_scaled * ScaledP(A.r, A.r_outer(), k) * ScaledP(B.r, B.r_outer(), k) *
         std::exp(-k * ((A.r - core.R) + (B.r - core.R)));
}

double CoilRingSpectrum::AirModel(double k) const {
  if (A2_ == 0.0 && A3_ == 0.0) return 0.0;
  const double q = k * k + kappa_ * kappa_;
  return k * k * (A2_ / (q * q) + A3_ / (q * q * std::sqrt(q)));
}

// int_0^inf cos(ks)/(k^2+kappa^2)^(nu+1/2) dk = sqrt(pi)/Gamma(nu+1/2) (s/(2 kappa))^nu K_nu(kappa s):
//   nu = 3/2: (pi/(4 kappa^3)) (1 + kappa s) exp(-kappa s);   nu = 2: s^2 K2(kappa s)/(3 kappa^2).
double CoilRingSpectrum::ModelTransform(double s) const {
  if (A2_ == 0.0 && A3_ == 0.0) return 0.0;
  const double k = kappa_, x = k * std::abs(s);
  const double f2 = M_PI / (4.0 * k * k * k) * (1.0 + x) * std::exp(-x);
  double f3 = 2.0 / (3.0 * k * k * k * k);  // limit s -> 0
  if (x > 0.0) f3 = x > 700.0 ? 0.0 : x * x * boost::math::cyl_bessel_k(2, x) / (3.0 * k * k * k * k);
  return A2_ * f2 + A3_ * f3;
}

double CoilRingSpectrum::ModelTransformSlope(double s) const {
  if (A2_ == 0.0 && A3_ == 0.0) return 0.0;
  const double k = kappa_, x = k * std::abs(s);
  const double f2 = -M_PI / (4.0 * k) * s * std::exp(-x);
  // d/dx [x^2 K2(x)] = -x^2 K1(x)
  const double f3 = (x == 0.0 || x > 700.0) ? 0.0
                                            : -s * std::abs(s) * boost::math::cyl_bessel_k(1, x) / (3.0 * k);
  return A2_ * f2 + A3_ * f3;
}

}  // namespace maglev
