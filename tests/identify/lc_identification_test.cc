// The tuned-LC identification: its forward sensitivities against central finite differences
// of whole simulations (in this test only), its forward model against SimulateTunedLc,
// recovery of known parameters from a noisy synthetic trace, and `maglev simulate` /
// `maglev identify` on a tuned_lc model end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "common/errors.h"
#include "identify/trace_identification.h"
#include "io/trace_reader.h"
#include "io/csv.h"
#include "test_support.h"
#include "tuned_lc/dynamics.h"
#include "tuned_lc/lc_rig.h"
#include "tuned_lc/simulation.h"
#include "tuned_lc/static_state.h"

namespace maglev::identify {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kLcModel = SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
const std::vector<int> kAllSlots = {kLcR, kLcC, kLcLinf, kLcK1, kLcK2, kLcMass, kLcKs};
constexpr size_t kOutI = 1, kOutX = 2;  // the rig's outputs e, i, x

// The constant-amplitude supply of the uncontrolled rig, E_e sin(wt).
std::function<double(double)> Sinusoid(const TunedLcParameters& p) {
  const double E = p.E, w = 2.0 * M_PI * p.f;
  return [E, w](double t) { return E * std::sin(w * t); };
}

std::vector<double> Times(double duration, int n) {
  std::vector<double> t;
  for (int k = 0; k <= n; ++k) t.push_back(duration * k / n);
  return t;
}

// The tuned-LC rig's trace reader, defaults and identification (gap offset: --gap-offset).
TraceData LoadLcTrace(const std::string& path) { return ReadTrace(path, TunedLcRigEntry().description); }
TraceIdentifyOptions LcOptions() { return DefaultIdentifyOptions(TunedLcRigEntry().description); }
TraceIdentifyResult IdentifyTunedLc(const TunedLcModel& model, std::vector<TraceData> traces,
                                    const TraceIdentifyOptions& o, double gap_offset = 1e-6) {
  TunedLcRig rig(model);
  rig.SetOption("gap-offset", {gap_offset});
  return IdentifyTraces(rig, std::move(traces), o);
}

// The rig's forward model of `p` driven by `supply`, every slot free (kAllSlots order).
OutputRun SimulateLc(const TunedLcParameters& p, const std::function<double(double)>& supply,
                     double gap_offset, const std::vector<double>& times, double rtol,
                     bool sensitivities = true) {
  TunedLcModel model;
  model.nominal = p;
  TunedLcRig rig(model);
  rig.SetOption("gap-offset", {gap_offset});
  std::vector<TraceData> none;
  std::vector<std::string> notes;
  rig.Prepare(none, rtol, &notes);
  FreeParameters free;
  for (const ParameterSlot& s : rig.Parameters()) {
    free.slots.push_back(s);
    free.values.push_back(rig.Value(s.slot));
  }
  return rig.SimulateDriven(supply, free, times, sensitivities);
}

TEST(LcSensitivity, ForwardModelIsSimulateTunedLc) {
  // Same right-hand side (dynamics.h), same start: uncontrolled, the trajectories agree to the
  // integration error. The reference's is the larger: its fixed velocity tolerance
  // 1e-10 x_e w = 3.5e-10 m/s against velocities ~1e-3 m/s leaves ~3e-6 of the gap excursion
  // (measured: 3.0e-11 m of 1.1e-5 m, the same with both rtols at 1e-12), so the gap must
  // agree to 1e-5 of its peak excursion, and the current to 1e-6 A of 2.4 A.
  const TunedLcModel model = LoadTunedLcModel(kLcModel);
  TunedLcSimOptions so;
  so.duration = 0.1;
  so.samples_per_period = 4;
  const TunedLcTrace ref = SimulateTunedLc(model.nominal, std::nullopt, so);
  const OutputRun s = SimulateLc(model.nominal, Sinusoid(model.nominal), so.initial_gap_offset, ref.t, 1e-10);
  double excursion = 0.0;
  for (double x : ref.x) excursion = std::max(excursion, std::fabs(x - model.nominal.x_e));
  ASSERT_GT(excursion, 1e-6);  // the unstable rig grows from its 1 um offset
  for (size_t k = 0; k < ref.t.size(); ++k) {
    EXPECT_NEAR(s.Value(k, kOutI), ref.i[k], 1e-6) << ref.t[k];
    EXPECT_NEAR(s.Value(k, kOutX), ref.x[k], 1e-5 * excursion) << ref.t[k];
  }
}

TEST(LcSensitivity, MatchesCentralDifferences) {
  // Central differences in θ = log p with h = 1e-4: truncation O(h²) ~ 1e-8 of the column,
  // plus the integration noise of the two runs, ~ rtol |y| / h (with a factor 20 for its
  // growth over the run). Tolerance: 1e-5 of each column's peak on top of that (measured:
  // 2.4e-6 of the peak for i, 2.5e-5 of the peak, i.e. within the integration term, for x).
  const TunedLcModel model = LoadTunedLcModel(kLcModel);
  const TunedLcParameters& p = model.nominal;
  const std::vector<double> times = Times(0.08, 160);  // 32 carrier periods, 5 samples each
  const double rtol = 1e-11;
  const double offset = 2e-6;
  const OutputRun s = SimulateLc(p, Sinusoid(p), offset, times, rtol);
  const size_t P = kAllSlots.size();
  const double h = 1e-4;
  const double scale[2] = {3.0, p.x_e};  // |i| <= 2.4 A; x ~ x_e
  for (size_t j = 0; j < P; ++j) {
    TunedLcParameters plus = p, minus = p;
    TunedLcSlotValue(plus, kAllSlots[j]) *= std::exp(h);
    TunedLcSlotValue(minus, kAllSlots[j]) *= std::exp(-h);
    const OutputRun a = SimulateLc(plus, Sinusoid(p), offset, times, rtol, false);
    const OutputRun b = SimulateLc(minus, Sinusoid(p), offset, times, rtol, false);
    for (size_t c = 0; c < 2; ++c) {
      double peak = 0.0, worst = 0.0;
      for (size_t k = 0; k < times.size(); ++k) {
        const double fd = (a.Value(k, kOutI + c) - b.Value(k, kOutI + c)) / (2.0 * h);
        const double exact = s.Sensitivity(k, kOutI + c)[j];
        peak = std::max(peak, std::fabs(fd));
        worst = std::max(worst, std::fabs(exact - fd));
      }
      // Every parameter moves both outputs (through the orbit and the spring preload).
      EXPECT_GT(peak, 0.0) << "slot " << kAllSlots[j] << " output " << c;
      EXPECT_LE(worst, 1e-5 * peak + 20.0 * rtol * scale[c] / h)
          << "d output" << c << " / d log p(slot " << kAllSlots[j] << "): worst " << worst
          << ", column peak " << peak;
    }
  }
}

// A noisy synthetic trace of `truth` with the model file's controller (sign -1, Table I gains,
// growing at +4.7 1/s, docs/tuned_lc.md section 6), 40 samples per period, e noise-free.
// (e drives the model through the rig's carrier interpolation, docs/tuned_lc.md section 11.)
std::string WriteLcTrace(const TunedLcModel& truth, double sigma_i, double sigma_x,
                         const std::string& path) {
  TunedLcSimOptions so;
  so.duration = 0.25;
  so.samples_per_period = 40;
  so.initial_gap_offset = 2e-6;
  const TunedLcTrace t = SimulateTunedLc(truth.nominal, truth.gains, so);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> ni(0.0, sigma_i), nx(0.0, sigma_x);
  std::vector<double> i = t.i, x = t.x;
  for (double& v : i) v += ni(rng);
  for (double& v : x) v += nx(rng);
  WriteCsv(path, {"t", "e", "i", "x"}, {t.t, t.e, i, x});
  return path;
}

TEST(LcIdentification, RecoversRCAndMassWithinFourSigma) {
  TempDir dir;
  const TunedLcModel start = LoadTunedLcModel(kLcModel);
  TunedLcModel truth = start;  // a few per cent from Table I
  truth.nominal.R = 17.1;
  truth.nominal.C = 9.70e-6;
  truth.nominal.m = 1.12;
  const double sigma_i = 0.01, sigma_x = 2e-8;  // A, m
  const std::string trace = WriteLcTrace(truth, sigma_i, sigma_x, dir.File("lc.csv"));
  TraceIdentifyOptions o = LcOptions();
  const double gap = 2e-6;  // --gap-offset
  o.free = {"R", "C", "m"};
  o.noise = {{"i", sigma_i}, {"x", sigma_x}};
  std::vector<TraceData> traces = {LoadLcTrace(trace)};
  const TraceIdentifyResult r = IdentifyTunedLc(start, std::move(traces), o, gap);
  const FitReport& rep = r.report;
  ASSERT_TRUE(rep.converged) << rep.Summary();
  // The noise levels are the true ones, so at the truth chi²/n ≈ 1; a fit that explains the
  // data has chi²/n within a few 1/sqrt(n) (n = 2001) of 1.
  for (const ChannelStatistics& c : rep.channels) EXPECT_NEAR(c.chi2_per_sample, 1.0, 0.15) << c.channel;
  const std::pair<const char*, double> expected[] = {{"R", 17.1}, {"C", 9.70e-6}, {"m", 1.12}};
  for (const auto& [name, value] : expected) {
    const FitParameter& p = rep.Parameter(name);
    ASSERT_TRUE(p.std_error) << name << "\n" << rep.Summary();
    // The truth within 4 reported standard errors.
    EXPECT_LT(std::fabs(p.value - value), 4.0 * *p.std_error) << name << "\n" << rep.Summary();
    // And the standard error is small enough for that to mean something: well below the
    // 3-5 % by which the start differs from the truth.
    EXPECT_LT(*p.std_error, 0.01 * value) << name << "\n" << rep.Summary();
  }
  EXPECT_TRUE(rep.Parameter("k1").fixed);
}

TEST(LcIdentification, ALogThatStartsMidRunIsFittedWithItsInitialState) {
  // The trace of RecoversRCAndMassWithinFourSigma kept from 0.1 s on, when the gap has grown
  // from its 2 µm start: with --initial-state fit (every state from the rig's orbit start, x
  // from its first samples) R, C and m are within 4σ̂ of the truth, and so is the initial gap
  // (the noise-free simulation's x at the first kept row).
  TempDir dir;
  const TunedLcModel start = LoadTunedLcModel(kLcModel);
  TunedLcModel truth = start;
  truth.nominal.R = 17.1;
  truth.nominal.C = 9.70e-6;
  truth.nominal.m = 1.12;
  const double sigma_i = 0.01, sigma_x = 2e-8;  // A, m
  const std::string full = WriteLcTrace(truth, sigma_i, sigma_x, dir.File("lc.csv"));
  const CsvTable table = ReadCsv(full);
  const double cut = 0.1;
  std::vector<std::vector<double>> kept(4);
  for (size_t r = 0; r < table.columns[0].size(); ++r)
    if (table.columns[0][r] >= cut)
      for (size_t c = 0; c < 4; ++c) kept[c].push_back(table.columns[c][r]);
  WriteCsv(dir.File("mid.csv"), {"t", "e", "i", "x"}, kept);
  TunedLcSimOptions so;
  so.duration = 0.25;
  so.samples_per_period = 40;
  so.initial_gap_offset = 2e-6;
  const TunedLcTrace noise_free = SimulateTunedLc(truth.nominal, truth.gains, so);
  size_t first = 0;
  while (noise_free.t[first] < cut) ++first;
  TraceIdentifyOptions o = LcOptions();
  o.free = {"R", "C", "m"};
  o.noise = {{"i", sigma_i}, {"x", sigma_x}};
  o.initial_state = {"q", "lambda", "x", "xdot"};
  const FitReport rep = IdentifyTunedLc(start, {LoadLcTrace(dir.File("mid.csv"))}, o, 2e-6).report;
  const std::pair<const char*, double> expected[] = {
      {"R", 17.1}, {"C", 9.70e-6}, {"m", 1.12}, {"x0.x[1]", noise_free.x[first]}};
  for (const auto& [name, value] : expected) {
    const FitParameter& p = rep.Parameter(name);
    ASSERT_TRUE(p.std_error) << name << "\n" << rep.Summary();
    EXPECT_LT(std::fabs(p.value - value), 4.0 * *p.std_error) << name << "\n" << rep.Summary();
  }
  // Started on the orbit at the model's gap instead, the same data are not explained.
  TraceIdentifyOptions from_orbit = o;
  from_orbit.initial_state.clear();
  const FitReport orbit = IdentifyTunedLc(start, {LoadLcTrace(dir.File("mid.csv"))}, from_orbit, 2e-6).report;
  EXPECT_TRUE(std::any_of(orbit.identifiability.begin(), orbit.identifiability.end(),
                          [](const IdentifiabilityWarning& w) { return w.kind == "misfit"; }))
      << orbit.Summary();
}

TEST(LcIdentification, CauchyLossRejectsOutliersThatBiasPlainLeastSquares) {
  // 5 % of the current samples 30 % too large (gain glitches: up to 70 sigma). Plain least
  // squares fits a larger current, i.e. a smaller impedance, and moves R by many standard
  // errors; the Cauchy loss (scale 3 sigma) caps each outlier's pull, so R comes back within
  // 4 standard errors of the truth (the expectation: the simulated truth).
  TempDir dir;
  const TunedLcModel start = LoadTunedLcModel(kLcModel);
  TunedLcModel truth = start;
  truth.nominal.R = 17.1;
  const double sigma_i = 0.01, sigma_x = 2e-8;
  const std::string clean = WriteLcTrace(truth, sigma_i, sigma_x, dir.File("clean.csv"));
  CsvTable t = ReadCsv(clean);
  std::vector<double>& i = t.columns[*t.Find("i")];
  std::mt19937_64 rng(3);  // at random rows, hence at every phase of the carrier
  std::bernoulli_distribution glitch(0.05);
  for (double& v : i)
    if (glitch(rng)) v *= 1.3;
  const std::string spiked = dir.File("spiked.csv");  // without x, which would pin R by itself
  WriteCsv(spiked, {"t", "e", "i"}, {t.columns[*t.Find("t")], t.columns[*t.Find("e")], i});
  TraceIdentifyOptions o = LcOptions();
  const double gap = 2e-6;  // --gap-offset
  o.free = {"R"};
  o.noise = {{"i", sigma_i}, {"x", sigma_x}};
  const FitReport plain = IdentifyTunedLc(start, {LoadLcTrace(spiked)}, o, gap).report;
  o.loss = "cauchy";
  const FitReport robust = IdentifyTunedLc(start, {LoadLcTrace(spiked)}, o, gap).report;
  const FitParameter& rp = plain.Parameter("R");
  const FitParameter& rr = robust.Parameter("R");
  ASSERT_TRUE(rp.std_error && rr.std_error);
  EXPECT_GT(std::fabs(rp.value - 17.1), 4.0 * *rp.std_error) << plain.Summary();
  EXPECT_LT(std::fabs(rr.value - 17.1), 4.0 * *rr.std_error) << robust.Summary();
}

TEST(LcIdentification, MultiStartIsSeededAndEveryStartFindsTheOptimum) {
  // R alone is a one-dimensional, well-posed fit: every converged start from the seeded
  // perturbations (sd 0.3 in log R) ends at start 0's optimum (to the solver's tolerance),
  // and the same seed gives the same starts.
  TempDir dir;
  const TunedLcModel start = LoadTunedLcModel(kLcModel);
  TunedLcModel truth = start;
  truth.nominal.R = 17.1;
  const std::string trace = WriteLcTrace(truth, 0.01, 2e-8, dir.File("lc.csv"));
  TraceIdentifyOptions o = LcOptions();
  const double gap = 2e-6;  // --gap-offset
  o.free = {"R"};
  o.noise = {{"i", 0.01}, {"x", 2e-8}};
  o.starts = 3;
  o.seed = 11;
  const TraceIdentifyResult a = IdentifyTunedLc(start, {LoadLcTrace(trace)}, o, gap);
  const TraceIdentifyResult b = IdentifyTunedLc(start, {LoadLcTrace(trace)}, o, gap);
  ASSERT_EQ(a.report.starts.size(), 3u);
  EXPECT_NEAR(a.report.starts[0].start[0], 16.4, 1e-12 * 16.4);  // start 0: the model file (Table I)
  for (size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(a.report.starts[s].start, b.report.starts[s].start) << s;
    if (s > 0) {
      EXPECT_GT(std::fabs(a.report.starts[s].start[0] - 16.4), 1e-3) << s;
    }
    ASSERT_TRUE(a.report.starts[s].converged) << a.report.starts[s].message;
    EXPECT_NEAR(a.report.starts[s].final[0], a.report.starts[0].final[0], 1e-6 * 17.1) << s;
  }
}

TEST(LcIdentification, RobustSetsFollowTheFitWhereTheyDoNotOverride) {
  // A set overriding m and scaling k1 by 1.1 (docs/tuned_lc.md section 8): after fitting R and
  // k1 the set keeps m = 1.2, takes the fitted R, and keeps k1 at 1.1 times the fitted k1.
  TempDir dir;
  const std::string path = dir.File(
      "robust.toml", ReadFile(kLcModel) + "\n[robust.sets.1]\nm = 1.2\nk1_scale = 1.1\n");
  const TunedLcModel start = LoadTunedLcModel(path);
  TunedLcModel truth = start;
  truth.nominal.R = 17.1;
  const std::string trace = WriteLcTrace(truth, 0.01, 2e-8, dir.File("lc.csv"));
  TraceIdentifyOptions o = LcOptions();
  const double gap = 2e-6;  // --gap-offset
  o.free = {"R", "k1"};
  o.noise = {{"i", 0.01}, {"x", 2e-8}};
  const TraceIdentifyResult r = IdentifyTunedLc(start, {LoadLcTrace(trace)}, o, gap);
  const TunedLcModel fitted = TunedLcRig(start).Fitted(r.fitted);
  ASSERT_EQ(fitted.robust_sets.size(), 1u);
  const TunedLcParameters& set = fitted.robust_sets[0].parameters;
  const TunedLcParameters& fit = fitted.nominal;
  EXPECT_NE(fit.R, start.nominal.R);
  EXPECT_EQ(set.R, fit.R);
  EXPECT_EQ(set.m, 1.2);
  EXPECT_NEAR(set.inductance.k1, 1.1 * fit.inductance.k1, 1e-15 * fit.inductance.k1);
}

TEST(LcIdentification, RejectsRingParametersAndChannels) {
  TempDir dir;
  const TunedLcModel model = LoadTunedLcModel(kLcModel);
  const std::string trace = WriteLcTrace(model, 0.01, 2e-8, dir.File("lc.csv"));
  TraceIdentifyOptions o = LcOptions();
  const double gap = 1e-6;
  o.free = {"alpha1"};
  std::vector<TraceData> traces = {LoadLcTrace(trace)};
  try {  // message text: ResolveFree in trace_identification.cc
    IdentifyTunedLc(model, traces, o, gap);
    ADD_FAILURE() << "alpha1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'alpha1'"), std::string::npos) << e.what();
  }
  // A ring trace's column in an LC trace (ReadTrace's message).
  const std::string ring = dir.File("ring.csv", "t,e,i,z\n0,0,1,0\n");
  try {
    LoadLcTrace(ring);
    ADD_FAILURE() << "a z column accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'z' is a thomson_ring channel"), std::string::npos) << e.what();
  }
}

