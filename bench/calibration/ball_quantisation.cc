// The ball levitator's converters in the closed-loop fit (docs/ball_levitator.md §8), side by
// side in one run: the fitted simulation with its ADC and DAC rounded as the hardware rounds
// them (maglev's fit before issue 27, "rounded") and with each replaced by its expectation
// under a ±½ LSB uniform error, clamp(v, lo, hi) (the fit now, "expected"):
//   1. the cost of the bundled logs along a line through the fitted optimum, at fine steps;
//   2. the fits of the bundled logs at rtol 1e-7, 1e-9 and 1e-10;
//   3. a seeded Monte Carlo: N closed-loop logs of a known truth with 12-bit converters and
//      noise in the log, σ_emp/σ̂, coverage and bias of each free parameter;
//   4. the same with 1 mV of sensor noise in the loop (the converters dithered);
//   5, 6. the controls: 3 and 4 without converters in the truth and the fit.
// Prints Markdown (bench/calibration/ball_quantisation.md).
//   ball_quantisation_calibration [N [SECTIONS]]   N replicates (default 100); SECTIONS a comma
//   list of line,tolerance,log-noise,dither,control,dither-control (default all)
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <unistd.h>
#include <string>
#include <vector>

#include "ball_levitator/ball_closed_loop.h"
#include "ball_levitator/ball_experiment.h"
#include "ball_levitator/ball_rig.h"
#include "identify/trace_identification.h"
#include "io/trace_reader.h"
#include "signal/noise_estimate.h"

namespace maglev {
namespace {

using namespace identify;  // IdentifyTraces and its options

const std::string kRoot = MAGLEV_SOURCE_DIR;
const std::string kBundled = kRoot + "/datasets/ball_levitator/quanser_maglev.toml";
const std::vector<std::string> kLogs = {kRoot + "/datasets/ball_levitator/traces/step.csv",
                                        kRoot + "/datasets/ball_levitator/traces/multisine.csv"};
const std::vector<std::string> kBundledFree = {"k_F", "K_a", "tau_a", "sensor_gain", "sensor_offset", "sensor_delay"};

// BallRig with its converters rounded in the fitted simulation: BallRig::Simulate's request
// (ball_rig.cc) with quantise = true.
class RoundedBallRig final : public Rig {
 public:
  explicit RoundedBallRig(BallModel model) : rig_(std::move(model)) {}
  const RigDescription& Description() const override { return rig_.Description(); }
  const std::string& ModelFile() const override { return rig_.ModelFile(); }
  std::vector<ParameterSlot> Parameters() const override { return rig_.Parameters(); }
  double Value(int slot) const override { return rig_.Value(slot); }
  std::string Variant() const override { return rig_.Variant(); }
  void SetOption(const std::string& n, const std::vector<double>& v) override { rig_.SetOption(n, v); }
  void Prepare(std::vector<TraceData>& traces, double rtol, std::vector<std::string>* notes) override {
    rig_.Prepare(traces, rtol, notes);
    rtol_ = rtol;
  }
  void SetRtol(double rtol) override {
    rig_.SetRtol(rtol);
    rtol_ = rtol;
  }
  std::string CheckValues(const FreeParameters& p) const override { return rig_.CheckValues(p); }
  OutputRun Simulate(const TraceData& trace, const FreeParameters& p, const std::vector<double>& times,
                     bool sensitivities) const override {
    BallLoopRequest request;
    request.values = rig_.Fitted(p).values;
    for (size_t j = 0; j < p.slots.size(); ++j) {
      request.free_slots.push_back(p.slots[j].slot);
      request.free_scale.push_back(ParameterScale(p.slots[j].coordinate, p.values[j]));
    }
    const Waveform& r = *trace.input;
    request.reference = [&r](double t) { return r.Evaluate(t); };
    request.reference_rate = [&r](double t) { return r.Slope(t); };
    request.rtol = rtol_;
    request.sensitivities = sensitivities;
    request.quantise = true;
    return SimulateBallLoop(rig_.Model(), request, times);
  }
  std::string FormatModel(const FreeParameters& p, const std::vector<std::string>& h) const override {
    return rig_.FormatModel(p, h);
  }

