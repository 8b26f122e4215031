// The ball levitator's sampled-data loop as the gain design reads it (docs/ball_levitator_design.md):
// its classical margins broken at the plant input, and the linear prediction of a reference
// step (overshoot, settling, the controller output's range), from the plant discretised once
// per parameter set and gap (ball_levitator/ball_linear.h) and the controller's difference
// equations per candidate.
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <vector>

#include "ball_levitator/ball_linear.h"
#include "ball_levitator/ball_model.h"
#include "results/ball_design_result.h"
#include "results/loop_margins.h"

namespace maglev::design {

using BallValues = std::array<double, kBallNumSlots>;

// One parameter set's plant at one gap: discretised, with its rest point and its frequency
// response P(e^{jωTs}) on the margins' grid.
struct BallPlantAt {
  BallDiscretePlant plant;
  double r = 0.0;  // the reference it rests at [m]
  BallOperatingPoint rest;
  std::vector<double> omega;             // the grid [rad/s], up to π/Ts
  std::vector<std::complex<double>> P;   // PlantResponse on it
};
// SolverError if the loop has no rest point at r. The grid: 560 frequencies, 1e-5 to π rad/sample.
BallPlantAt PrepareBallPlant(const BallModel& model, const BallValues& values, const BallController& controller,
                             double r);

// The margins of `controller` on `plant` (closed_loop_stable: every pole inside the unit
// circle). With `rms`, also the rms output per unit rms of white ADC noise (from the closed
// loop's state space, a discrete Lyapunov sum).
LoopMargins BallMargins(const BallPlantAt& plant, const BallController& controller, bool closed_loop_stable,
                        bool rms);

// The rms of u_k per unit rms of white noise added to the ADC reading: sqrt(Σ_m h_m²) with h
// the impulse response from that noise to u (the closed loop must be stable).
double BallNoiseRms(const BallClosedLoop& loop);

// The linear closed loop at `plant`'s gap through a reference step from r_from to r_to, at rest
// at r_from before; the step takes effect at sample `step_sample` (the controller reads r_to from
// then on; the step's instant is half a sample before). Runs at least 150 samples past the step
// and until the gap has stayed within 1e-4 |step| of its final value for 20 samples, at most
// `max_samples` in all.
BallStepPrediction PredictBallStep(const BallPlantAt& plant, const BallController& controller, double amp_gain,
                                   double r_from, double r_to, int step_sample, int max_samples);

// The loop transfer measured in the nonlinear sampled loop (SimulateBallLoop, unquantised, at
// rest at r): a sinusoid d_k = a cos(ω' k Ts) added to the held output w (a cosine, so that
// the Nyquist frequency can be measured too), with ω' the
// frequency nearest `omega` that fits a whole number of periods into a whole number of
// samples (at least 256 and 3 periods); after `settle` samples (the switch-on transient), the
// discrete Fourier coefficients at ω' over that window of the controller's own output W_c and
// of the plant's input W_c + D give L = −W_c/(W_c + D). SolverError if the ball leaves its travel.
struct BallMeasuredLoop {
  double omega = 0.0;      // ω' [rad/s]
  std::complex<double> L;  // measured
  int samples = 0;         // simulated
};
BallMeasuredLoop MeasureBallLoop(const BallModel& model, const BallValues& values, const BallController& controller,
                                 double r, double omega, double amplitude, int settle);

}  // namespace maglev::design
