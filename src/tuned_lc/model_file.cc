// Reading and checking tuned-LC model files (format in docs/tuned_lc.md and docs/file_formats.md).
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "io/model_sensors.h"
#include "io/model_system.h"
#include "io/toml_reader.h"
#include "tuned_lc/model.h"

namespace maglev {

TunedLcInductance TunedLcInductance::FromLocal(double L_e, double K_x, double K_2x, double x_e) {
  TunedLcInductance l;
  const double xk = -2.0 * K_x / K_2x;  // x_e + k2
  l.k2 = xk - x_e;
  l.k1 = -K_x * xk * xk;  // = -4 K_x^3 / K_2x^2
  l.L_inf = L_e + K_x * xk;  // = L_e - 2 K_x^2 / K_2x
  return l;
}

std::string TunedLcParameters::Check() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(C)) return "C: capacitance must be > 0";
  if (!positive(R)) return "R: resistance must be > 0";
  if (!positive(E)) return "E: supply amplitude must be > 0";
  if (!positive(f)) return "f: frequency must be > 0";
  if (!positive(x_e)) return "x_e: equilibrium gap must be > 0";
  if (!positive(inductance.k1)) return "k1: must be > 0 (L must fall as the gap opens; K_x < 0)";
  if (!positive(inductance.k2))
    return "k2: must be > 0 (from L_e, K_x, K_2x: need -2 K_x / K_2x > x_e)";
  if (!(inductance.L_inf >= 0.0))
    return "L_inf: must be >= 0 (from L_e, K_x, K_2x: need L_e >= 2 K_x^2 / K_2x)";
  if (!positive(m)) return "m: mass must be > 0";
  if (restoring == TunedLcRestoring::kSpring && !positive(K_s)) return "K_s: must be > 0";
  if (restoring == TunedLcRestoring::kGravity && !positive(g)) return "g: must be > 0";
  return "";
}

namespace {

// Fails at `key` of `section` with the reason from Check() ("key: reason").
void FailCheck(const TomlSection& section, const std::string& problem) {
  const size_t colon = problem.find(':');
  section.Fail(problem.substr(0, colon), problem.substr(colon + 2));
}

// [inductance]: either L_inf, k1, k2 (with x_e) or L_e, K_x, K_2x at x_e.
void ReadInductance(TomlSection& s, TunedLcParameters& p) {
  p.x_e = s.InRange("x_e", 1e-7, 1.0, "m");
  const bool global = s.Has("L_inf") || s.Has("k1") || s.Has("k2");
  const bool local = s.Has("L_e") || s.Has("K_x") || s.Has("K_2x");
  if (global && local) s.Fail(s.Has("L_e") ? "L_e" : "K_x",
                              "give either L_inf, k1, k2 or L_e, K_x, K_2x, not both");
  if (global) {
    p.inductance.L_inf = s.InRange("L_inf", 0.0, 1e3, "H");
    p.inductance.k1 = s.InRange("k1", 1e-15, 1e3, "H m");
    p.inductance.k2 = s.InRange("k2", 1e-9, 1.0, "m");
    if (p.inductance.L_inf < 0.0) s.Fail("L_inf", "must be >= 0");
    return;
  }
  const double L_e = s.InRange("L_e", 1e-9, 1e3, "H");
  const double K_x = s.InRange("K_x", -1e9, 1e9, "H/m");
  const double K_2x = s.InRange("K_2x", -1e15, 1e15, "H/m^2");
  if (!(K_x < 0.0)) s.Fail("K_x", "must be < 0 (inductance falls as the gap opens)");
  if (!(K_2x > 0.0)) s.Fail("K_2x", "must be > 0 for L(x) = L_inf + k1/(x + k2)");
  p.inductance = TunedLcInductance::FromLocal(L_e, K_x, K_2x, p.x_e);
  if (!(p.inductance.k2 > 0.0)) {
    std::ostringstream os;
    os << "implies k2 = -2 K_x/K_2x - x_e = " << p.inductance.k2 << " m; must be > 0";
    s.Fail("K_2x", os.str());
  }
  if (p.inductance.L_inf < 0.0) {
    std::ostringstream os;
    os << "implies L_inf = L_e - 2 K_x^2/K_2x = " << p.inductance.L_inf << " H; must be >= 0";
    s.Fail("K_2x", os.str());
  }
}

// Gravity: the supply amplitude follows from F_e = m g (eqs 10-11), so E must not be given.
double GravitySupply(const TunedLcParameters& p) {
  const double w = 2.0 * M_PI * p.f;
  const double rho = 1.0 / (p.C * w) - p.inductance.L(p.x_e) * w;
  return std::sqrt(4.0 * p.m * p.g * (rho * rho + p.R * p.R) / -p.inductance.dL(p.x_e));
}

// Overrides of a robust set: any of the scalar parameter keys.
TunedLcParameters ReadOverrides(TomlSection& s, const TunedLcParameters& nominal) {
  TunedLcParameters p = nominal;
  if (auto v = s.OptionalInRange("C", 1e-15, 1.0, "F")) p.C = *v;
  if (auto v = s.OptionalInRange("R", 1e-6, 1e6, "Ohm")) p.R = *v;
  if (auto v = s.OptionalInRange("E", 1e-6, 1e6, "V")) p.E = *v;
  if (auto v = s.OptionalInRange("f", 1e-3, 1e7, "Hz")) p.f = *v;
  if (auto v = s.OptionalInRange("m", 1e-6, 1e4, "kg")) p.m = *v;
  if (auto v = s.OptionalInRange("K_s", 1e-6, 1e12, "N/m")) p.K_s = *v;
  if (auto v = s.OptionalInRange("x_e", 1e-7, 1.0, "m")) p.x_e = *v;
  // The inductance curve: scale factors keep the shape family (L_e, K_x, K_2x at the new x_e
  // would need all three); multiply L(x) - L_inf by `k1_scale` and L_inf by `L_inf_scale`.
  if (auto v = s.OptionalInRange("k1_scale", 1e-6, 1e6, "")) p.inductance.k1 *= *v;
  if (auto v = s.OptionalInRange("L_inf_scale", 1e-6, 1e6, "")) p.inductance.L_inf *= *v;
  if (p.restoring == TunedLcRestoring::kGravity) {
    if (s.Has("E")) s.Fail("E", "is set by F_e = m g under gravity (eqs 10-11); remove it");
    p.E = GravitySupply(p);
  }
  s.Finish();
  if (const std::string problem = p.Check(); !problem.empty()) FailCheck(s, problem);
  return p;
}

}  // namespace

