// The ball levitator's converters in the closed-loop fit (docs/ball_levitator.md §8): with each
// ADC and DAC replaced by its expectation the fitted cost is a smooth function of the
// parameters whose gradient is the one the fit computes, the fit does not depend on the
// integrator's tolerance, and the rounding adds q²/12 to the noise the engine estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "ball_levitator/ball_closed_loop.h"
#include "ball_levitator/ball_experiment.h"
#include "ball_levitator/ball_rig.h"
#include "identify/trace_identification.h"
#include "io/trace_reader.h"
#include "signal/noise_estimate.h"
#include "test_support.h"

namespace maglev {
namespace {

const std::string kBundled = MAGLEV_SOURCE_DIR "/datasets/ball_levitator/quanser_maglev.toml";
const std::string kStepLog = MAGLEV_SOURCE_DIR "/datasets/ball_levitator/traces/step.csv";

// The cost ½ Σ ((model − data)/σ)² of the bundled step log with k_F = `k_F` (the other values
// the bundled file's), σ per channel the 4th-difference estimate (as identify without
// --noise), and its derivative by k_F from the loop's sensitivities (the fit's gradient).
struct CostAndSlope {
  double cost = 0.0, slope = 0.0;
};
CostAndSlope StepLogCost(double k_F, bool quantise) {
  const BallModel model = LoadBallModel(kBundled);
  const BallRig rig(model);
  const TraceData trace = ReadTrace(kStepLog, rig.Description());
  BallLoopRequest request;
  request.values = model.values;
  request.values[kBallForce] = k_F;
  request.free_slots = {kBallForce};
  request.free_scale = {1.0};
  request.reference = [&trace](double t) { return trace.input->Evaluate(t); };
  request.rtol = 1e-9;
  request.sensitivities = true;
  request.quantise = quantise;
  const OutputRun run = SimulateBallLoop(model, request, trace.t);
  CostAndSlope c;
  for (const MeasuredChannel& ch : trace.channels) {
    const double sigma = EstimateNoise(ch.values);
    for (size_t k = 0; k < ch.rows.size(); ++k) {
      const double r = (run.Value(ch.rows[k], ch.output) - ch.values[k]) / sigma;
      c.cost += 0.5 * r * r;
      c.slope += r * run.Sensitivity(ch.rows[k], ch.output)[0] / sigma;
    }
  }
  return c;
}

// The fit's gradient is the derivative of its cost: central differences of the cost along
// k_F (step 2e-4 k_F ≈ 0.06 σ̂ of the bundled fit; truncation (h²/6) c''' ≈ 1e-4 of the slope,
// measured by halving) match the sensitivities' slope at five points within 1 % of the
// largest slope there. With the converters rounded the same comparison fails: the cost jumps
// where a level flips (cost changes of tens between neighbouring points, docs §8.4), while
// the sensitivities carry the expectation's derivative.
TEST(BallQuantisation, ExpectedConvertersMakeTheCostSmoothWithTheFitsGradient) {
  const double k0 = 6.3e-5, h = 2e-4 * k0;
  for (bool quantise : {false, true}) {
    double worst = 0.0, largest = 0.0;
    for (int j = -2; j <= 2; ++j) {
      const double k = k0 * (1.0 + 2e-3 * j);
      const CostAndSlope at = StepLogCost(k, quantise);
      const double fd = (StepLogCost(k + h, quantise).cost - StepLogCost(k - h, quantise).cost) / (2.0 * h);
      worst = std::max(worst, std::fabs(fd - at.slope));
      largest = std::max(largest, std::fabs(at.slope));
      std::printf("%s k_F %.6g: cost %.4f, slope %.6g, central difference %.6g\n", quantise ? "rounded " : "expected",
                  k, at.cost, at.slope, fd);
    }
    if (!quantise)
      EXPECT_LT(worst, 0.01 * largest) << "expected converters";
    else
      EXPECT_GT(worst, 0.5 * largest) << "rounded converters: the check would not see a rough cost";
  }
}

// Fits of the bundled step log at rtol 1e-7 (the rig's default) and 1e-10 agree within 0.1 σ̂
// (the bound; with rounded converters they moved 0.7–2 σ̂, docs §8.4), and their costs
// within 1e-3 (a relative 1e-7, below the solver's stopping tolerance of 1e-6 of the cost).
TEST(BallQuantisation, FitDoesNotDependOnTheTolerance) {
  const std::vector<std::string> free = {"k_F", "K_a", "tau_a", "sensor_offset"};
  std::vector<FitReport> fits;
  for (double rtol : {1e-7, 1e-10}) {
    BallRig rig(LoadBallModel(kBundled));
    identify::TraceIdentifyOptions o = identify::DefaultIdentifyOptions(rig.Description());
    o.free = free;
    o.rtol = rtol;
    fits.push_back(identify::IdentifyTraces(rig, {ReadTrace(kStepLog, rig.Description())}, o).report);
  }
  for (const std::string& n : free) {
    const FitParameter &a = fits[0].Parameter(n), &b = fits[1].Parameter(n);
    EXPECT_LT(std::fabs(a.value - b.value), 0.1 * *b.std_error) << n;
  }
  EXPECT_NEAR(fits[0].final_cost, fits[1].final_cost, 1e-3);
  std::printf("final cost at rtol 1e-7 %.9g, at 1e-10 %.9g\n", fits[0].final_cost, fits[1].final_cost);
}

// The ADC's rounding of a reading dithered by sensor noise σ ≥ q/2 is uniform on ±q/2 and
// uncorrelated with it (docs §8.3): the reading's noise, as identify estimates it from 4th
// differences, is √(σ² + q²/12) (q = 5 V / 4096, q²/12 = BallConverterVariance). The bundled
// loop at rest for 5 s (5001 readings; the ball's motion is smooth and leaves 4th differences
// alone): the estimated variance has a relative sd of about √(5.26/5001) = 3.2 %, so 12 % is
// a 4-sd bound, and it separates σ² + q²/12 from σ² alone (33 % apart at σ = 0.6 mV).
TEST(BallQuantisation, RoundingAddsQSquaredOverTwelveToTheEstimatedNoise) {
  BallModel model = LoadBallModel(kBundled);
  model.experiment.steps.clear();
  const double q2 = BallConverterVariance(model.controller, kBallOutY);
  EXPECT_NEAR(q2, std::pow(5.0 / 4096.0, 2) / 12.0, 1e-15);
  for (double sigma : {6e-4, 2e-3}) {
    BallExperimentOptions o;
    o.duration = 5.0;
    o.noise = {{"y", sigma}};
    o.seed = 7;
    const BallTrace trace = SimulateBallExperiment(model, o);
    const double estimated = std::pow(EstimateNoise(trace.y), 2), expected = sigma * sigma + q2;
    std::printf("sigma %.2g V: estimated variance %.4g, sigma^2 + q^2/12 = %.4g, sigma^2 = %.4g\n", sigma, estimated,
                expected, sigma * sigma);
    EXPECT_NEAR(estimated / expected, 1.0, 0.12) << sigma;
  }
}

// A small seeded Monte Carlo of bench/calibration/ball_quantisation.cc's dithered case (§8.4):
// truth the bundled model with k_F +3 %, K_a −3 %, τ_a 0.7 ms, sensor offset 20 mV, its 12-bit
// converters rounded, 1 mV of sensor noise in the loop (0.8 ADC steps: dithered, §8.2) and log
// noise y 2 mV, u 5 mV, i 3 mA; six seeds, the fit with expected converters, noise estimated.
// Every estimate within 4 σ̂ (a normal miss has probability 6e-5 per estimate); the spread of
// the six over the rms σ̂ within [0.3, 2.2] (the 99 % range of √(χ²₅/5) is [0.25, 1.9], widened
// for σ̂'s own scatter) for k_F, τ_a and the offset; for K_a, whose σ̂ is conservative here
// (σ_emp/σ̂ 0.36 at N = 100 in the bench, 0.39 in its control without converters: the noise
// inside the loop), only the upper bound.
TEST(BallQuantisation, DitheredLogsAreCoveredByTheExpectedFit) {
  testing::TempDir dir;
  const BallModel start = LoadBallModel(kBundled);
  BallModel truth = start;
  truth.values[kBallForce] *= 1.03;
  truth.values[kBallAmpGain] *= 0.97;
  truth.values[kBallAmpTau] = 7e-4;
  truth.values[kBallSensorOffset] = 0.02;
  const std::vector<std::string> names = {"k_F", "K_a", "tau_a", "sensor_offset"};
  const std::vector<double> truths = {truth.values[kBallForce], truth.values[kBallAmpGain], truth.values[kBallAmpTau],
                                      truth.values[kBallSensorOffset]};
  const int n = 6;
  std::vector<std::vector<double>> estimates(names.size()), sigmas(names.size());
  for (int seed = 1; seed <= n; ++seed) {
    BallExperimentOptions o;
    o.duration = 1.5;
    o.noise = {{"y", 1e-3}};
    o.seed = static_cast<uint64_t>(1000 + seed);
    const BallTrace clean = SimulateBallExperiment(truth, o);
    std::mt19937_64 rng(static_cast<uint64_t>(seed));
    std::normal_distribution<double> ny(0.0, 0.002), nu(0.0, 0.005), ni(0.0, 0.003);
    const std::string csv = dir.File("log.csv");
    {
      std::ofstream f(csv);
      f.precision(17);
      f << "t,r,y,u,i\n";
      for (size_t k = 0; k < clean.t.size(); ++k)
        f << clean.t[k] << "," << clean.r[k] << "," << clean.y[k] + ny(rng) << "," << clean.u[k] + nu(rng) << ","
          << clean.i[k] + ni(rng) << "\n";
    }
    BallRig rig(start);
    identify::TraceIdentifyOptions fo = identify::DefaultIdentifyOptions(rig.Description());
    fo.free = names;
    fo.starts = 2;
    const FitReport r = identify::IdentifyTraces(rig, {ReadTrace(csv, rig.Description())}, fo).report;
    for (size_t j = 0; j < names.size(); ++j) {
      const FitParameter& p = r.Parameter(names[j]);
      EXPECT_LT(std::fabs(p.value - truths[j]), 4.0 * *p.std_error) << names[j] << " seed " << seed;
      estimates[j].push_back(p.value);
      sigmas[j].push_back(*p.std_error);
    }
  }
  for (size_t j = 0; j < names.size(); ++j) {
    double mean = 0.0, var = 0.0, s2 = 0.0;
    for (double v : estimates[j]) mean += v / n;
    for (size_t k = 0; k < estimates[j].size(); ++k) {
      var += (estimates[j][k] - mean) * (estimates[j][k] - mean) / (n - 1);
      s2 += sigmas[j][k] * sigmas[j][k] / n;
    }
    const double ratio = std::sqrt(var / s2);
    std::printf("%s: spread of %d estimates / rms sigma = %.3g\n", names[j].c_str(), n, ratio);
    if (names[j] != "K_a") {
      EXPECT_GT(ratio, 0.3) << names[j];
    }
    EXPECT_LT(ratio, 2.2) << names[j];
  }
}

}  // namespace
}  // namespace maglev
