// Classical margins of a SISO feedback loop from its frequency response (both rigs;
// docs/ball_levitator_design.md "Margins", docs/tuned_lc.md section 8): the gain margins up and
// down, the phase and delay margins, the sensitivity peak Ms and the peak gain from sensor noise
// to the drive. The loop L is in the negative-feedback convention (the closed loop's poles are
// the zeros of 1 + L). Crossings are found on a logarithmic grid and refined (regula falsi to
// 1e-10 relative in ω); peaks by a golden-section search in log ω around the grid's largest value.
#pragma once

#include <complex>
#include <functional>
#include <vector>

#include "results/loop_margins.h"

namespace maglev::design {

struct LoopResponse {
  std::vector<double> omega;                 // grid [rad/s], ascending, > 0
  std::vector<std::complex<double>> L, K;    // the loop and the sensor-to-drive controller on it
  // L and K at any ω in [0, omega.back()] (ω = 0: the dc value, which may be infinite).
  std::function<void(double omega, std::complex<double>* L, std::complex<double>* K)> at;
  double Ts = 0.0;  // > 0: a sampled loop, omega.back() = π/Ts (where L is real); 0: continuous
};

// `count` frequencies log-spaced over [lo, hi] (the last exactly hi).
std::vector<double> LogGrid(double lo, double hi, int count);

// Fills every number of `m` (its break_point and noise_unit are the caller's) for a loop whose
// closed loop at gain 1 is stable; for an unstable one only `problem`.
void ComputeMargins(const LoopResponse& loop, bool closed_loop_stable, LoopMargins* m);

// Field by field the worst of several loops' margins (the frequencies of the member that sets
// each): a robust design's worst member. A member with a problem is returned as it is.
LoopMargins WorstMargins(const std::vector<LoopMargins>& all);

// The relative violation of `goals` by `m`, summed (0: all met), each goal held `slack` inside
// (a fraction of Ms and the noise gain; 0.05 dB of the gain margin and 0.2° of the phase
// margin per unit of slack/2e-3), so that a measurement agreeing to ~1e-4 is not decided by rounding.
double MarginViolation(const LoopMargins& m, const LoopGoals& goals, double slack);

}  // namespace maglev::design
