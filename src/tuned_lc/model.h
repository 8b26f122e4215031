// The tuned-LC suspension of Jin & Higuchi (1996): an electromagnet in a series LC circuit
// driven at fixed frequency holds a body at gap x; current feedback on the supply amplitude
// damps it. Parameters only (SI units); see static_state.h, characteristic.h, simulation.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace maglev {

// L(x) = L_inf + k1 / (x + k2), eq 5. x is the air gap [m].
struct TunedLcInductance {
  double L_inf = 0.0;  // inductance at infinite gap [H], >= 0
  double k1 = 0.0;     // [H m], > 0
  double k2 = 0.0;     // [m], > 0

  template <typename T>
  T L(const T& x) const { return L_inf + k1 / (x + k2); }
  template <typename T>
  T dL(const T& x) const { return -k1 / ((x + k2) * (x + k2)); }  // dL/dx [H/m], < 0
  template <typename T>
  T d2L(const T& x) const { return 2.0 * k1 / ((x + k2) * (x + k2) * (x + k2)); }  // [H/m^2]

  // The same curve from the paper's local description at x_e (Table I): L_e = L(x_e),
  // K_x = dL/dx, K_2x = d2L/dx2. Since K_2x/K_x = -2/(x_e + k2):
  //   x_e + k2 = -2 K_x / K_2x,  k1 = -4 K_x^3 / K_2x^2,  L_inf = L_e - 2 K_x^2 / K_2x.
  static TunedLcInductance FromLocal(double L_e, double K_x, double K_2x, double x_e);
};

// Current-feedback law, eqs 12-14 with a configurable sign:
//   E = E_e + sign * E_c,  E_c(s) = [K_p + (1 + n T s)/(1 + T s)] H(s),  H = A^2 + B^2 - (A_e^2 + B_e^2).
// The paper prints sign = -1. E_c is in V and H in A^2, so K_p and the lead term's unit gain
// carry V/A^2.
struct TunedLcGains {
  double Kp = 0.0;  // proportional gain [V/A^2], >= 0
  double T = 0.0;   // lead time constant [s], > 0
  int n = 2;        // lead ratio (integer >= 2 in the paper; any n >= 1 is well defined)
  int sign = -1;    // -1 or +1
};

enum class TunedLcRestoring { kSpring, kGravity };

struct TunedLcParameters {
  // [circuit]
  double C = 0.0;  // capacitance [F]
  double R = 0.0;  // coil resistance [ohm]
  double E = 0.0;  // supply amplitude at equilibrium E_e [V] (gravity: from eq 10-11)
  double f = 0.0;  // supply frequency [Hz]
  // [inductance]
  TunedLcInductance inductance;
  double x_e = 0.0;  // equilibrium gap [m]
  // [mechanics]
  double m = 0.0;  // suspended mass [kg]
  TunedLcRestoring restoring = TunedLcRestoring::kSpring;
  double K_s = 0.0;      // leaf-spring stiffness [N/m] (spring), preloaded so x_e is the equilibrium
  double g = 9.80665;    // gravity [m/s^2] (gravity restoring only)

  // Empty if physical, else "key: reason" for the first violated condition.
  std::string Check() const;
};

// A parameter set for robust design: the nominal parameters with some keys overridden.
struct TunedLcRobustSet {
  std::string name;
  TunedLcParameters parameters;
};

// Search bounds and constraints for `maglev design` ([design] section; CLI overrides).
struct TunedLcDesignBounds {
  double Kp_min = 0.0, Kp_max = 20.0;  // [V/A^2]
  double T_min = 1e-4, T_max = 1.0;    // [s]
  int n_min = 2, n_max = 20;
  double min_damping = 0.0;  // every slow complex pair must have damping ratio >= this
  std::optional<double> max_gain;  // ceiling on the controller's high-frequency gain K_p + n [V/A^2]
};

struct TunedLcModel {
  std::string file;  // where it was read from ("" if built in code)
  TunedLcParameters nominal;
  TunedLcGains gains;  // [controller]: the nominal gains (Table I)
  TunedLcDesignBounds design;
  std::vector<TunedLcRobustSet> robust_sets;  // [robust.sets.1], [robust.sets.2], ...
};

// Reads a `system = "tuned_lc"` model file strictly: unknown or missing keys, wrong types and
// non-physical values are InputErrors naming the file, the key and the reason.
TunedLcModel LoadTunedLcModel(const std::string& path);

// The model file text for `model` (used by `maglev identify --out-model`): every section that
// LoadTunedLcModel reads, with the inductance written as L_inf, k1, k2; `header` lines become
// comments. LoadTunedLcModel of the text gives back `model` (values to 17 digits). Robust sets
// are written as overrides of the nominal keys they change (k1 and L_inf as scale factors), so
// they may differ from `nominal` only where a robust set can.
std::string FormatTunedLcModel(const TunedLcModel& model, const std::vector<std::string>& header = {});

}  // namespace maglev