TEST(LcCli, SimulateWritesTEIXAndIdentifyRunsOnIt) {
  TempDir dir;
  const std::string out = dir.File("lc.csv");
  const auto sim = RunMaglev("simulate --model " + kLcModel + " --duration 0.05 --out " + out);
  ASSERT_EQ(sim.status, 0) << sim.output;
  const CsvTable t = ReadCsv(out);
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "e", "i", "x"}));
  EXPECT_EQ(t.rows(), 801u);  // default rate 40 f = 16 kHz over 0.05 s, both ends
  // Row 0: e = E(0) sin 0 = 0, and the circuit on its orbit, i(0) = B_e = -0.8903 A (eq 9,
  // docs/tuned_lc.md section 2); x(0) = x_e + 1 um (the default gap offset).
  EXPECT_NEAR(t.columns[*t.Find("e")][0], 0.0, 1e-12);
  EXPECT_NEAR(t.columns[*t.Find("i")][0], -0.8903, 1e-4);
  EXPECT_NEAR(t.columns[*t.Find("x")][0], 1.4e-3 + 1e-6, 1e-12);
  // Row 1 is 1/16000 s later (the rate).
  EXPECT_NEAR(t.columns[*t.Find("t")][1], 1.0 / 16000.0, 1e-12);

  // identify on the noise-free trace from the model itself: converges at the model's R.
  const std::string json = dir.File("r.json");
  const auto id = RunMaglev("identify --model " + kLcModel + " --trace " + out +
                            " --free R,C --noise i=0.001,x=1e-9 --json " + json);
  ASSERT_EQ(id.status, 0) << id.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_NEAR(j["parameters"]["R"]["value"].get<double>(), 16.4, 1e-3 * 16.4);  // Table I
  EXPECT_FALSE(j["parameters"]["R"]["std_error"].is_null());
  EXPECT_TRUE(j["parameters"]["m"]["fixed"].get<bool>());
}

