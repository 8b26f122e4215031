#include "tuned_lc/characteristic.h"

#include <algorithm>
#include <boost/math/tools/polynomial.hpp>
#include <cmath>

namespace maglev {

TunedLcCharacteristic BuildCharacteristic(const TunedLcParameters& p, const TunedLcStatic& s,
                                          const std::optional<TunedLcGains>& gains) {
  // Ascending coefficients (c[k] multiplies s^k); Boost drops exact-zero leading terms.
  using P = boost::math::tools::polynomial<double>;
  const double w = s.omega, Le = s.L_e, Kx = s.K_x, Ae = s.A_e, Be = s.B_e;
  // Eq 18/19 coefficients (derived; they agree with the paper's).
  const double a = 2.0 * Le * w, b = p.R * w;
  const double c = -Ae * Kx, d = 2.0 * w * Be * Kx, e = w * w * Ae * Kx;
  const double f = -Be * Kx, g = -2.0 * w * Ae * Kx, h = w * w * Be * Kx;
  const P Z{s.rho * w, p.R, Le};  // L_e s^2 + R s + rho omega
  // Controller: delta E(s) = sign * E_c(s) = sign * [Nc(s)/Dc(s)] H(s), H = 2 A_e A + 2 B_e B,
  // with Nc = (K_p + 1) + (K_p + n) T s, Dc = 1 + T s (eq 14 over a common denominator).
  // The sin row carries s dE, the cos row omega dE (eq 15); moved to the left they enter
  // with kappa = -sign, and kappa = 1 reproduces the paper's theta..psi exactly.
  P Nc{0.0}, Dc{1.0};
  double kappa = 0.0;
  if (gains) {
    Nc = P{gains->Kp + 1.0, (gains->Kp + gains->n) * gains->T};
    Dc = P{1.0, gains->T};
    kappa = -gains->sign;
  }
  const P sNc = P{0.0, 1.0} * Nc;
  // Eq 20: rows of eq 19 multiplied by Dc.
  const P theta = Dc * Z + sNc * (kappa * 2.0 * Ae);
  const P chi = Dc * P{-b, -a} + sNc * (kappa * 2.0 * Be);
  const P delta = Dc * P{e, d, c};
  const P tau = Dc * P{b, a} + Nc * (kappa * 2.0 * w * Ae);
  const P psi = Dc * Z + Nc * (kappa * 2.0 * w * Be);
  const P sigma = Dc * P{h, g, f};
  // Eqs 21-22 by Cramer's rule: A = p/gamma X, B = eta/gamma X (both of degree 6).
  const P gamma = theta * psi - chi * tau;
  const P pk = delta * psi - chi * sigma;
  const P eta = theta * sigma - delta * tau;
  // Eq 23: change of attraction F = -q1 A - q2 B - q3 x (q2 with B_e).
  const double q1 = Kx * Ae / 2.0, q2 = Kx * Be / 2.0;
  const double q3 = s.K_2x * (Ae * Ae + Be * Be) / 4.0;
  // Motion: m x'' = -K_s x - F + F_d (spring; K_s = 0 under gravity), so
  // (m s^2 + K_s) gamma - (q1 p + q2 eta + q3 gamma) = 0, i.e. F/X = -(q1 p + q2 eta + q3 gamma)/gamma.
  const double Ks = p.restoring == TunedLcRestoring::kSpring ? p.K_s : 0.0;
  const P force = pk * q1 + eta * q2 + gamma * q3;  // -beta of eq 24
  TunedLcCharacteristic out;
  out.alpha = (P{Ks, 0.0, p.m} * gamma - force).data();
  out.spurious_factor = Dc.data();
  return out;
}

TunedLcModes AnalyseModes(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains) {
  const TunedLcStatic st = ComputeTunedLcStatic(p);
  const TunedLcCharacteristic ch = BuildCharacteristic(p, st, gains);
  TunedLcModes m;
  m.omega = st.omega;
  m.roots = PolynomialRoots(ch.alpha);
  m.true_roots = m.roots;
  // Remove, for each zero of the spurious factor, the computed root nearest to it.
  for (const auto& z : PolynomialRoots(ch.spurious_factor)) {
    auto nearest = std::min_element(m.true_roots.begin(), m.true_roots.end(),
                                    [&](auto x, auto y) { return std::abs(x - z) < std::abs(y - z); });
    m.spurious_roots.push_back(*nearest);
    m.true_roots.erase(nearest);
  }
  m.spectral_abscissa = -HUGE_VAL;
  for (const auto& r : m.true_roots) {
    m.spectral_abscissa = std::max(m.spectral_abscissa, r.real());
    if (r.imag() > 0.0) {
      if (!m.dominant_pair || r.real() > m.dominant_pair->real()) m.dominant_pair = r;
      if (r.imag() < st.omega) m.min_slow_damping = std::min(m.min_slow_damping, -r.real() / std::abs(r));
    }
  }
  return m;
}

}  // namespace maglev
