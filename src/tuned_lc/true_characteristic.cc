#include "tuned_lc/true_characteristic.h"

#include <algorithm>
#include <boost/math/tools/polynomial.hpp>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "tuned_lc/polynomial.h"
#include "tuned_lc/static_state.h"

namespace maglev {

namespace {

template <size_t N>
std::array<double, N> Ascending(const boost::math::tools::polynomial<double>& q) {
  if (q.size() > N) throw std::logic_error("SplitTrueCharacteristic: a split polynomial exceeds its degree");
  std::array<double, N> out{};
  std::copy(q.data().begin(), q.data().end(), out.begin());
  return out;
}

}  // namespace

TunedLcTrueSplit SplitTrueCharacteristic(const TunedLcParameters& p, int sign) {
  if (sign != -1 && sign != 1) throw std::logic_error("SplitTrueCharacteristic: sign must be -1 or 1");
  using Poly = boost::math::tools::polynomial<double>;
  const TunedLcStatic s = ComputeTunedLcStatic(p);
  const double w = s.omega, Le = s.L_e, Kx = s.K_x, Ae = s.A_e, Be = s.B_e;
  // The coefficients of eqs 18/19 as in BuildCharacteristic (characteristic.cc).
  const double a = 2.0 * Le * w, b = p.R * w;
  const double c = -Ae * Kx, d = 2.0 * w * Be * Kx, e = w * w * Ae * Kx;
  const double f = -Be * Kx, g = -2.0 * w * Ae * Kx, h = w * w * Be * Kx;
  const Poly Z{s.rho * w, p.R, Le};
  const double kappa = -sign;
  // The D_c and N_c parts of the rows of eq 20: theta = D_c thD + N_c thN, and so on;
  // delta = D_c P1 and sigma = D_c P2 have no N_c part.
  const Poly thD = Z, thN = Poly{0.0, kappa * 2.0 * Ae};
  const Poly chD = Poly{-b, -a}, chN = Poly{0.0, kappa * 2.0 * Be};
  const Poly taD = Poly{b, a}, taN = Poly{kappa * 2.0 * w * Ae};
  const Poly psD = Z, psN = Poly{kappa * 2.0 * w * Be};
  const Poly P1{e, d, c}, P2{h, g, f};
  // gamma, p, eta over D_c: their D_c parts and N_c parts (eqs 21-22).
  const Poly gamD = thD * psD - chD * taD;
  const Poly gamN = thD * psN + thN * psD - chD * taN - chN * taD;
  const Poly pkD = P1 * psD - P2 * chD, pkN = P1 * psN - P2 * chN;
  const Poly etD = thD * P2 - P1 * taD, etN = thN * P2 - P1 * taN;
  // Eqs 23-24 as in BuildCharacteristic: alpha = (m s^2 + K_s) gamma - (q1 p + q2 eta + q3 gamma).
  const double q1 = Kx * Ae / 2.0, q2 = Kx * Be / 2.0;
  const double q3 = s.K_2x * (Ae * Ae + Be * Be) / 4.0;
  const double Ks = p.restoring == TunedLcRestoring::kSpring ? p.K_s : 0.0;
  const Poly mech{Ks, 0.0, p.m};
  TunedLcTrueSplit out;
  out.P = Ascending<7>(mech * gamD - (pkD * q1 + etD * q2 + gamD * q3));
  out.Q = Ascending<6>(mech * gamN - (pkN * q1 + etN * q2 + gamN * q3));
  out.sign = sign;
  out.omega = w;
  return out;
}

std::array<double, 8> TrueCharacteristic(const TunedLcTrueSplit& split, const TunedLcGains& gains) {
  if (gains.sign != split.sign) throw std::logic_error("TrueCharacteristic: the gains' sign differs from the split's");
  const double T = gains.T, n0 = gains.Kp + 1.0, n1 = (gains.Kp + gains.n) * T;
  std::array<double, 8> c{};
  for (size_t k = 0; k < 7; ++k) {  // D_c P = (1 + T s) P
    c[k] += split.P[k];
    c[k + 1] += T * split.P[k];
  }
  for (size_t k = 0; k < 6; ++k) {  // N_c Q = (n0 + n1 s) Q
    c[k] += n0 * split.Q[k];
    c[k + 1] += n1 * split.Q[k];
  }
  return c;
}

TunedLcStability TrueStability(const TunedLcTrueSplit& split, const TunedLcGains& gains) {
  const std::array<double, 8> c = TrueCharacteristic(split, gains);
  std::array<std::complex<double>, 7> roots;
  SmallPolynomialRoots(c.data(), 7, roots.data());
  TunedLcStability out;
  out.spectral_abscissa = -HUGE_VAL;
  for (const std::complex<double>& r : roots) {
    out.spectral_abscissa = std::max(out.spectral_abscissa, r.real());
    if (r.imag() > 0.0 && r.imag() < split.omega)
      out.min_slow_damping = std::min(out.min_slow_damping, -r.real() / std::abs(r));
  }
  return out;
}

}  // namespace maglev
