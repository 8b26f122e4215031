// The one right-hand side of the tuned-LC suspension (docs/tuned_lc.md section 1), templated on
// the scalar so that SimulateTunedLc (double) and the identification's forward sensitivities
// (ceres::Jet, tuned_lc/lc_rig.cc) integrate the same physics. The supply voltage
// u(t) = E(t) sin(wt) is an input: the simulation computes it from the controller, the
// identification interpolates the measured one.
#pragma once

#include <array>
#include <cmath>

#include "tuned_lc/model.h"

namespace maglev {

// The parameters the right-hand side and the equilibrium orbit depend on, by slot.
enum TunedLcSlot { kLcR, kLcC, kLcLinf, kLcK1, kLcK2, kLcMass, kLcKs, kNumLcSlots };

// Each slot's name (as in the model file and `maglev identify --free`) and SI unit.
struct TunedLcSlotInfo {
  int slot;
  const char* name;
  const char* unit;
};
inline constexpr std::array<TunedLcSlotInfo, kNumLcSlots> kTunedLcSlots = {{
    {kLcR, "R", "Ohm"}, {kLcC, "C", "F"}, {kLcLinf, "L_inf", "H"}, {kLcK1, "k1", "H m"},
    {kLcK2, "k2", "m"}, {kLcMass, "m", "kg"}, {kLcKs, "K_s", "N/m"}}};

// The parameter of `p` in `slot`.
inline double& TunedLcSlotValue(TunedLcParameters& p, int slot) {
  switch (slot) {
    case kLcR: return p.R;
    case kLcC: return p.C;
    case kLcLinf: return p.inductance.L_inf;
    case kLcK1: return p.inductance.k1;
    case kLcK2: return p.inductance.k2;
    case kLcMass: return p.m;
    default: return p.K_s;
  }
}
inline double TunedLcSlotValue(const TunedLcParameters& p, int slot) {  // read only
  return TunedLcSlotValue(const_cast<TunedLcParameters&>(p), slot);
}

template <typename T>
struct TunedLcDynamics {
  std::array<T, kNumLcSlots> p{};  // R [ohm], C [F], L_inf [H], k1 [H m], k2 [m], m [kg], K_s [N/m]
  double E = 0.0;      // supply amplitude at equilibrium E_e [V]
  double omega = 0.0;  // 2 pi f [rad/s]
  double x_e = 0.0;    // equilibrium gap [m]
  double g = 9.80665;  // [m/s^2] (gravity restoring only)
  bool spring = true;

  T L(const T& x) const { return p[kLcLinf] + p[kLcK1] / (x + p[kLcK2]); }
  T dL(const T& x) const { return -p[kLcK1] / ((x + p[kLcK2]) * (x + p[kLcK2])); }
};

template <typename T>
TunedLcDynamics<T> MakeTunedLcDynamics(const TunedLcParameters& q) {
  TunedLcDynamics<T> d;
  d.p = {T(q.R), T(q.C), T(q.inductance.L_inf), T(q.inductance.k1), T(q.inductance.k2), T(q.m),
         T(q.K_s)};
  d.E = q.E;
  d.omega = 2.0 * M_PI * q.f;
  d.x_e = q.x_e;
  d.g = q.g;
  d.spring = q.restoring == TunedLcRestoring::kSpring;
  return d;
}

// The static state of eqs 7-11: with i_e = A_e sin + B_e cos in eq 7, the sin terms give
// rho A_e - R B_e = 0 and the cos terms R A_e + rho B_e = E, whence eq 9; F_e is the period
// mean of -(1/2) dL/dx i^2 (eq 4/10); the spring is preloaded so that x_e is the equilibrium.
template <typename T>
struct TunedLcOrbit {
  T L_e, K_x, rho, A_e, B_e, F_e, x_0;
};

template <typename T>
TunedLcOrbit<T> TunedLcEquilibriumOrbit(const TunedLcDynamics<T>& d) {
  TunedLcOrbit<T> o;
  const T x_e(d.x_e);
  o.L_e = d.L(x_e);
  o.K_x = d.dL(x_e);
  o.rho = 1.0 / (d.p[kLcC] * d.omega) - o.L_e * d.omega;
  const T z2 = o.rho * o.rho + d.p[kLcR] * d.p[kLcR];
  o.A_e = d.E * d.p[kLcR] / z2;
  o.B_e = d.E * o.rho / z2;
  o.F_e = -0.25 * o.K_x * (o.A_e * o.A_e + o.B_e * o.B_e);
  o.x_0 = d.spring ? x_e + o.F_e / d.p[kLcKs] : x_e;  // K_s (x_0 - x_e) = F_e
  return o;
}

// States y = (q, lambda = L(x) i, x, dx/dt) on the equilibrium orbit at time t0 with gap `gap`:
// i = A_e sin(wt0) + B_e cos(wt0) and its quadrature omega q = B_e sin(wt0) - A_e cos(wt0).
template <typename T>
void TunedLcOrbitState(const TunedLcDynamics<T>& d, const TunedLcOrbit<T>& o, double t0,
                       const T& gap, T* y) {
  const double s = std::sin(d.omega * t0), c = std::cos(d.omega * t0);
  y[0] = (o.B_e * s - o.A_e * c) / d.omega;
  y[2] = gap;
  y[1] = d.L(gap) * (o.A_e * s + o.B_e * c);
  y[3] = T(0.0);
}

template <typename T>
T TunedLcCurrent(const TunedLcDynamics<T>& d, const T* y) { return y[1] / d.L(y[2]); }

// dy/dt for the supply voltage u = E(t) sin(wt) and the spring's relaxed gap x_0 (orbit.x_0):
//   eq 1: d(L i)/dt = u - R i - q/C;  m x'' = K_s (x_0 - x) + (1/2) i^2 dL/dx  (spring)
//   or x'' = g + (1/2) i^2 dL/dx / m (gravity); (1/2) i^2 dL/dx < 0 is the attraction.
template <typename T>
void TunedLcRhs(const TunedLcDynamics<T>& d, const T& x_0, const T& u, const T* y, T* yd) {
  const T& x = y[2];
  const T i = y[1] / d.L(x);
  yd[0] = i;
  yd[1] = u - d.p[kLcR] * i - y[0] / d.p[kLcC];
  yd[2] = y[3];
  const T magnetic = 0.5 * i * i * d.dL(x);
  yd[3] = d.spring ? (d.p[kLcKs] * (x_0 - x) + magnetic) / d.p[kLcMass]
                   : d.g + magnetic / d.p[kLcMass];
}

}  // namespace maglev
