#include "results/results_text.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace maglev {

std::string Summary(const RingEquilibrium& eq) {
  std::ostringstream os;
  os.precision(6);
  os << "V_rms = " << eq.V_rms << " V (weight " << eq.weight << " N)\n";
  auto height = [&](const char* label, const std::optional<double>& z, const std::string& note) {
    os << "  " << label;
    if (z) os << *z << " m\n";
    else os << "none: " << note << "\n";
  };
  height("z0 perturbation (eq 44): ", eq.z0_perturbation, eq.perturbation_note);
  height("z0 periodic (exact):     ", eq.z0_periodic, eq.periodic_note);
  os << "  i1_rms " << eq.i1_rms << " A (eq 55), exact " << eq.i1_rms_exact << " A\n"
     << "  i2_rms " << eq.i2_rms << " A (eq 56), exact " << eq.i2_rms_exact << " A\n"
     << "  mean force " << eq.mean_force << " N (eq 54), exact " << eq.mean_force_exact << " N\n";
  if (eq.z0_periodic) os << "  height ripple (2f) amplitude " << eq.ripple_amplitude << " m\n";
  return os.str();
}

std::string Summary(const TunedLcStaticResult& r, bool spring) {
  const TunedLcStatic& s = r.state;
  std::ostringstream os;
  os << std::setprecision(6) << "tuned-LC static state (eqs 7-11), " << r.model << "\n"
     << "  A_e = " << s.A_e << " A   (coefficient of sin wt)\n"
     << "  B_e = " << s.B_e << " A   (coefficient of cos wt)\n"
     << "  rho = " << s.rho << " ohm (1/(C w) - L_e w)\n"
     << "  F_e = " << s.F_e << " N   (mean attraction)\n";
  if (spring) os << "  x_0 = " << s.x_0 << " m   (gap at which the leaf spring is relaxed)\n";
  return os.str();
}

std::string Summary(const RootsResult& r) {
  const TunedLcModes& modes = r.modes;
  std::ostringstream os;
  os << std::setprecision(6);
  if (r.gains) {
    os << "closed loop, Kp = " << r.gains->Kp << " V/A^2, T = " << r.gains->T << " s, n = " << r.gains->n
       << ", sign = " << r.gains->sign << "\n";
  } else {
    os << "uncontrolled (E_c = 0)\n";
  }
  os << "roots [1/s] (true modes):\n";
  for (const auto& z : modes.true_roots)
    os << "  " << z.real() << " " << std::showpos << z.imag() << std::noshowpos << "i\n";
  for (const auto& z : modes.spurious_roots)
    os << "spurious root " << z.real() << " (the zero -1/T of 1 + T s multiplied in by eq 20)\n";
  os << "spectral abscissa " << modes.spectral_abscissa << " 1/s: "
     << (modes.spectral_abscissa < 0.0 ? "stable" : "UNSTABLE") << "\n";
  if (modes.dominant_pair) {
    const auto z = *modes.dominant_pair;
    os << "dominant pair " << z.imag() / (2.0 * M_PI) << " Hz, damping ratio " << -z.real() / std::abs(z) << "\n";
  }
  return os.str();
}

std::string Summary(const DesignResult& r) {
  const GainDesignResult& s = r.search;
  std::ostringstream os;
  os << std::setprecision(6);
  for (size_t k = 0; k < s.by_sign.size(); ++k) {
    const SignDesign& d = s.by_sign[k];
    const bool stable = d.spectral_abscissa < 0.0;
    os << "sign " << std::showpos << d.sign << std::noshowpos
       << (d.sign == r.model_sign ? " (the model file's)" : "") << ": "
       << (d.feasible ? "stabilising" : stable ? "stabilising, but misses a goal" : "NOT stabilising")
       << (k == s.best && s.by_sign.size() > 1 ? " (chosen)" : "") << ", Kp = " << d.gains.Kp
       << " V/A^2, T = " << d.gains.T << " s, n = " << d.gains.n << ", spectral abscissa "
       << d.spectral_abscissa << " 1/s"
       << (s.parameter_sets > 1 ? " (worst of " + std::to_string(s.parameter_sets) + " sets)" : "") << "\n";
    if (stable) os << "  " << MarginsLine(s.parameter_sets > 1 ? d.worst_margins : d.margins) << "\n";
  }
  if (s.by_sign.size() > 1 && r.model_sign != 0) {
    const SignDesign& b = s.by_sign[s.best];
    if (b.sign != r.model_sign && b.feasible)
      os << "the model file's sign " << std::showpos << r.model_sign << " does not stabilise; sign " << b.sign
         << std::noshowpos << " does (set [controller] sign = " << b.sign << " to use it)\n";
  }
  if (!r.checks.empty()) os << "goals of the chosen sign (margins of the loop broken at the "
                            << s.by_sign[s.best].margins.break_point << "):\n" << GoalTable(r.checks);
  if (r.verify)
    os << "verify: dominant pair predicted Re s = " << r.verify->predicted_rate << " 1/s, measured "
       << r.verify->measured.rate << " 1/s in the nonlinear run\n";
  return os.str();
}

std::string FormatGoalValue(const GoalCheck& g, double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(4);
  if (g.name == "overshoot") os << 100.0 * v << " %";
  else os << v << (g.unit.empty() ? "" : " " + g.unit);
  return os.str();
}

