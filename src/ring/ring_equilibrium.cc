#include "ring/ring_equilibrium.h"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <functional>
#include <sstream>

#include "common/errors.h"

namespace maglev {
namespace {

using cd = std::complex<double>;
constexpr cd kJ{0.0, 1.0};

cd Z1(const RingModel& m) { return {m.parameters[kR1], m.omega() * m.parameters[kL1]}; }
cd Z2(const RingModel& m) { return {m.parameters[kR2], m.omega() * m.parameters[kL2]}; }

MzValue<double> Mz(const RingModel& m, double z) {
  return EvaluateMz(m.mutual_inductance, m.parameters, m.omega(), z);
}

cd SupplyPhasor(const RingModel& m, double V_rms) {
  return std::polar(std::sqrt(2.0) * V_rms, m.supply.phase);
}

// The stable equilibrium of `force(z) = weight`: the lowest height where force − weight changes
// sign from + to −, bracketed on a scan and refined with TOMS 748. Empty (with `note`) if none.
std::optional<double> SolveHeight(const RingModel& model, const std::function<double(double)>& force,
                                  double weight, std::string* note) {
  const MzModel& mz = model.mutual_inductance;
  const double z_lo = std::max(0.0, mz.z_min());
  const auto excess = [&](double z) { return force(z) - weight; };
  std::ostringstream os;
  os.precision(6);
  if (excess(z_lo) <= 0.0) {
    os << "cannot lift the ring: the mean force at z = " << z_lo << " m is " << force(z_lo)
       << " N, below the weight " << weight << " N";
  }
  double z_hi = mz.z_max();
  if (!std::isfinite(z_hi)) {  // closed-form M(z) → 0: extend until the force is below weight
    z_hi = 0.05;
    while (excess(z_hi) > 0.0 && z_hi < 1e3) z_hi *= 2.0;
  }
  constexpr int kScan = 400;
  double a = z_lo, fa = excess(z_lo);
  for (int k = 1; k <= kScan; ++k) {
    const double b = z_lo + (z_hi - z_lo) * k / kScan;
    const double fb = excess(b);
    if (fa > 0.0 && fb <= 0.0) {
      boost::uintmax_t iterations = 200;
      const auto tol = boost::math::tools::eps_tolerance<double>(50);
      const auto [lo, hi] = boost::math::tools::toms748_solve(excess, a, b, fa, fb, tol, iterations);
      return 0.5 * (lo + hi);
    }
    a = b;
    fa = fb;
  }
  if (os.str().empty())
    os << "no height in [" << z_lo << ", " << z_hi
       << "] m where the mean force falls through the weight (the ring leaves the modelled range)";
  *note = os.str();
  return std::nullopt;
}

}  // namespace

RingPhasors FixedHeightPhasors(const RingModel& model, double z, cd V) {
  const double w = model.omega();
  const double M = Mz(model, z).M;
  const cd z1 = Z1(model), z2 = Z2(model);
  const cd I1 = V * z2 / (z1 * z2 + w * w * M * M);
  return {I1, -kJ * w * M * I1 / z2};
}

double MeanForceExact(const RingModel& model, double z, double V_rms) {
  const RingPhasors ph = FixedHeightPhasors(model, z, SupplyPhasor(model, V_rms));
  return 0.5 * Mz(model, z).dM * std::real(ph.I1 * std::conj(ph.I2));
}

double MeanForcePerturbation(const RingModel& model, double z, double V_rms) {
  const double w = model.omega();
  const MzValue<double> m = Mz(model, z);
  const double v2 = 2.0 * V_rms * V_rms;  // |V|², peak amplitude squared
  return -w * w * model.parameters[kL2] * m.M * m.dM * v2 /
         (2.0 * std::norm(Z1(model)) * std::norm(Z2(model)));
}

RingEquilibrium SolveRingEquilibrium(const RingModel& model, double V_rms) {
  if (!(V_rms >= 0.0)) throw InputError("V_rms must be >= 0");
  const RingParameters<double>& p = model.parameters;
  const double w = model.omega();
  RingEquilibrium eq;
  eq.V_rms = V_rms;
  eq.weight = p[kMass] * p[kGravity];
  eq.z0_perturbation = SolveHeight(
      model, [&](double z) { return MeanForcePerturbation(model, z, V_rms); }, eq.weight,
      &eq.perturbation_note);
  eq.z0_periodic = SolveHeight(
      model, [&](double z) { return MeanForceExact(model, z, V_rms); }, eq.weight,
      &eq.periodic_note);

  const double rest = std::max(0.0, model.mutual_inductance.z_min());
  // Eqs 55–56 (56 with the factor ω its printed form lacks; docs/ring_equilibrium.md).
  const double zp = eq.z0_perturbation.value_or(rest);
  const double Mp = Mz(model, zp).M;
  const double z1sq = std::norm(Z1(model)), z2sq = std::norm(Z2(model));
  eq.i1_rms = V_rms / std::sqrt(z1sq) *
              (1.0 - w * w * Mp * Mp * (p[kR1] * p[kR2] - w * w * p[kL1] * p[kL2]) / (z1sq * z2sq));
  eq.i2_rms = w * Mp * V_rms / std::sqrt(z1sq * z2sq);
  eq.mean_force = MeanForcePerturbation(model, zp, V_rms);

  const double ze = eq.z0_periodic.value_or(rest);
  const RingPhasors ph = FixedHeightPhasors(model, ze, SupplyPhasor(model, V_rms));
  eq.i1_rms_exact = std::abs(ph.I1) / std::sqrt(2.0);
  eq.i2_rms_exact = std::abs(ph.I2) / std::sqrt(2.0);
  eq.mean_force_exact = MeanForceExact(model, ze, V_rms);
  if (eq.z0_periodic) {
    // m z̈ + β ż = ½ M' Re{I1 I2 e^(2jωt)}  ⇒  z_ripple = Re{R e^(2jωt)},
    // R = ½ M' I1 I2 / (2jω (β + 2jωm)).
    const cd R = 0.5 * Mz(model, ze).dM * ph.I1 * ph.I2 /
                 (2.0 * kJ * w * (p[kBeta] + 2.0 * kJ * w * p[kMass]));
    eq.ripple_amplitude = std::abs(R);
  }
  return eq;
}

RingWaveforms EquilibriumWaveforms(const RingModel& model, const RingEquilibrium& eq,
                                   int samples) {
  const RingParameters<double>& p = model.parameters;
  const double w = model.omega();
  const cd V = SupplyPhasor(model, eq.V_rms);
  const cd z1 = Z1(model), z2 = Z2(model);
  const double rest = std::max(0.0, model.mutual_inductance.z_min());
  const double zp = eq.z0_perturbation.value_or(rest);
  const MzValue<double> mp = Mz(model, zp);
  const double ze = eq.z0_periodic.value_or(rest);
  const MzValue<double> me = Mz(model, ze);
  const RingPhasors ph = FixedHeightPhasors(model, ze, V);
  const cd mech = p[kBeta] + 2.0 * kJ * w * p[kMass];
  RingWaveforms out;
  out.names = {"t", "v", "i1_perturbation", "i2_perturbation", "z_perturbation",
               "i1_exact", "i2_exact", "z_exact"};
  out.columns.assign(out.names.size(), {});
  const double period = 2.0 * M_PI / w;
  for (int k = 0; k < samples; ++k) {
    const double t = period * k / (samples - 1);
    const cd e1 = std::exp(kJ * w * t), e2 = e1 * e1;
    const double i1p = std::real(V * e1 / z1 * (1.0 - w * w * mp.M * mp.M / (z1 * z2)));  // (47)
    const double i2p = std::imag(w * mp.M * V * e1 / (z1 * z2));                          // (48)
    const double zpt = eq.z0_perturbation
                           ? zp - 0.25 * mp.M * mp.dM * std::real(V * V * e2 / (z1 * z1 * z2 * mech))
                           : zp;  // (49)
    const double zet = eq.z0_periodic
                           ? ze + std::real(0.5 * me.dM * ph.I1 * ph.I2 / (2.0 * kJ * w * mech) * e2)
                           : ze;
    const double values[] = {t, model.supply.Voltage(t), i1p, i2p, zpt,
                             std::real(ph.I1 * e1), std::real(ph.I2 * e1), zet};
    for (size_t c = 0; c < out.columns.size(); ++c) out.columns[c].push_back(values[c]);
  }
  return out;
}

}  // namespace maglev