TunedLcModel LoadTunedLcModel(const std::string& path) {
  TomlSection root = ParseModelFile(path, "tuned_lc");
  TunedLcModel model;
  model.file = path;
  TunedLcParameters& p = model.nominal;

  TomlSection mech = root.Section("mechanics");
  p.m = mech.InRange("m", 1e-6, 1e4, "kg");
  const std::string restoring = mech.String("restoring");
  if (restoring == "spring") {
    p.restoring = TunedLcRestoring::kSpring;
    p.K_s = mech.InRange("K_s", 1e-6, 1e12, "N/m");
  } else if (restoring == "gravity") {
    p.restoring = TunedLcRestoring::kGravity;
    if (auto g = mech.OptionalInRange("g", 1e-3, 1e3, "m/s^2")) p.g = *g;
  } else {
    mech.Fail("restoring", "must be \"spring\" or \"gravity\" (got \"" + restoring + "\")");
  }
  mech.Finish();

  TomlSection ind = root.Section("inductance");
  ReadInductance(ind, p);
  ind.Finish();

  TomlSection circuit = root.Section("circuit");
  p.C = circuit.InRange("C", 1e-15, 1.0, "F");
  p.R = circuit.InRange("R", 1e-6, 1e6, "Ohm");
  p.f = circuit.InRange("f", 1e-3, 1e7, "Hz");
  if (p.restoring == TunedLcRestoring::kSpring) {
    p.E = circuit.InRange("E", 1e-6, 1e6, "V");
  } else {
    if (circuit.Has("E"))
      circuit.Fail("E", "is set by F_e = m g under gravity (eqs 10-11); remove it");
    p.E = GravitySupply(p);
  }
  circuit.Finish();
  if (const std::string problem = p.Check(); !problem.empty()) FailCheck(circuit, problem);

  TomlSection ctrl = root.Section("controller");
  model.gains.Kp = ctrl.InRange("Kp", 0.0, 1e6, "V/A^2");  // eq 14: K_p >= 0
  model.gains.T = ctrl.InRange("T", 1e-9, 1e3, "s");
  const int64_t n = ctrl.Integer("n");
  if (n < 1 || n > 1000) ctrl.Fail("n", "must be an integer in [1, 1000] (the paper: n >= 2)");
  model.gains.n = static_cast<int>(n);
  const int64_t sign = ctrl.Integer("sign");
  if (sign != -1 && sign != 1) ctrl.Fail("sign", "must be -1 or 1 (E = E_e + sign * E_c)");
  model.gains.sign = static_cast<int>(sign);
  ctrl.Finish();

  if (auto d = root.OptionalSection("design")) {
    TunedLcDesignBounds& b = model.design;
    if (auto v = d->OptionalNumber("Kp_min")) b.Kp_min = *v;
    if (auto v = d->OptionalNumber("Kp_max")) b.Kp_max = *v;
    if (auto v = d->OptionalPositive("T_min")) b.T_min = *v;
    if (auto v = d->OptionalPositive("T_max")) b.T_max = *v;
    if (auto v = d->OptionalInteger("n_min")) b.n_min = static_cast<int>(*v);
    if (auto v = d->OptionalInteger("n_max")) b.n_max = static_cast<int>(*v);
    if (auto v = d->OptionalNumber("min_damping")) b.min_damping = *v;
    b.max_gain = d->OptionalPositive("max_gain");
    if (b.Kp_min < 0.0 || b.Kp_max < b.Kp_min) d->Fail("Kp_max", "need 0 <= Kp_min <= Kp_max");
    if (b.T_max < b.T_min) d->Fail("T_max", "need T_min <= T_max");
    if (b.n_min < 1 || b.n_max < b.n_min) d->Fail("n_max", "need 1 <= n_min <= n_max");
    if (b.min_damping < 0.0 || b.min_damping >= 1.0)
      d->Fail("min_damping", "must be in [0, 1)");
    d->Finish();
  }

  if (auto robust = root.OptionalSection("robust")) {
    TomlSection sets = robust->Section("sets");
    for (int k = 1; sets.Has(std::to_string(k)); ++k) {
      TomlSection set = sets.Section(std::to_string(k));
      model.robust_sets.push_back({"robust.sets." + std::to_string(k), ReadOverrides(set, p)});
    }
    sets.Finish();  // a gap in the numbering (1, 2, 4) leaves "4" unread: reported here
    robust->Finish();
  }
  AcceptSensorsTable(root);  // [sensors]: io/model_sensors.h
  root.Finish();
  return model;
}