TEST(LcCli, IdentifyWritesTheFittedModelAndTraces) {
  // The files are checked against the results JSON of the same run: the written model holds
  // the fitted R, and the rms of (fitted i - measured i) recomputed from the two CSVs is the
  // reported rms residual of i.
  TempDir dir;
  const std::string trace = dir.File("lc.csv");
  ASSERT_EQ(RunMaglev("simulate --model " + kLcModel + " --duration 0.05 --out " + trace).status, 0);
  CsvTable measured = ReadCsv(trace);
  std::vector<double>& i = measured.columns[*measured.Find("i")];
  for (size_t k = 0; k < i.size(); ++k) i[k] *= 1.0 + 0.002 * std::sin(0.37 * static_cast<double>(k));
  WriteCsv(trace, measured.names, measured.columns);
  const std::string json = dir.File("r.json"), model = dir.File("fitted.toml"),
                    fitted = dir.File("fitted");
  const auto id = RunMaglev("identify --model " + kLcModel + " --trace " + trace +
                            " --free R --noise i=0.001,x=1e-9 --starts 2 --json " + json +
                            " --out-model " + model + " --fitted-traces " + fitted);
  ASSERT_EQ(id.status, 0) << id.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["starts"].size(), 2u);
  const double R = j["parameters"]["R"]["value"].get<double>();
  EXPECT_NEAR(LoadTunedLcModel(model).nominal.R, R, 1e-12 * R);
  const CsvTable f = ReadCsv(fitted + "/lc_fit.csv");
  EXPECT_EQ(f.names, (std::vector<std::string>{"t", "e", "i", "x"}));
  ASSERT_EQ(f.rows(), measured.rows());
  double sse = 0.0;
  for (size_t k = 0; k < i.size(); ++k) sse += std::pow(f.columns[*f.Find("i")][k] - i[k], 2);
  double reported = -1.0;
  for (const auto& c : j["statistics"]["channels"])
    if (c["channel"] == "i") reported = c["rms_residual"].get<double>();
  EXPECT_NEAR(std::sqrt(sse / static_cast<double>(i.size())), reported, 1e-9 * reported);
}

