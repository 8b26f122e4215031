// The classical margins of a feedback loop broken at one point, and the goal rows a design is
// judged by (design/frequency_margins.h computes
// them; docs/ball_levitator_design.md "Margins" defines them): what a control engineer reads
// first beside the poles. Defaults are pessimistic: margins never computed say so.
#pragma once

#include <cmath>
#include <string>

namespace maglev {

struct LoopMargins {
  // Gain margins [dB]: the loop gain may rise by gain_margin_up_db or fall by
  // gain_margin_down_db before a closed-loop pole reaches the stability boundary (+inf: no such
  // gain in that direction; an open-loop unstable plant always has a finite downward margin).
  double gain_margin_db = -HUGE_VAL;  // the smaller of the two
  double gain_margin_up_db = -HUGE_VAL, gain_margin_down_db = -HUGE_VAL;
  double gain_margin_up_rad_s = NAN, gain_margin_down_rad_s = NAN;  // their phase crossovers [rad/s]
  // Phase margin [deg]: the smallest |∠L − (−180°)| over the gain crossovers |L| = 1.
  double phase_margin_deg = -HUGE_VAL;
  double crossover_rad_s = NAN;  // that crossover [rad/s]
  // Delay margin: the smallest extra loop delay τ (phase −ωτ) that puts a crossover on −1 [s],
  // and in samples of the controller (NaN for a continuous loop).
  double delay_margin_s = -HUGE_VAL, delay_margin_samples = NAN;
  double delay_crossover_rad_s = NAN;
  // Sensitivity peak Ms = max |1/(1 + L)| and where.
  double Ms = HUGE_VAL, Ms_rad_s = NAN;
  // Sensor noise to the drive: the peak of |K S| (K the controller from the sensor to the drive),
  // and where; rms: the rms drive per unit rms of white sensor noise (discrete loops only, else NaN).
  double noise_peak = HUGE_VAL, noise_peak_rad_s = NAN, noise_rms = NAN;
  std::string noise_unit;     // of noise_peak and noise_rms
  std::string break_point;    // where the loop is broken
  double max_rad_s = NAN;     // the frequencies searched: (0, max_rad_s]
  std::string problem = "not computed";  // "" when computed
};

// Goals on a loop's margins (the tuned-LC design; the ball's BallGoals has its own defaults).
// The defaults ask nothing: Ms and the noise gain unbounded, margins >= 0 (true of every stable loop).
struct LoopGoals {
  double max_Ms = HUGE_VAL;
  double min_gain_margin_db = 0.0;    // both ways
  double min_phase_margin_deg = 0.0;
  double max_noise_gain = HUGE_VAL;   // peak gain from sensor noise to the drive
  bool Any() const {
    return std::isfinite(max_Ms) || min_gain_margin_db > 0.0 || min_phase_margin_deg > 0.0 || std::isfinite(max_noise_gain);
  }
};

// One goal of a design and how the design meets it: the bound asked, the value the linear
// model predicts and the value measured in the nonlinear loop (NaN: not measured).
struct GoalCheck {
  std::string name;   // e.g. "overshoot", "Ms", "gain_margin", "phase_margin", "noise_gain"
  std::string unit;   // of bound, predicted and measured ("" for a ratio)
  std::string sense;  // "max": value <= bound; "min": value >= bound; "match": |measured − predicted| <= bound; "": reported only
  double bound = NAN;
  double predicted = NAN, measured = NAN;
  bool passes = false;  // the measured value (the predicted where nothing is measured) meets the bound
};

// Whether `value` meets the goal's bound (a "match" compares measured and predicted).
inline bool MeetsGoal(const GoalCheck& g, double value) {
  if (g.sense == "max") return value <= g.bound;
  if (g.sense == "min") return value >= g.bound;
  if (g.sense == "match") return std::fabs(g.measured - g.predicted) <= g.bound;
  return true;
}
// Sets `passes` from the measured value, or the predicted one where nothing was measured.
inline void JudgeGoal(GoalCheck* g) { g->passes = MeetsGoal(*g, std::isnan(g->measured) ? g->predicted : g->measured); }

}  // namespace maglev
