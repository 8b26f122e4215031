#include "ball_levitator/ball_linear.h"

#include <ceres/jet.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include "ball_levitator/ball_dynamics.h"
#include "common/errors.h"

namespace maglev {
namespace {

// exp of [[A, B], [0, 0]] τ: Φ(τ) = e^{Aτ} and Γ(τ) = ∫₀^τ e^{As} ds B (zero-order hold).
void Hold(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, double tau, Eigen::MatrixXd* Phi,
          Eigen::VectorXd* Gamma) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A * tau;
  M.topRightCorner(n, 1) = B * tau;
  const Eigen::MatrixXd E = M.exp();
  *Phi = E.topLeftCorner(n, n);
  *Gamma = E.topRightCorner(n, 1);
}

}  // namespace

BallPlantLinearisation LinearisePlant(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                      double r) {
  BallPlantLinearisation lin;
  lin.rest = OperatingPoint(model, values, r);
  if (!lin.rest.problem.empty()) throw SolverError(lin.rest.problem);
  using Jet = ceres::Jet<double, ball::kStates + 1>;
  std::array<Jet, kBallNumSlots> p;
  for (size_t s = 0; s < p.size(); ++s) p[s] = Jet(values[s]);
  const ball::Plant<Jet> plant{&model, p.data()};
  const double rest[ball::kStates] = {lin.rest.x, 0.0, lin.rest.i, lin.rest.i, lin.rest.drive};
  Jet s[ball::kStates], f[ball::kStates];
  for (int i = 0; i < ball::kStates; ++i) s[i] = Jet(rest[i], i);
  const Jet w(lin.rest.w, ball::kStates);
  plant.Rhs(w, s, f);
  lin.states = {ball::kX, ball::kV, ball::kI};
  if (plant.eddy()) lin.states.push_back(ball::kIm);
  if (plant.amp_lag() && !plant.current_source()) lin.states.push_back(ball::kA);
  const Eigen::Index n = static_cast<Eigen::Index>(lin.states.size());
  lin.A.resize(n, n);
  lin.B.resize(n);
  lin.C = Eigen::RowVectorXd::Zero(n);
  for (Eigen::Index a = 0; a < n; ++a) {
    lin.B(a) = f[lin.states[static_cast<size_t>(a)]].v[ball::kStates];
    for (Eigen::Index b = 0; b < n; ++b) lin.A(a, b) = f[lin.states[static_cast<size_t>(a)]].v[lin.states[static_cast<size_t>(b)]];
  }
  lin.C(0) = values[kBallSensorGain];  // y = gain x + offset
  return lin;
}

BallDiscretePlant DiscretisePlant(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                  const BallController& c, double r) {
  BallModel with = model;
  with.controller = c;
  BallDiscretePlant d;
  d.lin = LinearisePlant(with, values, r);
  d.Ts = c.Ts;
  Hold(d.lin.A, d.lin.B, c.Ts, &d.Phi, &d.Gamma);
  Hold(d.lin.A, d.lin.B, c.Ts - values[kBallSensorDelay], &d.PhiRead, &d.GammaRead);
  return d;
}

std::complex<double> PlantResponse(const BallDiscretePlant& d, double theta) {
  using cd = std::complex<double>;
  const cd z = std::polar(1.0, theta);
  const Eigen::Index n = d.Phi.rows();
  const Eigen::MatrixXcd M = z * Eigen::MatrixXcd::Identity(n, n) - d.Phi.cast<cd>();
  const Eigen::VectorXcd s = M.partialPivLu().solve(d.Gamma.cast<cd>());
  const cd y = (d.lin.C.cast<cd>() * d.PhiRead.cast<cd>() * s)(0) + (d.lin.C * d.GammaRead)(0);
  return y / z;
}