std::string GoalTable(const std::vector<GoalCheck>& rows) {
  std::ostringstream os;
  auto cell = [&](const std::string& s, size_t w) { os << s << std::string(s.size() < w ? w - s.size() : 1, ' '); };
  cell("  goal", 18), cell("asked", 16), cell("predicted", 14), cell("measured", 14);
  os << "\n";
  for (const GoalCheck& g : rows) {
    std::string asked = "-";
    if (g.sense == "max") asked = "<= " + FormatGoalValue(g, g.bound);
    else if (g.sense == "min") asked = ">= " + FormatGoalValue(g, g.bound);
    else if (g.sense == "match") asked = "within " + FormatGoalValue(g, g.bound);
    cell("  " + g.name, 18), cell(asked, 16), cell(FormatGoalValue(g, g.predicted), 14),
        cell(FormatGoalValue(g, g.measured), 14);
    os << (g.sense.empty() ? "" : g.passes ? "pass" : "FAIL") << "\n";
  }
  return os.str();
}

std::string MarginsLine(const LoopMargins& m) {
  std::ostringstream os;
  os.precision(4);
  if (!m.problem.empty()) return "margins: " + m.problem;
  auto num = [&](double v, const char* unit) {
    std::ostringstream o;
    o.precision(4);
    if (std::isinf(v)) o << "none";
    else o << v << unit;
    return o.str();
  };
  os << "gain margin +" << num(m.gain_margin_up_db, " dB") << " / -" << num(m.gain_margin_down_db, " dB")
     << ", phase margin " << num(m.phase_margin_deg, " deg") << " at " << m.crossover_rad_s << " rad/s, delay margin "
     << num(m.delay_margin_s, " s");
  if (!std::isnan(m.delay_margin_samples) && std::isfinite(m.delay_margin_samples))
    os << " (" << m.delay_margin_samples << " samples)";
  os << ", Ms " << m.Ms << " at " << m.Ms_rad_s << " rad/s, noise gain " << m.noise_peak << " " << m.noise_unit;
  if (!std::isnan(m.noise_rms)) os << " (rms " << m.noise_rms << " " << m.noise_unit << ")";
  return os.str();
}

std::string Summary(const BallDesignResult& r) {
  std::ostringstream os;
  os.precision(6);
  auto gains = [&](const BallGains& g) {
    os << "Kp = " << g.Kp << " V/m, Ki = " << g.Ki << " V/(m s), Kd = " << g.Kd << " V s/m (Tf = " << g.Tf << " s)";
    if (g.Tr > 0.0) os << ", reference prefilter Tr = " << g.Tr << " s";
  };
  auto poles = [&](const BallPoleSummary& p, double worst) {
    os << "  spectral radius " << p.spectral_radius;
    if (r.parameter_sets > 1) os << " (worst over " << r.parameter_sets << " sets " << worst << ")";
    os << ", min damping " << p.min_damping << ", dominant |s| " << p.dominant_abs_s << " rad/s\n";
  };
  os << "ball_levitator design at r = " << r.operating_gap << " m, Ts = " << r.Ts
     << " s: the smallest worst spectral radius subject to the goals below; margins of the loop broken at the "
     << r.margins.break_point << "\n";
  os << "model file gains: ";
  gains(r.model_gains);
  os << "\n";
  poles(r.model_poles, r.model_worst_radius);
  os << "  " << MarginsLine(r.model_margins) << "\n";
  os << "designed gains:   ";
  gains(r.gains);
  os << "\n";
  poles(r.poles, r.worst_radius);
  os << "  " << MarginsLine(r.margins) << "\n";
  if (r.parameter_sets > 1) os << "  worst over the sets: " << MarginsLine(r.worst_margins) << "\n";
  for (const BallStepCheck& k : r.steps) {
    os << "  step " << k.r_from << " -> " << k.r_to << " m: overshoot " << 100.0 * k.overshoot << " % (predicted "
       << 100.0 * k.predicted.overshoot << " %), u in [" << k.u_min << ", " << k.u_max << "] V, peak |K_a u| "
       << k.peak_drive << (k.within_limits ? " (within limits)" : " (SATURATES)");
    if (!k.problem.empty()) os << ": " << k.problem;
    os << "\n";
  }
  if (r.tightenings > 0)
    os << "  (the nonlinear steps sent the search back " << r.tightenings << " time(s); linear overshoot held at "
       << 100.0 * r.overshoot_target << " %)\n";
  os << "goals at the design (predicted: the linear loop, worst over the sets; measured: the nonlinear steps):\n"
     << GoalTable(r.checks);
  if (r.verify) {
    const BallVerification& v = *r.verify;
    os << "verify (every step in the nonlinear loop, its frequency response measured with small sinusoids): "
       << (v.passes ? "pass" : "FAIL") << "\n";
    os << GoalTable(v.checks);
    os << "  error envelope decay per sample: measured " << v.measured_decay << " (" << v.fit_samples
       << " samples, unquantised), predicted dominant |z| " << v.predicted_decay << "\n";
  }
  os << r.evaluations << " evaluations, " << r.seconds << " s";
  if (!r.failure.empty()) os << "; FAILED: " << r.failure;
  os << "\n";
  return os.str();
}

}  // namespace maglev
