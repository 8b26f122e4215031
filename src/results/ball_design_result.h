// The result of `maglev design` on a ball_levitator model (docs/ball_levitator_design.md): the
// designed PID gains, the goals they were searched under, the discrete closed-loop poles and the
// classical margins they give, the linear prediction and the nonlinear run of every reference
// step, and the verification run. Defaults are pessimistic: a result that was never filled in
// says so.
#pragma once

#include <cmath>
#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "results/loop_margins.h"

namespace maglev {

struct BallGains {
  double Kp = 0.0, Ki = 0.0, Kd = 0.0;  // [V/m], [V/(m s)], [V s/m]
  double Tf = 0.0;                      // derivative filter [s] (fixed from the model file)
  double Tr = 0.0;                      // reference prefilter [s] (0: none; ball_model.h)
};

// The goals the search holds (each overridable on the command line). The drive's limits hold
// always: the DAC output off u_min and u_max and |K_a u| below the amplifier's limit.
struct BallGoals {
  double max_overshoot = 0.25;          // the gap's overshoot in each experiment step, / |step|
  double max_Ms = 2.0;                  // sensitivity peak max |1/(1 + L)| (6 dB)
  double min_gain_margin_db = 6.0;      // both ways: the loop gain may rise and fall by this
  double min_phase_margin_deg = 30.0;
  double max_noise_gain = HUGE_VAL;     // peak |K S| from ADC noise to u [V/V] (HUGE_VAL: none)
  double min_damping = 0.0;             // ζ of every pole with |z| >= origin radius (0: none)
  double bandwidth_fraction = HUGE_VAL; // dominant |s| <= this × π/Ts (HUGE_VAL: none)
};

// The closed loop's discrete poles of one parameter set at the operating gap.
struct BallPoleSummary {
  double spectral_radius = HUGE_VAL;  // max |z|
  double min_damping = -1.0;          // min ζ = −Re s/|s|, s = ln z / Ts, over |z| >= origin radius
  double dominant_abs_s = HUGE_VAL;   // |s| of the pole of largest |z| [rad/s]
  std::complex<double> dominant;      // that pole, z
  std::vector<std::complex<double>> poles;  // all of them (the nominal set only)
  std::string problem = "not computed";     // "" if the linearisation exists
};

// The linear closed loop's prediction of a reference step (linearised at the step's new level).
struct BallStepPrediction {
  double overshoot = HUGE_VAL;       // max excursion of the gap past its new rest, / |step|
  double settling_time = HUGE_VAL;   // last time |x − x_final| > 2 % of |step| after the step [s]
  double u_min = HUGE_VAL, u_max = -HUGE_VAL;  // extremes of the controller output [V]
  double peak_drive = HUGE_VAL;      // max |K_a u|
};

// The nonlinear sampled-data loop (SimulateBallLoop, ADC/DAC quantised) through one reference
// step from rest, whether the controller output stayed off its limits, and the linear prediction.
struct BallStepCheck {
  double r_from = 0.0, r_to = 0.0;   // [m]
  double t_step = 0.0, window = 0.0; // step instant and simulated time after it [s]
  double u_min = 0.0, u_max = 0.0;   // extremes of the DAC output over the run [V]
  double peak_drive = 0.0;           // max |K_a u|, the amplifier's command [V or A]
  bool within_limits = false;        // u_min < u < u_max (by more than one DAC step) and |K_a u| < limit
  double overshoot = HUGE_VAL;       // of the run, as BallStepPrediction's
  double settling_time = HUGE_VAL;   // of the run [s]
  BallStepPrediction predicted;
  std::string problem = "not simulated";  // "" if the run completed
};

// The verification run (--verify): every reference step of the experiment simulated with
// quantisation for the transient figures (the first also without it, for the measured decay
// of the error envelope), the loop's frequency response measured at its critical frequencies
// with small sinusoids, and a row per goal.
struct BallVerification {
  BallStepCheck step;                // the first step (also in `steps`)
  std::vector<BallStepCheck> steps;  // every step, long enough to settle
  double overshoot = HUGE_VAL;       // worst over the steps, / |step|
  double settling_time = HUGE_VAL;   // worst over the steps [s]
  double measured_decay = HUGE_VAL;  // decay per sample of the error envelope (unquantised first step)
  double predicted_decay = HUGE_VAL; // dominant |z| of the design at the first step's new level
  int fit_samples = 0;               // samples the decay was fitted over
  double decay_tolerance = 0.0;      // |measured − predicted| allowed
  LoopMargins measured_margins;      // from the measured L at the predicted critical frequencies
  std::vector<GoalCheck> checks;     // a row per goal: asked, predicted, measured
  bool passes = false;               // every goal's row passes
};

struct BallDesignResult {
  std::string command, model;
  std::vector<std::string> inputs;
  uint64_t seed = 1;
  BallGoals goals;                  // as asked
  double origin_radius = 0.0, bandwidth_limit = HUGE_VAL;  // [rad/s] (HUGE_VAL: no bandwidth goal)
  double overshoot_target = HUGE_VAL;  // the linear overshoot the search held (below the goal after tightening)
  int tightenings = 0;                 // how often the nonlinear steps sent the search back
  double worst_overshoot = HUGE_VAL;   // of the design in the experiment's steps, nonlinear (nominal set)
  double predicted_overshoot = HUGE_VAL;  // the same, linear prediction
  double operating_gap = 0.0;  // r at which the loop is linearised [m]
  double Ts = 0.0;
  BallGains model_gains, gains;   // the model file's; the design's
  BallPoleSummary model_poles;    // the model file's gains, nominal set
  BallPoleSummary poles;          // the design, nominal set
  LoopMargins model_margins;      // the model file's gains, nominal set
  LoopMargins margins;            // the design, nominal set
  LoopMargins worst_margins;      // the design, each figure the worst over every set
  double worst_radius = HUGE_VAL, worst_damping = -1.0;  // the design over every set
  double model_worst_radius = HUGE_VAL;                  // the model file's gains over every set
  std::vector<BallStepCheck> steps;  // the design through the experiment's steps (nominal set)
  std::vector<GoalCheck> checks;     // a row per goal at the design (measured: the nonlinear steps)
  std::optional<BallVerification> verify;
  size_t parameter_sets = 1;
  std::string robust_from;           // "" unless --robust-from
  std::vector<std::string> robust_names;
  std::vector<std::vector<double>> robust_sets;  // the drawn values of robust_names
  long evaluations = 0;
  double seconds = 0.0;
  bool feasible = false;
  std::string failure = "the design was not run";  // "" when it succeeded
};

}  // namespace maglev