namespace {

// The factor s written for a robust set's k1_scale or L_inf_scale: from * s == to if one ulp of
// s away from to / from gets there.
double Scale(double from, double to) {
  double s = to / from;
  for (double t : {std::nextafter(s, 0.0), std::nextafter(s, INFINITY)})
    if (from * s != to && from * t == to) s = t;
  return s;
}

}  // namespace

std::string FormatTunedLcModel(const TunedLcModel& model, const std::vector<std::string>& header) {
  const TunedLcParameters& p = model.nominal;
  const bool gravity = p.restoring == TunedLcRestoring::kGravity;
  std::ostringstream os;
  os.precision(17);
  for (const auto& line : header) os << "# " << line << "\n";
  os << "system = \"tuned_lc\"\n\n";
  os << "[circuit]\nC = " << p.C << "  # capacitance, F\nR = " << p.R << "  # coil resistance, Ohm\n";
  if (gravity) os << "# E (supply amplitude at equilibrium) follows from F_e = m g, eqs 10-11\n";
  else os << "E = " << p.E << "  # supply amplitude at equilibrium E_e, V\n";
  os << "f = " << p.f << "  # supply frequency, Hz\n\n";
  os << "[inductance]  # L(x) = L_inf + k1/(x + k2), eq 5\nL_inf = " << p.inductance.L_inf
     << "  # H\nk1 = " << p.inductance.k1 << "  # H m\nk2 = " << p.inductance.k2
     << "  # m\nx_e = " << p.x_e << "  # equilibrium gap, m\n\n";
  os << "[mechanics]\nm = " << p.m << "  # suspended mass, kg\n";
  if (gravity) os << "restoring = \"gravity\"\ng = " << p.g << "  # m/s^2\n\n";
  else os << "restoring = \"spring\"\nK_s = " << p.K_s << "  # spring stiffness, N/m\n\n";
  const TunedLcGains& c = model.gains;
  os << "[controller]  # E = E_e + sign * E_c, eqs 12-14\nKp = " << c.Kp << "  # V/A^2\nT = "
     << c.T << "  # s\nn = " << c.n << "\nsign = " << c.sign << "\n";

  // [design] and robust sets: only the keys that differ from the defaults (from nominal).
  std::ostringstream keys;
  keys.precision(17);
  auto key = [&keys](const char* name, auto value, auto other, const char* unit) {
    if (value == other) return;
    keys << name << " = " << value;
    if (*unit) keys << "  # " << unit;
    keys << "\n";
  };
  const TunedLcDesignBounds& b = model.design;
  const TunedLcDesignBounds d;
  key("Kp_min", b.Kp_min, d.Kp_min, "V/A^2");
  key("Kp_max", b.Kp_max, d.Kp_max, "V/A^2");
  key("T_min", b.T_min, d.T_min, "s");
  key("T_max", b.T_max, d.T_max, "s");
  key("n_min", b.n_min, d.n_min, "");
  key("n_max", b.n_max, d.n_max, "");
  key("min_damping", b.min_damping, d.min_damping, "");
  if (b.max_gain) key("max_gain", *b.max_gain, 0.0, "K_p + n ceiling, V/A^2");
  if (!keys.str().empty()) os << "\n[design]\n" << keys.str();

  for (size_t k = 0; k < model.robust_sets.size(); ++k) {
    const TunedLcParameters& r = model.robust_sets[k].parameters;
    keys.str("");
    key("C", r.C, p.C, "F");
    key("R", r.R, p.R, "Ohm");
    if (!gravity) key("E", r.E, p.E, "V");
    key("f", r.f, p.f, "Hz");
    key("m", r.m, p.m, "kg");
    key("K_s", r.K_s, p.K_s, "N/m");
    key("x_e", r.x_e, p.x_e, "m");
    key("k1_scale", Scale(p.inductance.k1, r.inductance.k1), 1.0, "times nominal k1");
    if (p.inductance.L_inf != 0.0)
      key("L_inf_scale", Scale(p.inductance.L_inf, r.inductance.L_inf), 1.0, "times nominal L_inf");
    os << "\n[robust.sets." << k + 1 << "]\n" << keys.str();
  }
  return os.str();
}

}  // namespace maglev
