// Dynamic equilibrium of the jumping ring under a sinusoidal supply (seed 000, §4 and §5.3).
//  * perturbation: the paper's first order in M — eq 44 (force balance), eqs 47–49 (waveforms),
//    eqs 54–56 (mean force, RMS currents), with the corrections derived in docs/ring_equilibrium.md;
//  * periodic: the exact periodic steady state of the coupled circuit at a fixed height, without
//    truncating in M (derived in docs/ring_equilibrium.md), and the 2ω height ripple it drives.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "ring/ring_model.h"

namespace maglev {

// Complex peak amplitudes of the currents at a fixed height z for supply amplitude V (peak):
//   Z1 I1 + jωM I2 = V,  jωM I1 + Z2 I2 = 0  ⇒  I1 = V Z2 / (Z1 Z2 + ω²M²), I2 = −jωM I1 / Z2.
struct RingPhasors {
  std::complex<double> I1, I2;  // A (peak)
};
RingPhasors FixedHeightPhasors(const RingModel& model, double z, std::complex<double> V);

// Mean lifting force over a period, N (positive up), at height z and RMS voltage V_rms:
//   exact:        ½ M'(z) Re{I1 I2*}
//   perturbation: −ω² l2 M M' |V|² / (2 |Z1|² |Z2|²)  (eq 54 without the paper's stray 1/m)
double MeanForceExact(const RingModel& model, double z, double V_rms);
double MeanForcePerturbation(const RingModel& model, double z, double V_rms);

struct RingEquilibrium {
  double V_rms = 0.0;   // V
  double weight = 0.0;  // m g, N
  // Heights (m) where the mean force equals the weight and decreases with height (stable).
  // Empty when the voltage cannot lift the ring; `*_note` then says why.
  std::optional<double> z0_perturbation, z0_periodic;
  std::string perturbation_note, periodic_note;
  // RMS currents, A: eqs 55–56 at z0_perturbation, exact at z0_periodic (both at z = 0 when
  // the ring cannot be lifted and rests on the coil).
  double i1_rms = 0.0, i2_rms = 0.0, i1_rms_exact = 0.0, i2_rms_exact = 0.0;
  double mean_force = 0.0, mean_force_exact = 0.0;  // N, at the respective heights
  double ripple_amplitude = 0.0;  // m, peak of the 2ω height ripple at z0_periodic
};

RingEquilibrium SolveRingEquilibrium(const RingModel& model, double V_rms);

// One supply period of both solutions, sampled at `samples` points: columns
// t, v, i1_perturbation, i2_perturbation, z_perturbation, i1_exact, i2_exact, z_exact.
struct RingWaveforms {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};
RingWaveforms EquilibriumWaveforms(const RingModel& model, const RingEquilibrium& eq,
                                   int samples = 200);

}  // namespace maglev