TEST(LcCli, SimulateNoiseIsSeededWithTheGivenSpread) {
  // The noisy trace minus the noise-free one is the added noise: same seed, same draws; its sd
  // is the requested 0.01 A within 4 standard errors of a sample sd (sd/sqrt(2N)), and x, not
  // listed in --noise, is untouched.
  TempDir dir;
  const std::string clean = dir.File("clean.csv"), a = dir.File("a.csv"), b = dir.File("b.csv");
  const std::string run = "simulate --model " + kLcModel + " --duration 0.05 --out ";
  ASSERT_EQ(RunMaglev(run + clean).status, 0);
  ASSERT_EQ(RunMaglev(run + a + " --noise i=0.01 --seed 3").status, 0);
  ASSERT_EQ(RunMaglev(run + b + " --noise i=0.01 --seed 3").status, 0);
  const CsvTable c = ReadCsv(clean), na = ReadCsv(a), nb = ReadCsv(b);
  ASSERT_EQ(na.rows(), c.rows());
  const std::vector<double>&ic = c.columns[*c.Find("i")], &ia = na.columns[*na.Find("i")];
  EXPECT_EQ(ia, nb.columns[*nb.Find("i")]);
  EXPECT_EQ(c.columns[*c.Find("x")], na.columns[*na.Find("x")]);
  double sum2 = 0.0;
  for (size_t k = 0; k < ic.size(); ++k) sum2 += (ia[k] - ic[k]) * (ia[k] - ic[k]);
  const double n = static_cast<double>(ic.size());
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 4.0 * 0.01 / std::sqrt(2.0 * n));
  // The ring's camera channel does not exist here (Measure in identify/measurement_noise.cc).
  const auto bad = RunMaglev(run + a + " --noise z=0.001");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("a tuned_lc trace has no channel 'z'"), std::string::npos) << bad.output;
}

