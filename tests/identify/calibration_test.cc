// Calibration of the trace identification's uncertainty (identify/uncertainty.h): seeded
// Monte-Carlo runs of the engine on the tuned-LC rig, the jumping ring and the RL test rig's
// sensor parameters. One noise-free truth per rig is simulated once; each seed adds fresh
// Gaussian noise and identifies from the same start. If the reported standard errors σ̂ are
// right and the estimator unbiased, over N seeds of a parameter
//   (a) (N−1) s²/σ̂² ~ χ²(N−1), s the sample sd, so s/σ̂ ∈ [√(χ²_{0.005}/(N−1)), √(χ²_{0.995}/(N−1))];
//   (b) the count of seeds with |θ̂ − θ| ≤ 1.96 σ̂ ~ Binomial(N, 0.95), in its central 99 %;
//   (c) the mean error (θ̄ − θ)/σ̂ ~ N(0, 1/N), so |.| ≤ 2.576/√N.
// Each bound is a 99 % band (quantiles from Boost.Math), so a calibrated fit fails one of the
// ~3 P assertions of a test with probability ≤ 3 P %; the seeds are fixed, so a test that
// passes keeps passing. The full audit with N ≥ 200 is bench/calibration/trace_fits.py.
#include <gtest/gtest.h>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>

#include "identify/identify_test_support.h"
#include "identify/trace_identification.h"
#include "io/csv.h"
#include "io/trace_reader.h"
#include "rig/registry.h"
#include "test_support.h"
#include "tuned_lc/lc_rig.h"
#include "tuned_lc/simulation.h"

