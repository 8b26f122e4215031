#include "tuned_lc/static_state.h"

#include "tuned_lc/dynamics.h"

#include <cmath>
#include <iomanip>
#include <ostream>

namespace maglev {

TunedLcStatic ComputeTunedLcStatic(const TunedLcParameters& p) {
  // Eqs 7-11 (TunedLcEquilibriumOrbit in dynamics.h, shared with the simulation and the
  // identification's sensitivities).
  const TunedLcDynamics<double> d = MakeTunedLcDynamics<double>(p);
  const TunedLcOrbit<double> o = TunedLcEquilibriumOrbit(d);
  TunedLcStatic s;
  s.omega = d.omega;
  s.L_e = o.L_e;
  s.K_x = o.K_x;
  s.K_2x = p.inductance.d2L(p.x_e);
  s.rho = o.rho;
  s.A_e = o.A_e;
  s.B_e = o.B_e;
  s.F_e = o.F_e;
  if (p.restoring == TunedLcRestoring::kSpring) {
    s.x_0 = o.x_0;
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

void PrintTunedLcEquilibrium(const std::string& model_path, std::ostream& out) {
  const TunedLcModel model = LoadTunedLcModel(model_path);
  const TunedLcStatic s = ComputeTunedLcStatic(model.nominal);
  out << std::setprecision(6) << "tuned-LC static state (eqs 7-11), " << model_path << "\n"
      << "  A_e = " << s.A_e << " A   (coefficient of sin wt)\n"
      << "  B_e = " << s.B_e << " A   (coefficient of cos wt)\n"
      << "  rho = " << s.rho << " ohm (1/(C w) - L_e w)\n"
      << "  F_e = " << s.F_e << " N   (mean attraction)\n";
  if (model.nominal.restoring == TunedLcRestoring::kSpring)
    out << "  x_0 = " << s.x_0 << " m   (gap at which the leaf spring is relaxed)\n";
}

}  // namespace maglev
