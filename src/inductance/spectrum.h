// The radial spectral density of the coil–ring mutual inductance (eqs 9 and 11) in the
// Fourier-cosine representation derived in docs/mutual_inductance.md:
//
//   M(z) = (2 mu0 N_a N_b / (h_a h_b)) int_0^inf S(k) cos(k d) [W(k) + rho(k) P_a(k) P_b(k)] dk
//
//   S(k) = sinc(k w_a / 2) sinc(k w_b / 2),   d = z + (w_a + w_b)/2   (axial extents, exact)
//   W(k) = int_a^{a+h_a} int_b^{b+h_b} r r' I1(k r<) K1(k r>) dr dr'  (air, eq 9), m^4
//   P(k) = int r K1(k r) dr over a winding's radial extent,            m^2
//   rho(k) = core reflection coefficient (eq 11 rederived; complex when sigma > 0)
//
// W and P are closed forms in modified Bessel and Struve functions, except where the two
// windings share a radial interval [c, d], which needs one smooth 1-D quadrature. For such
// windings W(k) ~ A2/k^2 + A3/k^3 at large k; that part is split off as an analytic model
// whose z-transform is elementary (AirModel* below), leaving a remainder that decays as k^-4.
#pragma once

#include <complex>
#include <vector>

#include "inductance/geometry.h"

namespace maglev {

class CoilRingSpectrum {
 public:
  explicit CoilRingSpectrum(const CoilRingGeometry& geometry);

  // W(k), m^4, k > 0.
  double Air(double k) const;
  // W(k) - A2 phi2(k) - A3 phi3(k): the part left for numerical integration, m^4.
  double AirRemainder(double k) const { return Air(k) - AirModel(k); }
  // rho(k) P_a(k) P_b(k), m^4; its imaginary part is nonzero only for a conducting core.
  std::complex<double> Core(double k) const;
  // The core reflection coefficient rho(k) (dimensionless; 0 without a core).
  std::complex<double> Reflection(double k) const;

  // Large-k model A2 phi2 + A3 phi3 with phi2 = k^2/(k^2+kappa^2)^2 ~ 1/k^2 and
  // phi3 = k^2/(k^2+kappa^2)^(5/2) ~ 1/k^3 (both -> 0 at k = 0).
  double AirModel(double k) const;
  // int_0^inf cos(k s) phi_n(k)/k^2 dk (n = 2, 3) and their derivatives with respect to s.
  double ModelTransform(double s) const;       // A2 F2(s) + A3 F3(s), m^5
  double ModelTransformSlope(double s) const;  // d/ds of the above, m^4
  double A2() const { return A2_; }  // m^2: sum of (d^2 - c^2)/2 over shared intervals [c, d]
  double A3() const { return A3_; }  // m: -(c + d)/2 per shared, +c/2 per touching interval
  double kappa() const { return kappa_; }  // 1/m

  // Length scales that bound the interesting k range: the smallest feature (thickness, width,
  // radial gap, core clearance) and the largest extent.
  double min_length() const { return min_length_; }
  double max_length() const { return max_length_; }
  const CoilRingGeometry& geometry() const { return geometry_; }

 private:
  struct Interval {
    double c, d;
  };
  struct Pair {
    bool shared;      // both windings occupy `inner` (then inner == outer)
    Interval inner;   // the radially inner interval (I1 side)
    Interval outer;   // the radially outer interval (K1 side)
  };

  CoilRingGeometry geometry_;
  std::vector<Pair> pairs_;
  double A2_ = 0.0, A3_ = 0.0, kappa_ = 1.0;
  double min_length_ = 0.0, max_length_ = 0.0;
};

}  // namespace maglev
