// Gain design for the electromagnet–ball levitator (docs/ball_levitator_design.md): NLopt
// searches the digital PID's (Kp, Ki, Kd), Tf fixed from the model file, for the largest
// stability margin of the sampled-data closed loop — the smallest worst spectral radius max |z|
// of ClosedLoopPoles (ball_levitator/ball_linear.h) over one or more parameter sets (the
// nominal first) — subject to the goals (BallGoals): the step overshoot, Ms, the gain and phase
// margins, the noise gain, the drive's limits in the experiment's reference steps, and
// optionally a pole damping and bandwidth. The search reads the linear loop (margins and step
// predictions, design/ball_loop.h). Two stages: (1) the feedback gains, with the step goals
// judged at the largest prefilter Tr_max (a slower reference only lowers the overshoot and the
// drive's excursions); infeasible points rank below every feasible one, so the region, once
// found, is not lost: global DIRECT-L over the box (log-scaled where the lower bound is > 0),
// then Subplex from the best point and from seeded restart points; (2) the smallest prefilter
// Tr in [Tr_min, Tr_max] that meets the step goals (bisection). The final design's steps are
// run in the nonlinear quantised loop, and where they miss the overshoot or the limits stage 2
// is run again with the linear target tightened by the difference. Deterministic for a seed.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "ball_levitator/ball_model.h"
#include "design/ball_loop.h"
#include "results/ball_design_result.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::design {

struct BallGainBounds {
  double Kp_min = 0.0, Kp_max = 0.0;  // [V/m]
  double Ki_min = 0.0, Ki_max = 0.0;  // [V/(m s)]
  double Kd_min = 0.0, Kd_max = 0.0;  // [V s/m]
  double Tr_min = 0.0, Tr_max = 0.2;  // the reference prefilter [s]: the smallest in the box that meets the step goals
};

// The default box: the model file's gains × [0.1, 10], the prefilter 0 to 0.2 s. InputError
// naming the gain if one is 0 (no box to scale; give --Kp/--Ki/--Kd).
BallGainBounds DefaultBallBounds(const BallModel& model);

struct BallDesignOptions {
  BallGainBounds bounds;
  BallGoals goals;
  double origin_radius = 0.1;       // poles with |z| below this (decay 10× per sample) are "at the origin"
  double check_window = 0.5;        // [s] at least, simulated after each step at the final design
  int max_tightenings = 4;          // rounds of the nonlinear steps sending the search back
  uint64_t seed = 1;                // the restart points (std::mt19937_64) and nlopt::srand
  int global_evaluations = 300;     // DIRECT-L
  int local_evaluations = 300;      // Subplex, per start; stops when |du| < local_xtol in [0,1]^3
  int restarts = 2;
  double local_xtol = 1e-7;
  std::string Validate() const;     // empty if usable, else the violated condition
};

// The reference steps the checks simulate: each step of the model file's experiment from rest
// at the level before it (r0 for the first); a single 0.5 mm step down from r0 (a larger gap) if
// the experiment has none.
struct BallReferenceStep {
  double r_from = 0.0, r_to = 0.0;  // [m]
};
std::vector<BallReferenceStep> ExperimentSteps(const BallModel& model);

BallController WithGains(const BallController& c, const BallGains& g);

// The poles of `controller` with the parameter set `values` at gap r.
BallPoleSummary SummarisePoles(const BallModel& model, const BallValues& values,
                               const BallController& controller, double r, double origin_radius);

// The nonlinear quantised loop through `step` for `window` seconds after it (overshoot and
// settling of the run filled in; no prediction).
BallStepCheck SimulateStep(const BallModel& model, const BallValues& values, const BallController& controller,
                           const BallReferenceStep& step, double window);

// The objective the search minimises (exposed for tests): the worst spectral radius over `sets`
// where every goal holds (linear predictions, the steps with the prefilter gains.Tr, the
// overshoot against `overshoot_target`);
// elsewhere 1 + V/(1 + V) with V the sum of the goals' relative violations; 2 + (1 − 1/radius)
// for an unstable loop; 4 where the loop has no rest point. So every feasible point ranks above
// every infeasible one, and every stable one above every unstable one.
double BallDesignObjective(const BallModel& model, const std::vector<BallValues>& sets, const BallGains& gains,
                           const BallDesignOptions& options, double overshoot_target);
// The same for many gains at once (the plants discretised once): a grid's values.
std::vector<double> BallDesignObjectives(const BallModel& model, const std::vector<BallValues>& sets,
                                         const std::vector<BallGains>& gains, const BallDesignOptions& options,
                                         double overshoot_target);

// Searches and fills every field of the result but command, model, inputs, robust_* and
// verify. `sets` holds the parameter sets (the nominal first). `progress` may be null.
BallDesignResult DesignBallGains(const BallModel& model, const std::vector<BallValues>& sets,
                                 const BallDesignOptions& options, Progress* progress = nullptr);

// --verify: every experiment step (ExperimentSteps) in the nonlinear quantised loop for long
// enough that the predicted dominant |z| decays to 1e-7 (at least check_window, at most 5 s),
// the first also unquantised for the decay of its error envelope; the loop's frequency response
// measured (MeasureBallLoop) at the design's crossover, sensitivity peak, phase crossovers and
// noise peak; a row per goal.
BallVerification VerifyBallGains(const BallModel& model, const BallGains& gains, const BallDesignOptions& options);

}  // namespace maglev::design
