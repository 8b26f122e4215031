// The ball levitator's sampled-data loop broken at the plant input (design/ball_loop.h,
// docs/ball_levitator_design.md "Margins"), each figure against an independent computation:
// the loop transfer against the closed loop's poles, the margins against the frequency response
// measured in the nonlinear sampled loop with small injected sinusoids, the gain margins against
// the eigenvalues of the loop with scaled gains, the peaks against a dense grid, the rms noise
// gain against the integral of |K S|² over the band.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "ball_levitator/ball_linear.h"
#include "design/ball_gain_design.h"
#include "design/ball_loop.h"
#include "tests/test_support.h"

namespace maglev::design {
namespace {

using cd = std::complex<double>;

const std::string kModel = testing::SourcePath("datasets/ball_levitator/quanser_maglev.toml");

// The bundled file's own gains and a faster design (the previous default's, |z| 0.904).
std::vector<BallGains> Gains() { return {{600, 5000, 8, 0.001}, {706.388, 12890.1, 7.75116, 0.001}}; }

double Radius(const std::vector<cd>& poles) {
  double r = 0.0;
  for (const cd& z : poles) r = std::max(r, std::abs(z));
  return r;
}

cd Loop(const BallPlantAt& p, const BallController& c, double theta) {
  return -std::polar(1.0, -c.delay_samples * theta) * ControllerResponse(c, theta) * PlantResponse(p.plant, theta);
}

// By the matrix determinant lemma, 1 + L(z) = det(zI − F)/det(zI − F_open) for the loop
// broken at one signal, and the loop broken at the plant input is block triangular: its poles
// are the plant's (eigenvalues of Φ) and the controller's own, 1 (integrator), α (derivative
// filter) and 0 for each of the reading, the previous estimate and the pending output. So the
// frequency response must equal the ratio of the pole products; rounding only (1e-9).
TEST(BallLoop, LoopTransferIsTheRatioOfClosedAndOpenLoopPoleProducts) {
  const BallModel m = LoadBallModel(kModel);
  for (const BallGains& g : Gains()) {
    const BallController c = WithGains(m.controller, g);
    const BallPlantAt p = PrepareBallPlant(m, m.values, c, m.experiment.r0);
    const std::vector<cd> closed = ClosedLoopPoles(ClosedLoopSystem(p.plant, c).F);
    const Eigen::VectorXcd plant = Eigen::EigenSolver<Eigen::MatrixXd>(p.plant.Phi, false).eigenvalues();
    const double alpha = c.Tf / (c.Tf + c.Ts);
    for (double theta : {1e-3, 0.01, 0.1, 0.5, 1.0, 3.0}) {
      const cd z = std::polar(1.0, theta);
      cd num = 1.0, den = (z - 1.0) * (z - alpha) * z * z * z;
      for (const cd& q : closed) num *= z - q;
      for (Eigen::Index i = 0; i < plant.size(); ++i) den *= z - plant(i);
      EXPECT_LT(std::abs(1.0 + Loop(p, c, theta) - num / den), 1e-9 * std::abs(num / den)) << g.Kp << " " << theta;
    }
  }
}

// The check: the linearised loop's frequency response measured in the nonlinear
// sampled loop (unquantised) with a 2 mV sinusoid added to the held output, at the gain
// crossover, the sensitivity peak, both phase crossovers and two more frequencies, within
// 0.5 dB and 2° of L(e^{jωTs}) (the tolerance; measured agreement 1e-3 dB / 0.02°,
// the nonlinearity at a 2 mV amplitude and the integrator's rtol 1e-10). The margins read
// from the measured L at the predicted crossovers agree within 0.05 dB / 0.2°.
TEST(BallLoop, MarginsAgreeWithTheNonlinearLoopsMeasuredResponse) {
  const BallModel m = LoadBallModel(kModel);
  for (const BallGains& g : Gains()) {
    const BallController c = WithGains(m.controller, g);
    const BallPlantAt p = PrepareBallPlant(m, m.values, c, m.experiment.r0);
    const LoopMargins mg = BallMargins(p, c, true, false);
    ASSERT_EQ(mg.problem, "");
    for (double w : {mg.crossover_rad_s, mg.Ms_rad_s, mg.gain_margin_down_rad_s, mg.gain_margin_up_rad_s, 60.0, 900.0}) {
      const BallMeasuredLoop meas = MeasureBallLoop(m, m.values, c, m.experiment.r0, w, 2e-3, 1500);
      const cd L = Loop(p, c, meas.omega * c.Ts);
      EXPECT_NEAR(20 * std::log10(std::abs(meas.L)), 20 * std::log10(std::abs(L)), 0.5) << g.Kp << " at " << w;
      EXPECT_NEAR(std::arg(meas.L / L) * 180 / M_PI, 0.0, 2.0) << g.Kp << " at " << w;
    }
    const cd at_c = MeasureBallLoop(m, m.values, c, m.experiment.r0, mg.crossover_rad_s, 2e-3, 1500).L;
    EXPECT_NEAR(180.0 - std::fabs(std::arg(at_c)) * 180 / M_PI, mg.phase_margin_deg, 0.2);
    const cd at_down = MeasureBallLoop(m, m.values, c, m.experiment.r0, mg.gain_margin_down_rad_s, 2e-3, 1500).L;
    EXPECT_NEAR(20 * std::log10(std::abs(at_down)), mg.gain_margin_down_db, 0.05);
    const cd at_up = MeasureBallLoop(m, m.values, c, m.experiment.r0, mg.gain_margin_up_rad_s, 2e-3, 1500).L;
    EXPECT_NEAR(-20 * std::log10(std::abs(at_up)), mg.gain_margin_up_db, 0.05);
  }
}

// The gain margins bound the stable interval of the loop gain: the controller's Kp, Ki, Kd
// scaled by k (which scales K(z), hence L, by k) keep every closed-loop pole inside the unit
// circle for k 0.1 % inside either margin and put one outside 0.1 % beyond it (eigenvalues of
// the closed loop, not the frequency response). Both gains have finite margins either way
// (the plant is open-loop unstable, so a gain reduction destabilises it too).
TEST(BallLoop, GainMarginsBoundTheStableGainInterval) {
  const BallModel m = LoadBallModel(kModel);
  for (const BallGains& g : Gains()) {
    const BallController c = WithGains(m.controller, g);
    const BallPlantAt p = PrepareBallPlant(m, m.values, c, m.experiment.r0);
    const LoopMargins mg = BallMargins(p, c, true, false);
    ASSERT_TRUE(std::isfinite(mg.gain_margin_up_db) && std::isfinite(mg.gain_margin_down_db));
    EXPECT_DOUBLE_EQ(mg.gain_margin_db, std::min(mg.gain_margin_up_db, mg.gain_margin_down_db));
    auto radius = [&](double k) {
      BallController s = c;
      s.Kp *= k, s.Ki *= k, s.Kd *= k;
      return Radius(ClosedLoopPoles(ClosedLoopSystem(p.plant, s).F));
    };
    const double up = std::pow(10.0, mg.gain_margin_up_db / 20), down = std::pow(10.0, -mg.gain_margin_down_db / 20);
    EXPECT_LT(radius(up * 0.999), 1.0);
    EXPECT_GT(radius(up * 1.001), 1.0);
    EXPECT_LT(radius(down * 1.001), 1.0);
    EXPECT_GT(radius(down * 0.999), 1.0);
  }
}

// Ms and the noise peak against a dense uniform grid of 1e5 frequencies over (0, π/Ts] (the
// search's grid has 560, refined by golden section): equal to 1e-6 relative, and never below
// the dense grid's maximum by more than that. The delay margin puts the crossover on −1:
// |1 + L e^{−jωτ}| = 0 there to 1e-8.
TEST(BallLoop, PeaksMatchADenseGridAndTheDelayMarginReachesMinusOne) {
  const BallModel m = LoadBallModel(kModel);
  for (const BallGains& g : Gains()) {
    const BallController c = WithGains(m.controller, g);
    const BallPlantAt p = PrepareBallPlant(m, m.values, c, m.experiment.r0);
    const LoopMargins mg = BallMargins(p, c, true, false);
    double ms = 0.0, noise = 0.0;
    for (int k = 1; k <= 100000; ++k) {
      const double theta = M_PI * k / 100000.0;
      const cd S = 1.0 / (1.0 + Loop(p, c, theta));
      ms = std::max(ms, std::abs(S));
      noise = std::max(noise, std::abs(ControllerResponse(c, theta) * S));
    }
    EXPECT_NEAR(mg.Ms, ms, 1e-6 * ms);
    EXPECT_NEAR(mg.noise_peak, noise, 1e-6 * noise);
    const double w = mg.delay_crossover_rad_s;
    EXPECT_LT(std::abs(1.0 + Loop(p, c, w * c.Ts) * std::polar(1.0, -w * mg.delay_margin_s)), 1e-8);
    EXPECT_NEAR(mg.delay_margin_samples, mg.delay_margin_s / c.Ts, 1e-12);
  }
}

// The rms noise gain (a discrete Lyapunov sum on the closed loop's state space) against
// Parseval: ‖h‖² = (1/π) ∫₀^π |K S|² dθ, by the trapezoid rule on 1e5 points (exact to
// rounding for a periodic integrand whose poles lie at |z| <= 0.99); 1e-6 relative.
TEST(BallLoop, RmsNoiseGainMatchesParseval) {
  const BallModel m = LoadBallModel(kModel);
  for (const BallGains& g : Gains()) {
    const BallController c = WithGains(m.controller, g);
    const BallPlantAt p = PrepareBallPlant(m, m.values, c, m.experiment.r0);
    const LoopMargins mg = BallMargins(p, c, true, true);
    const int n = 100000;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double theta = M_PI * k / n, weight = (k == 0 || k == n) ? 0.5 : 1.0;
      const cd T = theta == 0.0 ? cd(0.0) : ControllerResponse(c, theta) / (1.0 + Loop(p, c, theta));
      sum += weight * std::norm(T);
    }
    // θ = 0: K S is finite there (the integrator's pole cancels in S); its limit from θ = 1e-7.
    const cd T0 = ControllerResponse(c, 1e-7) / (1.0 + Loop(p, c, 1e-7));
    sum += 0.5 * std::norm(T0);
    EXPECT_NEAR(mg.noise_rms, std::sqrt(sum / n), 1e-6 * mg.noise_rms) << g.Kp;
  }
}

}  // namespace
}  // namespace maglev::design
