// The electromagnet–ball levitator: a steel ball under an electromagnet, held by a digital
// controller from an optical gap sensor (Quanser MAGLEV, Feedback Instruments 33-210, Zeltom
// and home-built kits). Parameters and the model file; the equations are in ball_dynamics.h
// and their derivation in docs/ball_levitator.md.
//   x      the gap from the magnet's face down to the ball [m] (gravity increases it)
//   L(x) = L_inf + 2 k_F / (x + x0),  force F = ½ i² |dL/dx| = k_F i² / (x + x0)²  (upward)
//   (x0 = 0: the kits' force-constant form F = k_F (i/x)²; L0 x0 / (x0 + x) with L0 x0 = 2 k_F)
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace maglev {

// The fittable parameters, by slot.
enum BallSlot {
  kBallR,            // coil circuit resistance (coil + sense resistor) [Ohm]
  kBallLInf,         // inductance with the ball far away [H]
  kBallForce,        // k_F [N m^2/A^2]
  kBallX0,           // the inductance's length offset x0 [m] (>= 0)
  kBallMass,         // m [kg]
  kBallAmpGain,      // amplifier gain K_a [V/V] (voltage source) or [A/V] (current source)
  kBallAmpTau,       // amplifier time constant [s] (0: instantaneous)
  kBallEddyTau,      // eddy-current lag of the magnetising current [s] (0: none)
  kBallSatCurrent,   // saturation current i_sat [A] of the co-energy (absent: linear iron)
  kBallSensorGain,   // sensor gain [V/m] (either sign)
  kBallSensorOffset, // sensor offset [V]
  kBallSensorDelay,  // sensor delay d [s], 0 <= d < Ts
  kBallNumSlots
};

enum class BallAmplifier { kVoltage, kCurrent };

// The digital controller, known (it is the lab's own code): a PID with a first-order filter on
// the derivative, at sample period Ts with zero-order hold (docs/ball_levitator.md §3):
//   e_k = x̂_k − r_k,   x̂_k = (y_k − calibration_offset) / calibration_gain   [m]
//   D_k = Tf/(Tf + Ts) D_{k−1} + Kd/(Tf + Ts) (x̂_k − x̂_{k−1})   (on the measurement: no kick)
//   u_k = sat(q_DAC(u_ff + Kp e_k + I_k + D_k)),   I_{k+1} = I_k + Ki Ts e_k
// with e_k = x̂_k − r̃_k where r̃ is the reference through an optional first-order prefilter
//   r̃_k = Tr/(Tr + Ts) r̃_{k−1} + Ts/(Tr + Ts) r_k   (Tr = 0: r̃ = r; outside the loop, so the
// feedback's poles and margins do not see it; docs/ball_levitator_design.md "Prefilter")
// u_k is applied at t_{k+1} (delay_samples = 1, the usual computation delay) or at t_k (0).
// e > 0 when the ball is below its reference, so positive gains pull it up.
struct BallController {
  double Ts = 1e-3;                 // sample period [s]
  double Kp = 0.0, Ki = 0.0, Kd = 0.0;  // [V/m], [V/(m s)], [V s/m]
  double Tf = 0.0;                  // derivative filter time constant [s]
  double Tr = 0.0;                  // reference prefilter time constant [s] (0: none)
  double u_ff = 0.0;                // feedforward command [V]
  double calibration_gain = 1.0;    // the controller's sensor calibration [V/m]
  double calibration_offset = 0.0;  // [V]
  double u_min = -10.0, u_max = 10.0;  // output saturation [V]
  int delay_samples = 1;            // 0 or 1
  int adc_bits = 0;                 // 0: no quantisation
  double adc_min = 0.0, adc_max = 5.0;   // ADC input range [V]
  int dac_bits = 0;
  double dac_min = -10.0, dac_max = 10.0;  // DAC output range [V]
};

// The reference the bundled experiments apply: r(t) = r0 + the last step's level change
// + a multisine Σ a sin(2π f_j t + φ_j) with Schroeder phases (φ_j = −π j(j−1)/count).
struct BallExperiment {
  double r0 = 0.006;                                 // [m]
  std::vector<std::array<double, 2>> steps;          // (time [s], new reference [m])
  double multisine_amplitude = 0.0;                  // [m] per component
  double multisine_f_min = 0.5, multisine_f_max = 20.0;  // [Hz]
  int multisine_count = 0;
  double duration = 2.0;                             // [s]
  double Reference(double t) const;
};

struct BallModel {
  std::string file;
  std::array<double, kBallNumSlots> values{};  // SI, by slot
  bool saturation = false;                     // values[kBallSatCurrent] is used
  BallAmplifier amplifier = BallAmplifier::kVoltage;
  double amp_limit = 24.0;   // amplifier output saturation [V] or [A]
  double gravity = 9.81;     // [m/s^2]
  double gap_max = 0.014;    // [m] the ball rests on its post here (travel)
  BallController controller;
  BallExperiment experiment;
};

// The slot's name in the model file and --free, and its SI unit.
const char* BallSlotName(int slot);
const char* BallSlotUnit(int slot, BallAmplifier amplifier);

// Reads a model file (system = "ball_levitator"); InputError naming the file and key.
BallModel LoadBallModel(const std::string& path);
// The model file of `model` (every key LoadBallModel reads); `header` lines become comments.
std::string FormatBallModel(const BallModel& model, const std::vector<std::string>& header);

}  // namespace maglev
