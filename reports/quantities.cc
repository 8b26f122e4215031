#include "reports/quantities.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace maglev::reports {
namespace {

class Collector {
 public:
  explicit Collector(std::string label) : label_(std::move(label)) {}

  // Non-finite values are the nulls of the results file.
  void Add(const std::string& name, std::optional<double> value, const std::string& unit) {
    if (value && !std::isfinite(*value)) value.reset();
    out_.push_back({label_ + ":" + name, value, unit});
  }
  void AddFlag(const std::string& name, bool value) { Add(name, value ? 1.0 : 0.0, "bool"); }
  std::vector<Quantity> Take() { return std::move(out_); }

 private:
  std::string label_;
  std::vector<Quantity> out_;
};

std::string Number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void FitQuantities(const FitReport& f, const FitSections& sections, Collector& c) {
  for (const FitParameter& p : f.parameters) {
    if (p.fixed) continue;  // an input, not a result
    c.Add(p.name, p.value, p.unit);
    c.Add(p.name + ".std_error", p.std_error, p.unit);
  }
  for (const DerivedQuantity& d : f.derived) {
    c.Add(d.name, d.value, d.unit);
    c.Add(d.name + ".std_error", d.std_error, d.unit);
  }
  if (sections.statistics) {
    c.Add("final_cost", f.final_cost, "");
    c.Add("residual_variance", f.residual_variance, "");
    for (const ChannelStatistics& ch : f.channels) {
      const std::string prefix =
          "channel[" + std::filesystem::path(ch.source).filename().string() + ":" + ch.channel + "].";
      c.Add(prefix + "rms_residual", ch.rms_residual, ch.unit);
      c.Add(prefix + "relative_l2", ch.relative_l2, "");
    }
  }
  if (sections.termination) c.AddFlag("converged", f.converged);
  // Profile likelihoods: how far each likelihood-ratio end lies from the estimate (null: open).
  for (const ParameterProfile& p : f.profiles.parameters) {
    const std::string prefix = "profile." + p.name + ".";
    c.Add(prefix + "below", p.lower.end ? std::optional<double>(p.value - *p.lower.end) : std::nullopt, p.unit);
    c.Add(prefix + "above", p.upper.end ? std::optional<double>(*p.upper.end - p.value) : std::nullopt, p.unit);
    c.AddFlag(prefix + "identifiable", p.verdict == "identifiable");
  }
}

// `abscissa` is the loop's recorded spectral abscissa (for a design: the worst over the sets).
void RootsQuantities(const std::string& prefix, double abscissa, const TunedLcModes& m, Collector& c) {
  c.Add(prefix + "spectral_abscissa", abscissa, "1/s");
  c.AddFlag(prefix + "stable", m.spectral_abscissa < 0.0);
  c.Add(prefix + "min_slow_damping", m.min_slow_damping, "");
  if (m.dominant_pair) {
    const std::complex<double> r = *m.dominant_pair;
    c.Add(prefix + "dominant_pair.re", r.real(), "1/s");
    c.Add(prefix + "dominant_pair.frequency_hz", r.imag() / (2.0 * M_PI), "Hz");
    c.Add(prefix + "dominant_pair.damping_ratio", -r.real() / std::abs(r), "");
  }
}

void DesignQuantities(const DesignResult& d, Collector& c) {
  for (const SignDesign& s : d.search.by_sign) {
    const std::string prefix = std::string("sign") + (s.sign > 0 ? "+" : "") + std::to_string(s.sign) + ".";
    c.AddFlag(prefix + "feasible", s.feasible);
    c.Add(prefix + "Kp", s.gains.Kp, "V/A^2");
    c.Add(prefix + "T", s.gains.T, "s");
    c.Add(prefix + "n", s.gains.n, "");
    c.Add(prefix + "nominal_spectral_abscissa", s.modes.spectral_abscissa, "1/s");
    c.Add(prefix + "worst_min_slow_damping", s.min_slow_damping, "");
    RootsQuantities(prefix, s.spectral_abscissa, s.modes, c);
  }
  RootsQuantities("nominal_gains.", d.nominal_modes.spectral_abscissa, d.nominal_modes, c);
  if (d.verify) {
    const Verification& v = *d.verify;
    c.Add("verify.predicted_decay_rate", v.predicted_rate, "1/s");
    c.Add("verify.predicted_frequency_hz", v.predicted_omega / (2.0 * M_PI), "Hz");
    c.Add("verify.measured_decay_rate", v.measured.rate, "1/s");
    c.Add("verify.measured_frequency_hz", v.measured.omega / (2.0 * M_PI), "Hz");
    c.AddFlag("verify.decays", v.decays);
  }
}

// The ball design's worst case over the parameter sets, its gains and prefilter, its margins, the
// worst overshoot of the experiment's steps and the verification run's overshoot and decay.
void BallDesignQuantities(const BallDesignResult& d, Collector& c) {
  c.AddFlag("feasible", d.feasible);
  c.Add("worst_spectral_radius", d.worst_radius, "");
  c.Add("worst_damping", d.worst_damping, "");
  c.Add("gains.Kp", d.gains.Kp, "V/m");
  c.Add("gains.Ki", d.gains.Ki, "V/(m s)");
  c.Add("gains.Kd", d.gains.Kd, "V s/m");
  c.Add("gains.Tr", d.gains.Tr, "s");
  c.Add("worst_step_overshoot", d.worst_overshoot, "");
  c.Add("worst_margins.Ms", d.worst_margins.Ms, "");
  c.Add("worst_margins.gain_margin_up_db", d.worst_margins.gain_margin_up_db, "dB");
  c.Add("worst_margins.gain_margin_down_db", d.worst_margins.gain_margin_down_db, "dB");
  c.Add("worst_margins.phase_margin_deg", d.worst_margins.phase_margin_deg, "deg");
  c.Add("worst_margins.noise_peak", d.worst_margins.noise_peak, d.worst_margins.noise_unit);
  if (d.verify) {
    const BallVerification& v = *d.verify;
    c.Add("verify.overshoot", v.overshoot, "");
    c.Add("verify.measured_decay_per_sample", v.measured_decay, "");
    c.Add("verify.predicted_decay_per_sample", v.predicted_decay, "");
    c.AddFlag("verify.passes", v.passes);
  }
}

void EquilibriumQuantities(const RingEquilibriumResult& r, Collector& c) {
  for (const RingEquilibrium& e : r.equilibria) {
    const std::string prefix = "V_rms=" + Number(e.V_rms) + ".";
    c.Add(prefix + "z0_perturbation", e.z0_perturbation, "m");
    c.Add(prefix + "z0_periodic", e.z0_periodic, "m");
    c.Add(prefix + "i1_rms", e.i1_rms, "A");
    c.Add(prefix + "i2_rms", e.i2_rms, "A");
    c.Add(prefix + "i1_rms_exact", e.i1_rms_exact, "A");
    c.Add(prefix + "i2_rms_exact", e.i2_rms_exact, "A");
    c.Add(prefix + "mean_force", e.mean_force, "N");
    c.Add(prefix + "mean_force_exact", e.mean_force_exact, "N");
    c.Add(prefix + "ripple_amplitude", e.ripple_amplitude, "m");
  }
}

// Each candidate's predicted σ̂ of every parameter (not-determined ones null) and its D score.
void PlanQuantities(const PlanResult& r, Collector& c) {
  for (const PlannedCandidate& k : r.candidates) {
    c.Add(k.name + ".d_score", k.d_score, "");
    for (const PlannedParameter& p : k.parameters) c.Add(k.name + "." + p.name + ".std_error", p.std_error, p.unit);
  }
}

}  // namespace

std::vector<Quantity> ExtractQuantities(const ResultFile& r) {
  Collector c(r.label);
  const ResultsDocument& d = r.doc;
  switch (r.kind) {
    case ResultKind::kRingEquilibrium: EquilibriumQuantities(d.ring_equilibrium, c); break;
    case ResultKind::kLcStatic:
      for (const StaticStateMember& m : StaticStateMembers()) c.Add(m.name, d.lc_static.state.*m.field, m.unit);
      break;
    case ResultKind::kRoots: RootsQuantities("", d.roots.modes.spectral_abscissa, d.roots.modes, c); break;
    case ResultKind::kDesign: DesignQuantities(d.design, c); break;
    case ResultKind::kBallDesign: BallDesignQuantities(d.ball_design, c); break;
    case ResultKind::kPlan: PlanQuantities(d.plan, c); break;
    case ResultKind::kFitExponential:
    case ResultKind::kFitSemiEmpirical:
    case ResultKind::kFitInductanceGap:
    case ResultKind::kIdentify:
    case ResultKind::kFit: FitQuantities(d.fit, d.fit_sections, c); break;
  }
  return c.Take();
}

}  // namespace maglev::reports
