// The levitator's loop linearised at its rest point, and the sampled-data closed loop's
// discrete poles (docs/ball_levitator.md §5): the plant's A, B (exact, from Jets of
// ball_dynamics.h), its zero-order-hold discretisation over Ts and over Ts − d (the sensor
// delay's read point), the controller's difference equations and the one-sample delay, as one
// matrix whose eigenvalues are the closed loop's poles in z. Quantisation is left out.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <vector>

#include "ball_levitator/ball_closed_loop.h"
#include "ball_levitator/ball_model.h"

namespace maglev {

struct BallPlantLinearisation {
  std::vector<int> states;  // the plant's active states (ball_dynamics.h order), frozen ones left out
  Eigen::MatrixXd A;        // ∂ṡ/∂s over `states`
  Eigen::VectorXd B;        // ∂ṡ/∂w (w the held controller output)
  Eigen::RowVectorXd C;     // ∂y/∂s (y the sensor's reading)
  BallOperatingPoint rest;
};

// SolverError if the loop has no rest point at r.
BallPlantLinearisation LinearisePlant(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                      double r);

// The closed loop's one-sample map ξ_{k+1} = Φ ξ_k with ξ = (plant states at t_k, reading
// y_k, I_k, D_{k−1}, x̂_{k−1}[, the pending output]) for `controller` (the model's own or a
// candidate's gains).
Eigen::MatrixXd ClosedLoopMatrix(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                 const BallController& controller, double r);

// The plant between the controller's output and its reading, discretised over one sample:
// s_{k+1} = Φ s_k + Γ w_k, and the reading y_{k+1} = C (Φ_r s_k + Γ_r w_k) taken d before
// t_{k+1} (Φ_r, Γ_r over Ts − d). It depends on the gains only through the rest point of a PD
// controller (Ki = 0); with integral action the rest point is fixed by r alone.
struct BallDiscretePlant {
  BallPlantLinearisation lin;
  Eigen::MatrixXd Phi, PhiRead;
  Eigen::VectorXd Gamma, GammaRead;
  double Ts = 0.0;
};
BallDiscretePlant DiscretisePlant(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                  const BallController& controller, double r);

// The frequency responses of the sampled-data loop at z = e^{jθ}, θ = ω Ts [rad/sample]
// (docs/ball_levitator_design.md, "Margins"):
//   P(z) = z⁻¹ [C Φ_r (zI − Φ)⁻¹ Γ + C Γ_r]     held output w → reading y   [V/V]
//   K(z) = (1/g_c) [Kp + Ki Ts/(z − 1) + β (z − 1)/(z − α)]   reading y → output u   [V/V]
//   L(z) = −z^{−delay} K(z) P(z)                 the loop broken at the plant input w
// with α = Tf/(Tf + Ts), β = Kd/(Tf + Ts); 1 + L(z) = det(zI − Φ_cl)/det(zI − Φ_ol).
std::complex<double> PlantResponse(const BallDiscretePlant& plant, double theta);
std::complex<double> ControllerResponse(const BallController& controller, double theta);

// The closed loop with its inputs: ξ_{k+1} = F ξ_k + G_r r_k + G_n n_{k+1} (r the reference,
// n noise added to the ADC reading), u_k = u ξ_k − Kp/g_c·(g_c r_k) (the output before the
// hold, deviation from rest), x_k = x ξ_k (the gap). F is ClosedLoopMatrix.
struct BallClosedLoop {
  Eigen::MatrixXd F;
  Eigen::VectorXd G_r, G_n;
  Eigen::RowVectorXd u, x;
  double u_r = 0.0;  // ∂u_k/∂r_k (−Kp)
};
BallClosedLoop ClosedLoopSystem(const BallDiscretePlant& plant, const BallController& controller);

// The eigenvalues of ClosedLoopMatrix.
std::vector<std::complex<double>> ClosedLoopPoles(const BallModel& model,
                                                  const std::array<double, kBallNumSlots>& values,
                                                  const BallController& controller, double r);
std::vector<std::complex<double>> ClosedLoopPoles(const Eigen::MatrixXd& F);

}  // namespace maglev