std::complex<double> ControllerResponse(const BallController& c, double theta) {
  using cd = std::complex<double>;
  const cd z = std::polar(1.0, theta);
  const bool filtered = c.Tf > 0.0 || c.Kd != 0.0;
  const double alpha = filtered ? c.Tf / (c.Tf + c.Ts) : 0.0, beta = filtered ? c.Kd / (c.Tf + c.Ts) : 0.0;
  return (c.Kp + c.Ki * c.Ts / (z - 1.0) + beta * (z - 1.0) / (z - alpha)) / c.calibration_gain;
}

BallClosedLoop ClosedLoopSystem(const BallDiscretePlant& d, const BallController& c) {
  const BallPlantLinearisation& lin = d.lin;
  const Eigen::Index n = lin.A.rows();
  const bool delayed = c.delay_samples == 1;
  // ξ = (s [n], y, I, D_prev, x̂_prev[, pending]); r is constant, so δe = δx̂ = δy / g_c
  const Eigen::Index iy = n, iI = n + 1, iD = n + 2, ie = n + 3, ip = n + 4, N = n + (delayed ? 5 : 4);
  const double alpha = c.Tf > 0.0 || c.Kd != 0.0 ? c.Tf / (c.Tf + c.Ts) : 0.0;
  const double beta = c.Tf > 0.0 || c.Kd != 0.0 ? c.Kd / (c.Tf + c.Ts) : 0.0;
  // u_k as a row over ξ_k: Kp e + I + α D_prev + β (x̂ − x̂_prev).
  Eigen::RowVectorXd u = Eigen::RowVectorXd::Zero(N);
  u(iy) = (c.Kp + beta) / c.calibration_gain;
  u(iI) = 1.0;
  u(iD) = alpha;
  u(ie) = -beta;
  Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(N);  // the output held over [t_k, t_{k+1})
  if (delayed) w(ip) = 1.0;
  else w = u;
  BallClosedLoop out;
  Eigen::MatrixXd& F = out.F;
  F = Eigen::MatrixXd::Zero(N, N);
  F.topLeftCorner(n, n) = d.Phi;
  F.topRows(n) += d.Gamma * w;
  F.block(iy, 0, 1, n) = lin.C * d.PhiRead;
  F.row(iy) += (lin.C * d.GammaRead)(0) * w;
  F(iI, iI) = 1.0;
  F(iI, iy) = c.Ki * c.Ts / c.calibration_gain;
  F(iD, iD) = alpha;
  F(iD, iy) = beta / c.calibration_gain;
  F(iD, ie) = -beta;
  F(ie, iy) = 1.0 / c.calibration_gain;
  if (delayed) F.row(ip) = u;
  // The reference enters through e = x̂ − r: u_k gains −Kp r_k, I_{k+1} gains −Ki Ts r_k.
  out.u_r = -c.Kp;
  out.G_r = Eigen::VectorXd::Zero(N);
  out.G_r(iI) = -c.Ki * c.Ts;
  if (delayed) {
    out.G_r(ip) = out.u_r;
  } else {
    out.G_r.head(n) = d.Gamma * out.u_r;
    out.G_r(iy) = (lin.C * d.GammaRead)(0) * out.u_r;
  }
  out.G_n = Eigen::VectorXd::Zero(N);
  out.G_n(iy) = 1.0;
  out.u = u;
  out.x = Eigen::RowVectorXd::Zero(N);
  out.x(0) = 1.0;  // lin.states starts with the gap
  return out;
}

Eigen::MatrixXd ClosedLoopMatrix(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                 const BallController& c, double r) {
  return ClosedLoopSystem(DiscretisePlant(model, values, c, r), c).F;
}

std::vector<std::complex<double>> ClosedLoopPoles(const BallModel& model,
                                                  const std::array<double, kBallNumSlots>& values,
                                                  const BallController& controller, double r) {
  return ClosedLoopPoles(ClosedLoopMatrix(model, values, controller, r));
}

std::vector<std::complex<double>> ClosedLoopPoles(const Eigen::MatrixXd& F) {
  const Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(F, false).eigenvalues();
  return {z.data(), z.data() + z.size()};
}

}  // namespace maglev
