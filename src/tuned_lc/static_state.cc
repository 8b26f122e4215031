#include "tuned_lc/static_state.h"

#include <cmath>
#include <iomanip>
#include <ostream>

namespace maglev {

TunedLcStatic ComputeTunedLcStatic(const TunedLcParameters& p) {
  TunedLcStatic s;
  s.omega = 2.0 * M_PI * p.f;
  s.L_e = p.inductance.L(p.x_e);
  s.K_x = p.inductance.dL(p.x_e);
  s.K_2x = p.inductance.d2L(p.x_e);
  // Eq 7 with i_e = A_e sin + B_e cos: sin terms  rho A_e - R B_e = 0,
  // cos terms  R A_e + rho B_e = E  (dividing by omega), whence eq 9.
  s.rho = 1.0 / (p.C * s.omega) - s.L_e * s.omega;
  const double z2 = s.rho * s.rho + p.R * p.R;
  s.A_e = p.E * p.R / z2;
  s.B_e = p.E * s.rho / z2;
  // Eq 4/10: mean of -(1/2) dL/dx i^2 over a period; i^2 averages to (A^2 + B^2)/2.
  s.F_e = -0.25 * s.K_x * (s.A_e * s.A_e + s.B_e * s.B_e);
  if (p.restoring == TunedLcRestoring::kSpring) {
    s.x_0 = p.x_e + s.F_e / p.K_s;  // K_s (x_0 - x_e) = F_e: the spring pulls the gap open
  } else {
    s.weight_mismatch = s.F_e - p.m * p.g;
  }
  return s;
}

nlohmann::json ToJson(const TunedLcStatic& s) {
  return {{"A_e", s.A_e},     {"B_e", s.B_e},     {"rho", s.rho},  {"F_e", s.F_e},
          {"omega", s.omega}, {"L_e", s.L_e},     {"K_x", s.K_x},  {"K_2x", s.K_2x},
          {"x_0", s.x_0},     {"units", {{"A_e", "A"}, {"B_e", "A"}, {"rho", "ohm"}, {"F_e", "N"},
                                         {"omega", "rad/s"}, {"L_e", "H"}, {"K_x", "H/m"},
                                         {"K_2x", "H/m^2"}, {"x_0", "m"}}}};
}

void PrintTunedLcEquilibrium(const std::string& model_path, bool json, std::ostream& out) {
  const TunedLcModel model = LoadTunedLcModel(model_path);
  const TunedLcStatic s = ComputeTunedLcStatic(model.nominal);
  if (json) {
    nlohmann::json j = ToJson(s);
    j["model"] = model_path;
    out << j.dump(2) << "\n";
    return;
  }
  out << std::setprecision(6) << "tuned-LC static state (eqs 7-11), " << model_path << "\n"
      << "  A_e = " << s.A_e << " A   (coefficient of sin wt)\n"
      << "  B_e = " << s.B_e << " A   (coefficient of cos wt)\n"
      << "  rho = " << s.rho << " ohm (1/(C w) - L_e w)\n"
      << "  F_e = " << s.F_e << " N   (mean attraction)\n";
  if (model.nominal.restoring == TunedLcRestoring::kSpring)
    out << "  x_0 = " << s.x_0 << " m   (gap at which the leaf spring is relaxed)\n";
}

}  // namespace maglev