 private:
  BallRig rig_;
  double rtol_ = 1e-7;
};

std::unique_ptr<Rig> MakeRig(const BallModel& m, bool rounded) {
  if (rounded) return std::make_unique<RoundedBallRig>(m);
  return std::make_unique<BallRig>(m);
}
const char* Name(bool rounded) { return rounded ? "rounded" : "expected"; }

std::vector<TraceData> Read(const Rig& rig, const std::vector<std::string>& files) {
  std::vector<TraceData> t;
  for (const std::string& f : files) t.push_back(ReadTrace(f, rig.Description()));
  return t;
}

TraceIdentifyResult Fit(Rig& rig, const std::vector<TraceData>& traces, const std::vector<std::string>& free,
                        const std::map<std::string, double>& noise, double rtol, int starts) {
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig.Description());
  o.free = free;
  o.noise = noise;
  o.rtol = rtol;
  o.starts = starts;
  return IdentifyTraces(rig, traces, o);
}

// 1. ½ Σ ((model − data)/σ)² of the bundled logs at k_F = k̂_F (1 + s σ̂_rel), σ per channel
// the 4th-difference estimate (as identify without --noise), the other parameters at the
// expected fit's optimum; rtol 1e-7 (the rig's default).
void CostAlongALine() {
  BallRig fit_rig(LoadBallModel(kBundled));
  const TraceIdentifyResult best = Fit(fit_rig, Read(fit_rig, kLogs), kBundledFree, {}, 1e-7, 1);
  const FitParameter& kF = best.report.Parameter("k_F");
  const double rel = *kF.std_error / kF.value;
  std::printf("## 1. Cost along a line: k_F = k̂_F (1 + s σ̂/k̂_F), the bundled logs\n\n");
  std::printf("The other five parameters at the optimum of the expected fit (k̂_F = %.6g, σ̂ = %.3g %%); "
              "steps of 0.02 σ̂; cost − its minimum over the line; \"wiggle\" = rms of the cost about the "
              "parabola fitted to the line.\n\n", kF.value, 100.0 * rel);
  const int steps = 50;
  std::vector<double> s_values;
  std::vector<std::vector<double>> costs(2);
  for (int k = -steps; k <= steps; ++k) s_values.push_back(0.02 * k);
  for (int treatment = 0; treatment < 2; ++treatment) {
    const bool rounded = treatment == 0;
    std::unique_ptr<Rig> rig = MakeRig(LoadBallModel(kBundled), rounded);
    std::vector<TraceData> traces = Read(*rig, kLogs);
    rig->Prepare(traces, 1e-7, nullptr);
    std::vector<double> sigma;
    for (const TraceData& t : traces)
      for (const MeasuredChannel& ch : t.channels) sigma.push_back(EstimateNoise(ch.values));
    FreeParameters p = best.fitted;
    size_t j_kF = 0;
    for (size_t j = 0; j < p.slots.size(); ++j)
      if (p.slots[j].name == "k_F") j_kF = j;
    for (double s : s_values) {
      p.values[j_kF] = kF.value * (1.0 + s * rel);
      double cost = 0.0;
      size_t c = 0;
      for (const TraceData& t : traces) {
        const OutputRun run = rig->Simulate(t, p, t.t, false);
        for (const MeasuredChannel& ch : t.channels) {
          for (size_t k = 0; k < ch.rows.size(); ++k) {
            const double r = (run.Value(ch.rows[k], ch.output) - ch.values[k]) / sigma[c];
            cost += 0.5 * r * r;
          }
          ++c;
        }
      }
      costs[static_cast<size_t>(treatment)].push_back(cost);
    }
  }
  std::vector<double> lowest(2), wiggle(2);
  std::vector<int> minima(2);
  for (size_t t = 0; t < 2; ++t) {
    const std::vector<double>& c = costs[t];
    lowest[t] = *std::min_element(c.begin(), c.end());
    // Least-squares parabola a + b s + c s² and the rms of the cost about it.
    Eigen::MatrixXd A(static_cast<Eigen::Index>(c.size()), 3);
    Eigen::VectorXd y(static_cast<Eigen::Index>(c.size()));
    for (size_t k = 0; k < c.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      A(i, 0) = 1.0, A(i, 1) = s_values[k], A(i, 2) = s_values[k] * s_values[k];
      y(i) = c[k];
    }
    const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(y);
    wiggle[t] = std::sqrt((A * coef - y).squaredNorm() / static_cast<double>(c.size()));
    for (size_t k = 1; k + 1 < c.size(); ++k) minima[t] += c[k] < c[k - 1] && c[k] < c[k + 1];
  }
  std::printf("| s (σ̂) | rounded: cost − min | expected: cost − min |\n|---|---|---|\n");
  for (size_t k = 0; k < s_values.size(); k += 5)
    std::printf("| %+.2f | %.3f | %.3f |\n", s_values[k], costs[0][k] - lowest[0], costs[1][k] - lowest[1]);
  std::printf("\n| treatment | minimum cost | local minima on the line | wiggle about the parabola |\n|---|---|---|---|\n");
  for (size_t t = 0; t < 2; ++t)
    std::printf("| %s | %.3f | %d | %.3g |\n", Name(t == 0), lowest[t], minima[t], wiggle[t]);
  std::printf("\nWith the other parameters held, a smooth cost rises by ½ s² (σ̂/σ̂_cond)², σ̂_cond k_F's "
              "standard error were the others known (large here: k_F is correlated with the sensor gain).\n\n");
  std::fflush(stdout);
}

// 2. The bundled logs at three tolerances.
void Tolerances() {
  std::printf("## 2. Fits of the bundled logs at three tolerances\n\n");
  std::printf("`maglev identify --model quanser_maglev.toml --trace step.csv --trace multisine.csv --free "
              "k_F,K_a,tau_a,sensor_gain,sensor_offset,sensor_delay --starts 4 --rtol R`, in process; "
              "max |Δθ|/σ̂ against the fit at 1e-10 (its σ̂).\n\n");
  std::printf("| treatment | rtol | final cost | integration check (σ̂) | max \\|Δθ\\|/σ̂ vs 1e-10 | seconds |\n"
              "|---|---|---|---|---|---|\n");
  for (int treatment = 0; treatment < 2; ++treatment) {
    const bool rounded = treatment == 0;
    std::vector<FitReport> fits;
    std::vector<double> seconds;
    for (double rtol : {1e-7, 1e-9, 1e-10}) {
      std::unique_ptr<Rig> rig = MakeRig(LoadBallModel(kBundled), rounded);
      const auto start = std::chrono::steady_clock::now();
      fits.push_back(Fit(*rig, Read(*rig, kLogs), kBundledFree, {}, rtol, 4).report);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    const double rtols[] = {1e-7, 1e-9, 1e-10};
    for (size_t k = 0; k < 3; ++k) {
      double worst = 0.0;
      for (const std::string& n : kBundledFree) {
        const FitParameter& ref = fits[2].Parameter(n);
        worst = std::max(worst, std::fabs(fits[k].Parameter(n).value - ref.value) / *ref.std_error);
      }
      std::printf("| %s | %.0e | %.6f | %.3g | %.3g | %.1f |\n", Name(rounded), rtols[k], fits[k].final_cost,
                  fits[k].integration_shift.value_or(NAN), worst, seconds[k]);
    }
  }
  std::printf("\n");
  std::fflush(stdout);
}

// 3. Truth: the bundled model (12-bit ADC and DAC) with k_F +3 %, K_a −3 %, an amplifier lag
// of 0.7 ms and a sensor offset of 20 mV, its loop simulated with the converters rounded;
// noise in the log (y 2 mV, u 5 mV, i 3 mA, seeded per replicate) and, if `dither` > 0, sensor
// noise of that sd in the loop before the ADC (seeded per replicate). Fit from the bundled
// values, k_F, K_a, tau_a, sensor_offset free, 2 starts. Noise without dither given: the log's
// (rounded: the simulation reproduces the rounding), and with q²/12 added to y and u
// (expected: the rounding is part of the residual, §8.3); with dither estimated by identify.
void MonteCarlo(int n, double dither, bool converters) {
  BallModel start = LoadBallModel(kBundled);
  if (!converters) start.controller.adc_bits = start.controller.dac_bits = 0;
  BallModel truth = start;
  truth.values[kBallForce] *= 1.03;
  truth.values[kBallAmpGain] *= 0.97;
  truth.values[kBallAmpTau] = 7e-4;
  truth.values[kBallSensorOffset] = 0.02;
  truth.experiment.duration = 1.5;
  const std::vector<std::string> names = {"k_F", "K_a", "tau_a", "sensor_offset"};
  const std::vector<double> truths = {truth.values[kBallForce], truth.values[kBallAmpGain], truth.values[kBallAmpTau],
                                      truth.values[kBallSensorOffset]};
  BallExperimentOptions eo;
  eo.duration = truth.experiment.duration;
  const BallTrace undithered = SimulateBallExperiment(truth, eo);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ball_quantisation_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const double sd_y = 0.002, sd_u = 0.005, sd_i = 0.003;
  if (!converters) {
    std::printf("## %d. Control: the Monte Carlo of %d without converters\n\n", dither > 0.0 ? 6 : 5,
                dither > 0.0 ? 4 : 3);
    std::printf("As %d (%d seeds), with neither the truth nor the fit quantising (adc_bits = dac_bits = 0): what "
                "the fit's σ̂ does without converters.\n\n", dither > 0.0 ? 4 : 3, n);
  } else if (dither == 0.0) {
    std::printf("## 3. Monte Carlo: %d closed-loop logs, 12-bit converters, noise in the log only\n\n", n);
    std::printf("Truth: the bundled model with k_F +3 %%, K_a −3 %%, τ_a = 0.7 ms, sensor offset 20 mV, 1.5 s "
                "of its reference steps, the loop's converters rounded, no noise in the loop; log noise y 2 mV, "
                "u 5 mV, i 3 mA (seeds 1..%d). Fit: k_F, K_a, tau_a, sensor_offset from the bundled values, 2 "
                "starts, noise given: the log's (rounded), the log's with q²/12 added to y and u (expected). "
                "ratio = σ_emp/σ̂ (95 %% band for N), coverage of ±1.96 σ̂ (binomial 95 %% band), bias = "
                "(mean − truth)/σ̂ (band ±1.96/√N); '*' outside its band.\n\n", n);
  } else {
    std::printf("## 4. Monte Carlo: %d closed-loop logs, 12-bit converters, %.2g mV of sensor noise in the loop\n\n",
                n, 1e3 * dither);
    std::printf("As 3, with sensor noise of %.2g mV (%.2f ADC steps) entering the loop before the ADC, so that "
                "the converters are dithered (§8.2); the noise of every channel estimated by identify (4th "
                "differences).\n\n", 1e3 * dither, dither / ((start.controller.adc_max - start.controller.adc_min) /
                                                                std::ldexp(1.0, start.controller.adc_bits)));
  }
  boost::math::chi_squared chi(n - 1);
  const double r_lo = std::sqrt(boost::math::quantile(chi, 0.025) / (n - 1)),
               r_hi = std::sqrt(boost::math::quantile(chi, 0.975) / (n - 1));
  boost::math::binomial bin(n, 0.95);
  const double c_lo = boost::math::quantile(bin, 0.025) / n, c_hi = boost::math::quantile(bin, 0.975) / n;
  const double b_band = 1.96 / std::sqrt(static_cast<double>(n));
  std::printf("| treatment | parameter | ratio [%.2f, %.2f] | coverage [%.3f, %.3f] | bias [±%.2f] | failed fits |\n"
              "|---|---|---|---|---|---|\n", r_lo, r_hi, c_lo, c_hi, b_band);
  for (int treatment = converters ? 0 : 1; treatment < 2; ++treatment) {
    const bool rounded = treatment == 0;
    const char* label = converters ? Name(rounded) : "none";
    std::map<std::string, double> noise = {{"y", sd_y}, {"u", sd_u}, {"i", sd_i}};
    if (dither > 0.0) noise.clear();
    if (!rounded && dither == 0.0 && converters) {
      noise["y"] = std::sqrt(sd_y * sd_y + BallConverterVariance(start.controller, kBallOutY));
      noise["u"] = std::sqrt(sd_u * sd_u + BallConverterVariance(start.controller, kBallOutU));
    }
    std::vector<std::vector<double>> est(names.size()), sig(names.size());
    int failed = 0;
    for (int seed = 1; seed <= n; ++seed) {
      BallTrace clean = undithered;
      if (dither > 0.0) {
        eo.noise = {{"y", dither}};
        eo.seed = static_cast<uint64_t>(1000 + seed);
        clean = SimulateBallExperiment(truth, eo);
      }
      std::mt19937_64 rng(static_cast<uint64_t>(seed));
      std::normal_distribution<double> ny(0.0, sd_y), nu(0.0, sd_u), ni(0.0, sd_i);
      const std::string csv = (dir / "log.csv").string();
      {
        std::ofstream f(csv);
        f.precision(17);
        f << "t,r,y,u,i\n";
        for (size_t k = 0; k < clean.t.size(); ++k)
          f << clean.t[k] << "," << clean.r[k] << "," << clean.y[k] + ny(rng) << "," << clean.u[k] + nu(rng) << ","
            << clean.i[k] + ni(rng) << "\n";
      }
      std::unique_ptr<Rig> rig = MakeRig(start, rounded);
      try {
        const FitReport r = Fit(*rig, Read(*rig, {csv}), names, noise, 1e-7, 2).report;
        for (size_t j = 0; j < names.size(); ++j) {
          est[j].push_back(r.Parameter(names[j]).value);
          sig[j].push_back(r.Parameter(names[j]).std_error.value_or(NAN));
        }
      } catch (const std::exception& e) {
        ++failed;
        std::fprintf(stderr, "%s seed %d: %s\n", Name(rounded), seed, e.what());
      }
      if (seed % 10 == 0) std::fprintf(stderr, "%s: %d of %d\n", Name(rounded), seed, n);
    }
    for (size_t j = 0; j < names.size(); ++j) {
      const auto m = static_cast<double>(est[j].size());
      double mean = 0.0, var = 0.0, s2 = 0.0, covered = 0.0;
      for (double v : est[j]) mean += v / m;
      for (size_t k = 0; k < est[j].size(); ++k) {
        var += (est[j][k] - mean) * (est[j][k] - mean) / (m - 1.0);
        s2 += sig[j][k] * sig[j][k] / m;
        covered += std::fabs(est[j][k] - truths[j]) <= 1.96 * sig[j][k];
      }
      const double ratio = std::sqrt(var / s2), coverage = covered / m, bias = (mean - truths[j]) / std::sqrt(s2);
      std::printf("| %s | %s | %.3f%s | %.3f%s | %+.2f%s | %d |\n", label, names[j].c_str(), ratio,
                  ratio < r_lo || ratio > r_hi ? " *" : "", coverage, coverage < c_lo || coverage > c_hi ? " *" : "",
                  bias, std::fabs(bias) > b_band ? " *" : "", failed);
    }
  }
  std::filesystem::remove_all(dir);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace
}  // namespace maglev

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 100;
  if (n < 10) {
    std::fprintf(stderr, "ball_quantisation_calibration: N must be >= 10\n");
    return 2;
  }
  std::printf("# The ball levitator's converters in the closed-loop fit: rounded against expected\n\n"
              "`bench/calibration/run.sh %d ball_quantisation` (docs/ball_levitator.md §8).\n\n", n);
  const std::string sections = argc > 2 ? argv[2] : "line,tolerance,log-noise,dither,control,dither-control";
  auto wanted = [&](const char* s) { return ("," + sections + ",").find(std::string(",") + s + ",") != std::string::npos; };
  if (wanted("line")) maglev::CostAlongALine();
  if (wanted("tolerance")) maglev::Tolerances();
  if (wanted("log-noise")) maglev::MonteCarlo(n, 0.0, true);
  if (wanted("dither")) maglev::MonteCarlo(n, 1e-3, true);
  if (wanted("control")) maglev::MonteCarlo(n, 0.0, false);
  if (wanted("dither-control")) maglev::MonteCarlo(n, 1e-3, false);
  return 0;
}
