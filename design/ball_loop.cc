#include "design/ball_loop.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "ball_levitator/ball_closed_loop.h"
#include "common/errors.h"
#include "design/frequency_margins.h"

namespace maglev::design {
namespace {

using cd = std::complex<double>;

constexpr int kGridPoints = 560;      // 100 a decade over θ in [1e-5, π] rad/sample
constexpr double kGridLowest = 1e-5;  // [rad/sample]

}  // namespace

BallPlantAt PrepareBallPlant(const BallModel& model, const BallValues& values, const BallController& c, double r) {
  BallPlantAt out;
  out.plant = DiscretisePlant(model, values, c, r);
  out.r = r;
  BallModel with = model;
  with.controller = c;
  out.rest = OperatingPoint(with, values, r);
  out.omega = LogGrid(kGridLowest / c.Ts, M_PI / c.Ts, kGridPoints);
  out.P.reserve(out.omega.size());
  for (double w : out.omega) out.P.push_back(PlantResponse(out.plant, w * c.Ts));
  return out;
}

double BallNoiseRms(const BallClosedLoop& loop) {
  // P = Σ_m F^m G Gᵀ F^mᵀ by doubling: P ← P + A P Aᵀ, A ← A², covering m < 2^k after k steps.
  Eigen::MatrixXd P = loop.G_n * loop.G_n.transpose(), A = loop.F;
  for (int k = 0; k < 60 && A.cwiseAbs().maxCoeff() > 1e-18 * (1.0 + P.cwiseAbs().maxCoeff()); ++k) {
    P += A * P * A.transpose();
    A = A * A;
  }
  return std::sqrt(std::max(0.0, (loop.u * P * loop.u.transpose())(0)));
}

LoopMargins BallMargins(const BallPlantAt& plant, const BallController& c, bool stable, bool rms) {
  LoopResponse loop;
  loop.omega = plant.omega;
  loop.Ts = c.Ts;
  const size_t n = plant.omega.size();
  loop.L.resize(n);
  loop.K.resize(n);
  const double d = c.delay_samples;
  for (size_t i = 0; i < n; ++i) {
    const double theta = plant.omega[i] * c.Ts;
    loop.K[i] = ControllerResponse(c, theta);
    loop.L[i] = -std::polar(1.0, -d * theta) * loop.K[i] * plant.P[i];
  }
  loop.at = [&](double w, cd* L, cd* K) {
    const double theta = w * c.Ts;
    *K = ControllerResponse(c, theta);
    *L = -std::polar(1.0, -d * theta) * *K * PlantResponse(plant.plant, theta);
  };
  LoopMargins m;
  m.break_point = "plant input (the held DAC output w)";
  m.noise_unit = "V/V";
  ComputeMargins(loop, stable, &m);
  if (rms && stable) m.noise_rms = BallNoiseRms(ClosedLoopSystem(plant.plant, c));
  return m;
}

BallStepPrediction PredictBallStep(const BallPlantAt& plant, const BallController& c, double amp_gain,
                                   double r_from, double r_to, int step_sample, int max_samples) {
  const BallClosedLoop loop = ClosedLoopSystem(plant.plant, c);
  const Eigen::Index N = loop.F.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(N, N);
  const Eigen::PartialPivLU<Eigen::MatrixXd> rest(I - loop.F);
  // Deviations from the rest at plant.r: the steady states for the references before and after.
  const double dr0 = r_from - plant.r, dr1 = r_to - plant.r;
  Eigen::VectorXd xi = rest.solve(loop.G_r * dr0);
  const Eigen::VectorXd xi_end = rest.solve(loop.G_r * dr1);
  const double x0 = loop.x.dot(xi), x1 = loop.x.dot(xi_end), dx = x1 - x0;
  BallStepPrediction out;
  out.overshoot = 0.0;
  out.settling_time = 0.0;
  const double t_step = (step_sample - 0.5) * c.Ts;
  Eigen::VectorXd next(N);
  int quiet = 0;  // consecutive samples with the gap within 1e-4 of the step of its final value
  const double gamma = c.Tr > 0.0 ? c.Tr / (c.Tr + c.Ts) : 0.0;  // the reference prefilter
  double dr = dr0;
  for (int k = 0; k <= max_samples; ++k) {
    dr = gamma * dr + (1.0 - gamma) * (k >= step_sample ? dr1 : dr0);
    const double u = plant.rest.w + loop.u.dot(xi) + loop.u_r * dr;
    out.u_min = std::min(out.u_min, u);
    out.u_max = std::max(out.u_max, u);
    if (k >= step_sample) {
      const double x = loop.x.dot(xi);
      out.overshoot = std::max(out.overshoot, (dx > 0 ? x - x1 : x1 - x) / std::fabs(dx));
      if (std::fabs(x - x1) > 0.02 * std::fabs(dx)) out.settling_time = (k + 1) * c.Ts - t_step;
      quiet = std::fabs(x - x1) < 1e-4 * std::fabs(dx) ? quiet + 1 : 0;
      if (k >= step_sample + 150 && quiet >= 20) break;
    }
    next.noalias() = loop.F * xi;
    next += loop.G_r * dr;
    xi.swap(next);
  }
  out.peak_drive = std::max(std::fabs(amp_gain * out.u_min), std::fabs(amp_gain * out.u_max));
  return out;
}

BallMeasuredLoop MeasureBallLoop(const BallModel& model, const BallValues& values, const BallController& c,
                                 double r, double omega, double amplitude, int settle) {
  const double theta = omega * c.Ts;  // rad/sample
  const int cycles = std::max(3, static_cast<int>(std::ceil(256.0 * theta / (2.0 * M_PI))));
  const int window = static_cast<int>(std::lround(2.0 * M_PI * cycles / theta));
  BallMeasuredLoop out;
  out.omega = 2.0 * M_PI * cycles / (window * c.Ts);
  const double th = out.omega * c.Ts;
  out.samples = settle + window;
  BallLoopRequest req;
  req.values = values;
  req.reference = [r](double) { return r; };
  req.quantise = false;
  req.rtol = 1e-10;
  req.input_injection.resize(static_cast<size_t>(out.samples));
  for (int k = 0; k < out.samples; ++k) req.input_injection[static_cast<size_t>(k)] = amplitude * std::cos(th * k);
  std::vector<double> times(static_cast<size_t>(out.samples));
  for (int k = 0; k < out.samples; ++k) times[static_cast<size_t>(k)] = k * c.Ts;
  BallModel with = model;
  with.controller = c;
  const OutputRun run = SimulateBallLoop(with, req, times);
  const double w_rest = OperatingPoint(with, values, r).w;
  cd Wc = 0.0, D = 0.0;
  for (int k = settle; k < out.samples; ++k) {
    const cd e = std::polar(1.0, -th * k);
    Wc += (run.Value(static_cast<size_t>(k), kBallOutU) - w_rest) * e;
    D += req.input_injection[static_cast<size_t>(k)] * e;
  }
  out.L = -Wc / (Wc + D);
  return out;
}

}  // namespace maglev::design
