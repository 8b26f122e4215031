// The levitator in closed loop with its digital controller, exactly as sampled: the plant
// (ball_dynamics.h) integrated by DOP853 between the controller's updates, with the ADC read
// at t_k − d (sensor delay d), ADC and DAC quantisation, output saturation, the one-sample
// computation delay and the zero-order hold, as discrete events between continuous segments.
// Forward sensitivities of every output are carried through the events by ceres::Jet
// (docs/ball_levitator.md §4): exact through the plant, the hold, the delays and the controller.
// The converters are either rounded as the hardware rounds (`quantise`: maglev simulate, the
// design's verification) or replaced by their expectation under a ±½ LSB uniform error, which is
// clamp(v, lo, hi) exactly (§8: the fit's default, a smooth function of the parameters); a
// rounded converter passes its input's derivative on (the expectation's), a clamped one none.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "ball_levitator/ball_model.h"
#include "rig/rig.h"

namespace maglev {

// The closed loop at rest at reference r: the controller holds x̂ = r when it integrates
// (Ki ≠ 0); a PD controller settles where its output balances gravity (a scalar equation).
struct BallOperatingPoint {
  double x = 0.0;      // gap [m]
  double i = 0.0;      // coil current [A]
  double w = 0.0;      // controller output [V]
  double drive = 0.0;  // amplifier output [V] (voltage source) or [A]
  double integrator = 0.0;  // the controller's integral state I [V]
  double error = 0.0;  // e = x̂ − r [m] (0 with integral action)
  std::string problem;  // "" if the loop can rest there, else why not
};

// `values` by slot (BallModel::values with the free ones replaced).
BallOperatingPoint OperatingPoint(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                  double r);

struct BallLoopRequest {
  std::array<double, kBallNumSlots> values{};  // every slot
  std::vector<int> free_slots;                 // sensitivity columns, in order
  std::vector<double> free_scale;              // dp/dθ of each
  std::function<double(double)> reference;     // r(t) [m]
  std::function<double(double)> reference_rate;  // dr/dt (null: 0)
  double rtol = 1e-7;
  bool sensitivities = false;
  // true: the ADC and DAC round to their levels (the truth: simulate, verification); false (the
  // fit's default): each is its expectation E[q(v + n)] = clamp(v, lo, hi) (§8).
  bool quantise = false;
  std::vector<double> adc_noise;     // [V] added to the sensor at sample k before the ADC (generators)
  std::vector<double> input_injection;  // [V] added to the held output over sample k (after the DAC; margins)
  double initial_gap_offset = 0.0;   // [m] x(t0) − x_e (a perturbed start, for tests)
};

// Outputs, in this order, at `times` (non-decreasing, from times.front(), the first sample):
inline constexpr int kBallOutR = 0;  // reference r [m] (the trace's input)
inline constexpr int kBallOutY = 1;  // the controller's latest ADC reading [V] (held)
inline constexpr int kBallOutU = 2;  // the DAC output [V] (held)
inline constexpr int kBallOutI = 3;  // coil current [A]
inline constexpr int kBallOutX = 4;  // gap [m]
inline constexpr int kBallOutputs = 5;

// The variance a converter adds to the channel read through it, q²/12 with q = (hi − lo)/2^bits
// its step (docs/ball_levitator.md §8.3): the ADC's for y [V²], the DAC's for u [V²]; 0 for
// the other outputs and for a converter without quantisation (bits = 0).
double BallConverterVariance(const BallController& controller, int output);

// SolverError if the operating point does not exist, the integrator fails, or the ball reaches
// the magnet (x <= 0) or its post (x >= gap_max): the model does not hold there.
OutputRun SimulateBallLoop(const BallModel& model, const BallLoopRequest& request,
                           const std::vector<double>& times);

}  // namespace maglev