namespace maglev::identify {
namespace {

using testing::TempDir;

// name -> (estimate, reported standard error) of one seed's fit.
using Estimates = std::map<std::string, std::pair<double, double>>;

Estimates FreeEstimates(const TraceIdentifyResult& r) {
  EXPECT_TRUE(r.report.converged) << r.report.Summary();
  Estimates out;
  for (const FitParameter& p : r.report.parameters) {
    if (p.fixed) continue;
    EXPECT_TRUE(p.std_error.has_value()) << p.name << "\n" << r.report.Summary();
    out[p.name] = {p.value, p.std_error.value_or(NAN)};
  }
  return out;
}

// Asserts (a)-(c) of the header for each parameter of `truth` over the seeds' `draws`.
void ExpectCalibrated(const std::vector<Estimates>& draws, const std::map<std::string, double>& truth) {
  const double N = static_cast<double>(draws.size());
  const boost::math::chi_squared chi2(N - 1.0);
  const double ratio_lo = std::sqrt(boost::math::quantile(chi2, 0.005) / (N - 1.0));
  const double ratio_hi = std::sqrt(boost::math::quantile(chi2, 0.995) / (N - 1.0));
  const boost::math::binomial binomial(N, 0.95);
  const double cover_lo = boost::math::quantile(binomial, 0.005) / N;
  const double cover_hi = boost::math::quantile(boost::math::complement(binomial, 0.005)) / N;
  const double bias_max = 2.5758 / std::sqrt(N);
  for (const auto& [name, value] : truth) {
    double mean = 0.0, ms_error = 0.0, covered = 0.0;
    for (const Estimates& d : draws) {
      const auto [estimate, error] = d.at(name);
      mean += estimate / N;
      ms_error += error * error / N;
      covered += std::fabs(estimate - value) <= 1.96 * error ? 1.0 : 0.0;
    }
    double ss = 0.0;
    for (const Estimates& d : draws) ss += std::pow(d.at(name).first - mean, 2);
    const double sigma_hat = std::sqrt(ms_error), ratio = std::sqrt(ss / (N - 1.0)) / sigma_hat;
    const double coverage = covered / N, bias = (mean - value) / sigma_hat;
    const std::string what = name + ": sigma_emp/sigma_hat " + std::to_string(ratio) + ", coverage " +
                             std::to_string(coverage) + ", bias " + std::to_string(bias) + " sigma_hat";
    std::printf("%s (N = %d; bands: ratio [%.3f, %.3f], coverage [%.3f, %.3f], |bias| <= %.3f)\n",
                what.c_str(), static_cast<int>(N), ratio_lo, ratio_hi, cover_lo, cover_hi, bias_max);
    EXPECT_GE(ratio, ratio_lo) << what;
    EXPECT_LE(ratio, ratio_hi) << what;
    EXPECT_GE(coverage, cover_lo) << what;
    EXPECT_LE(coverage, cover_hi) << what;
    EXPECT_LE(std::fabs(bias), bias_max) << what;
  }
}

// N seeds of `fit(seed)`.
std::vector<Estimates> Draws(int N, const std::function<Estimates(uint64_t)>& fit) {
  std::vector<Estimates> out;
  for (int s = 1; s <= N; ++s) out.push_back(fit(static_cast<uint64_t>(s)));
  return out;
}

// Writes `columns` (t first) with seeded N(0, sigma²) noise added to the columns in `sigma`
// (index -> sd), and reads it back as a trace of `rig`.
TraceData NoisyTrace(const std::vector<std::string>& names, std::vector<std::vector<double>> columns,
                     const std::map<size_t, double>& sigma, uint64_t seed, const RigDescription& rig,
                     const std::string& path) {
  std::mt19937_64 rng(seed);
  for (const auto& [c, sd] : sigma) {
    std::normal_distribution<double> noise(0.0, sd);
    for (double& v : columns[c])
      if (!std::isnan(v)) v += noise(rng);
  }
  WriteCsv(path, names, columns);
  return ReadTrace(path, rig);
}

TEST(Calibration, TunedLcNoiseFreeFitAt16kHzHasNoRBias) {
  // The audit's setup (bench/calibration/trace_fits.py, case tuned_lc 16 kHz): truth R, C, m a
  // few per cent from Table I, the controlled run from a 2 um gap offset, 40 samples per
  // period, weights sigma_i = 0.01 A, sigma_x = 20 nm; here 0.1 s and noise-free, so the fit's
  // error is its bias. With the cubic spline of e it was +3.2e-4 ohm, 1.0 of the standard error
  // 3.1e-4 ohm of a noisy fit (docs/tuned_lc.md section 11). Expectation: zero within 1e-5 ohm
  // (0.03 sigma): the forward model's floor is 7e-6 ohm at rtol 1e-8 and 3.3e-6 ohm at 1e-10
  // (the reference simulation's own error, lc_identification_test.cc).
  const TunedLcModel start = LoadTunedLcModel(testing::SourcePath("datasets/tuned_lc/jin_higuchi1996.toml"));
  TunedLcModel truth = start;
  truth.nominal.R = 17.1;
  truth.nominal.C = 9.70e-6;
  truth.nominal.m = 1.12;
  TunedLcSimOptions so;
  so.duration = 0.1;
  so.samples_per_period = 40;
  so.initial_gap_offset = 2e-6;
  const TunedLcTrace t = SimulateTunedLc(truth.nominal, truth.gains, so);
  TempDir dir;
  const std::string csv = dir.File("lc.csv");
  WriteCsv(csv, {"t", "e", "i", "x"}, {t.t, t.e, t.i, t.x});
  TunedLcRig rig(start);
  rig.SetOption("gap-offset", {2e-6});
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig.Description());
  o.free = {"R", "C", "m"};
  o.noise = {{"i", 0.01}, {"x", 2e-8}};
  const TraceIdentifyResult r =
      IdentifyTraces(rig, {ReadTrace(csv, rig.Description())}, o);
  ASSERT_TRUE(r.report.converged) << r.report.Summary();
  EXPECT_NEAR(r.report.Parameter("R").value, 17.1, 1e-5) << r.report.Summary();
}

TEST(Calibration, TunedLcRAndMass) {
  // The audit's rig (bench/calibration/trace_fits.py, case tuned_lc 16 kHz): truth R, C, m a
  // few per cent from Table I, the controlled run from a 2 um gap offset at 40 samples per
  // period (16 kHz), e noise-free, σ_i = 0.01 A, σ_x = 20 nm; here 0.05 s (20 periods) with R
  // and m free from Table I, so that N = 60 fits take seconds.
  const TunedLcModel start = LoadTunedLcModel(testing::SourcePath("datasets/tuned_lc/jin_higuchi1996.toml"));
  TunedLcModel truth = start;
  truth.nominal.R = 17.1;
  truth.nominal.C = 9.70e-6;
  truth.nominal.m = 1.12;
  TunedLcSimOptions so;
  so.duration = 0.05;
  so.samples_per_period = 40;
  so.initial_gap_offset = 2e-6;
  const TunedLcTrace t = SimulateTunedLc(truth.nominal, truth.gains, so);
  TunedLcModel fit_start = start;
  fit_start.nominal.C = truth.nominal.C;  // C known: R and m free
  TempDir dir;
  const std::vector<Estimates> draws = Draws(60, [&](uint64_t seed) {
    TunedLcRig rig(fit_start);
    rig.SetOption("gap-offset", {2e-6});
    TraceIdentifyOptions o = DefaultIdentifyOptions(rig.Description());
    o.free = {"R", "m"};
    o.noise = {{"i", 0.01}, {"x", 2e-8}};
    std::vector<TraceData> traces = {NoisyTrace({"t", "e", "i", "x"}, {t.t, t.e, t.i, t.x},
                                                {{2, 0.01}, {3, 2e-8}}, seed, rig.Description(),
                                                dir.File("lc.csv"))};
    return FreeEstimates(IdentifyTraces(rig, std::move(traces), o));
  });
  ExpectCalibrated(draws, {{"R", 17.1}, {"m", 1.12}});
}

TEST(Calibration, ThomsonRingR1AndL1) {
  // The ring of the identification tests (PerturbedTruth, 120 V switch-on), 0.1 s at 5 kHz,
  // i1 with σ = 0.05 A, v noise-free, z not measured (12 camera frames would be too few); R1 and
  // l1 free from Table 1.
  RingModel truth = testing::PerturbedTruth();
  truth.supply.V_rms = 120.0;
  RingSimulationOptions so;
  so.duration = 0.1;
  so.rate = 5000.0;
  so.ode.rtol = 1e-9;
  so.ode.atol = {1e-11};
  const RingSimulationResult sim = SimulateRing(truth, so);
  MeasurementOptions mo;
  mo.channels = {"v", "i1"};
  const MeasuredColumns clean = Measure(sim.trace, mo);  // no noise: added per seed below
  RingModel start = truth;
  const RingModel table1 = testing::Table1();
  start.parameters[kR1] = table1.parameters[kR1];
  start.parameters[kL1] = table1.parameters[kL1];
  TempDir dir;
  const std::vector<Estimates> draws = Draws(200, [&](uint64_t seed) {
    TraceIdentifyOptions o = testing::RingOptions();
    o.free = {"R1", "l1"};
    o.noise = {{"i1", 0.05}};
    std::vector<TraceData> traces = {NoisyTrace(clean.names, clean.columns, {{2, 0.05}},
                                                seed, RingRigEntry().description, dir.File("ring.csv"))};
    return FreeEstimates(testing::IdentifyRing(start, std::move(traces), o));
  });
  ExpectCalibrated(draws, {{"R1", 10.6}, {"l1", 35.2e-3}});
}

TEST(Calibration, SensorGainAndOffsetOnTheTestRig) {
  // The RL spring-mass test rig (tests/rig/rl_spring_rig.cc) with a current sensor of gain
  // 1.02 and offset 10 mA: i.gain and i.offset free beside R and k (the sensor parameters of
  // trace_identification.h; the gain in log, the offset in the linear coordinate).
  const char truth_model[] = "system = \"rl_spring\"\n[parameters]\nR = 2.0\nL0 = 0.01\nx0 = 0.02\n"
                             "m = 0.05\nk = 500.0\nc = 0.5\ny_offset = 1e-3\n";
  const char start_model[] = "system = \"rl_spring\"\n[parameters]\nR = 2.1\nL0 = 0.01\nx0 = 0.02\n"
                             "m = 0.05\nk = 480.0\nc = 0.5\ny_offset = 1e-3\n";
  TempDir dir;
  std::unique_ptr<Rig> truth = LoadRig(dir.File("truth.toml", truth_model));
  TraceData input;  // 2 V step with a 1.2 V, 7 Hz sine, 0.5 s at 2 kHz (as rig_engine_test.cc)
  auto u = std::make_shared<Waveform>();
  for (int k = 0; k <= 1000; ++k) {
    const double tk = k / 2000.0;
    input.t.push_back(tk);
    u->t.push_back(tk);
    u->v.push_back(2.0 + 1.2 * std::sin(2.0 * M_PI * 7.0 * tk));
  }
  u->FitCubicSpline();
  input.input = u;
  input.file = "input";
  std::vector<TraceData> inputs = {input};
  std::vector<std::string> notes;
  truth->Prepare(inputs, 1e-10, &notes);
  FittedTrace sim = SimulateTrace(*truth, inputs[0], {});
  for (double& i : sim.columns[2]) i = 1.02 * i + 0.01;  // the sensor
  const std::string start_file = dir.File("start.toml", start_model);
  const std::vector<Estimates> draws = Draws(100, [&](uint64_t seed) {
    std::unique_ptr<Rig> rig = LoadRig(start_file);
    TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
    o.free = {"R", "k", "i.gain", "i.offset"};
    o.noise = {{"i", 2e-3}, {"y", 2e-6}};
    std::vector<TraceData> traces = {NoisyTrace(sim.names, sim.columns, {{2, 2e-3}, {3, 2e-6}}, seed,
                                                rig->Description(), dir.File("rl.csv"))};
    return FreeEstimates(IdentifyTraces(*rig, std::move(traces), o));
  });
  ExpectCalibrated(draws, {{"R", 2.0}, {"k", 500.0}, {"i.gain", 1.02}, {"i.offset", 0.01}});
}

}  // namespace
}  // namespace maglev::identify
