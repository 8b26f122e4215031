// The slow-envelope model of the tuned-LC suspension in state-space form: eq 16 (the circuit
// with i = A sin wt + B cos wt, coefficients of sin and cos matched), the averaged force (eq 4),
// the motion under the leaf spring or gravity, and the current-feedback law (eqs 12-14).
// It is the independent linearisation that checks the characteristic polynomial: its Jacobian
// at equilibrium is taken by complex-step differentiation, not by hand.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <vector>

#include "tuned_lc/model.h"
#include "tuned_lc/static_state.h"

namespace maglev {

// States y = (A, dA/dt, B, dB/dt, x, dx/dt [, z]) with z = H/(1 + T s) the lead filter's state;
// 6 states uncontrolled, 7 with control.
template <typename T>
void TunedLcEnvelopeRhs(const TunedLcParameters& p, const TunedLcStatic& st,
                        const std::optional<TunedLcGains>& gains, const T* y, T* ydot) {
  const double w = st.omega;
  const T &A = y[0], &Ad = y[1], &B = y[2], &Bd = y[3], &x = y[4], &v = y[5];
  const T L = p.inductance.L(x), L1 = p.inductance.dL(x), L2 = p.inductance.d2L(x);
  // Motion: the averaged attraction F = -(1/4) L'(x) (A^2 + B^2) (eq 4) closes the gap.
  const T F = -0.25 * L1 * (A * A + B * B);
  const T vd = p.restoring == TunedLcRestoring::kSpring
                   ? (p.K_s * (st.x_0 - x) - F) / p.m
                   : p.g - F / p.m;
  // Supply amplitude E = E_e + sign E_c and its rate (eqs 12-14), H = A^2 + B^2 - H_e.
  T E = T(p.E), Ed = T(0.0);
  if (gains) {
    const T H = A * A + B * B - (st.A_e * st.A_e + st.B_e * st.B_e);
    const T Hd = 2.0 * (A * Ad + B * Bd);
    const T& z = y[6];
    // E_c = [(K_p + 1) + (K_p + n) T s]/(1 + T s) H = (K_p + n) H + (1 - n) z
    const double k_inf = gains->Kp + gains->n, k_lag = 1.0 - gains->n;
    E = E + double(gains->sign) * (k_inf * H + k_lag * z);
    Ed = double(gains->sign) * (k_inf * Hd + k_lag * (H - z) / gains->T);
    ydot[6] = (H - z) / gains->T;
  }
  // d/dt (L A) = L' v A + L A',  d2/dt2 (L A) = L'' v^2 A + L' v' A + 2 L' v A' + L A''.
  const T LAd = L1 * v * A + L * Ad, LBd = L1 * v * B + L * Bd;
  const T detune = 1.0 / p.C - L * w * w;
  // Eq 16, sin row: (LA)'' + R A' - 2w (LB)' + (1/C - L w^2) A - R w B = dE/dt
  const T Add_ = (Ed - (L2 * v * v * A + L1 * vd * A + 2.0 * L1 * v * Ad) - p.R * Ad +
                  2.0 * w * LBd - detune * A + p.R * w * B) / L;
  // Eq 16, cos row: (LB)'' + R B' + 2w (LA)' + (1/C - L w^2) B + R w A = w E
  const T Bdd = (w * E - (L2 * v * v * B + L1 * vd * B + 2.0 * L1 * v * Bd) - p.R * Bd -
                 2.0 * w * LAd - detune * B - p.R * w * A) / L;
  ydot[0] = Ad;
  ydot[1] = Add_;
  ydot[2] = Bd;
  ydot[3] = Bdd;
  ydot[4] = v;
  ydot[5] = vd;
}

// The equilibrium (A_e, 0, B_e, 0, x_e, 0 [, 0]).
std::vector<double> TunedLcEnvelopeEquilibrium(const TunedLcParameters& p, const TunedLcStatic& st,
                                               const std::optional<TunedLcGains>& gains);

// Jacobian of TunedLcEnvelopeRhs at the equilibrium by complex-step differentiation
// (df/dy_k = Im f(y + i h e_k) / h, exact to rounding for h = 1e-20 |y_k|).
Eigen::MatrixXd TunedLcEnvelopeJacobian(const TunedLcParameters& p,
                                        const std::optional<TunedLcGains>& gains);

// Its eigenvalues, sorted like PolynomialRoots.
std::vector<std::complex<double>> TunedLcEnvelopeEigenvalues(
    const TunedLcParameters& p, const std::optional<TunedLcGains>& gains);

}  // namespace maglev