TEST(LcCli, BadInputExitsWithStatusTwo) {
  TempDir dir;
  const std::string out = dir.File("lc.csv");
  // 2 kHz is 5 samples per 400 Hz period: rejected (RunSimulateTunedLc).
  const auto slow = RunMaglev("simulate --model " + kLcModel + " --rate 2000 --out " + out);
  EXPECT_EQ(slow.status, 2);
  EXPECT_NE(slow.output.find("does not resolve the 400 Hz carrier"), std::string::npos) << slow.output;
  ASSERT_EQ(RunMaglev("simulate --model " + kLcModel + " --duration 0.02 --out " + out).status, 0);
  // A ring-only parameter name on an LC model (ResolveFree's message).
  const auto ring = RunMaglev("identify --model " + kLcModel + " --trace " + out + " --free alpha1");
  EXPECT_EQ(ring.status, 2);
  EXPECT_NE(ring.output.find("unknown parameter 'alpha1'"), std::string::npos) << ring.output;
  // A channel the LC model lacks in --noise.
  const auto noise = RunMaglev("identify --model " + kLcModel + " --trace " + out + " --free R --noise z=1");
  EXPECT_EQ(noise.status, 2);
  EXPECT_NE(noise.output.find("no channel 'z'"), std::string::npos) << noise.output;
}

}  // namespace
}  // namespace maglev::identify
