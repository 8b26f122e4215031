// The tuned-LC identification: its forward sensitivities against central finite differences
// of whole simulations (in this test only), its forward model against SimulateTunedLc,
// recovery of known parameters from a noisy synthetic trace, and `maglev simulate` /
// `maglev identify` on a tuned_lc model end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "common/errors.h"
#include "identify/lc_identification.h"
#include "identify/lc_sensitivity.h"
#include "io/csv.h"
#include "test_support.h"
#include "tuned_lc/dynamics.h"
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
  OdeOptions ode;
  ode.rtol = 1e-10;
  const LcSensitivityResult s = SimulateLcSensitivities(model.nominal, kAllSlots, Sinusoid(model.nominal),
                                                        so.initial_gap_offset, ref.t, ode);
  double excursion = 0.0;
  for (double x : ref.x) excursion = std::max(excursion, std::fabs(x - model.nominal.x_e));
  ASSERT_GT(excursion, 1e-6);  // the unstable rig grows from its 1 um offset
  for (size_t k = 0; k < ref.t.size(); ++k) {
    EXPECT_NEAR(s.outputs[2 * k + kLcOutI], ref.i[k], 1e-6) << ref.t[k];
    EXPECT_NEAR(s.outputs[2 * k + kLcOutX], ref.x[k], 1e-5 * excursion) << ref.t[k];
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
  OdeOptions tight;
  tight.rtol = 1e-11;
  const double offset = 2e-6;
  const LcSensitivityResult s = SimulateLcSensitivities(p, kAllSlots, Sinusoid(p), offset, times, tight);
  const size_t P = kAllSlots.size();
  const double h = 1e-4;
  const double scale[2] = {3.0, p.x_e};  // |i| <= 2.4 A; x ~ x_e
  for (size_t j = 0; j < P; ++j) {
    TunedLcParameters plus = p, minus = p;
    auto at = [](TunedLcParameters& q, int slot) -> double& {
      switch (slot) {
        case kLcR: return q.R;
        case kLcC: return q.C;
        case kLcLinf: return q.inductance.L_inf;
        case kLcK1: return q.inductance.k1;
        case kLcK2: return q.inductance.k2;
        case kLcMass: return q.m;
        default: return q.K_s;
      }
    };
    at(plus, kAllSlots[j]) *= std::exp(h);
    at(minus, kAllSlots[j]) *= std::exp(-h);
    const LcSensitivityResult a = SimulateLcSensitivities(plus, kAllSlots, Sinusoid(p), offset, times, tight, false);
    const LcSensitivityResult b = SimulateLcSensitivities(minus, kAllSlots, Sinusoid(p), offset, times, tight, false);
    for (size_t c = 0; c < 2; ++c) {
      double peak = 0.0, worst = 0.0;
      for (size_t k = 0; k < times.size(); ++k) {
        const double fd = (a.outputs[2 * k + c] - b.outputs[2 * k + c]) / (2.0 * h);
        const double exact = s.sensitivities[(2 * k + c) * P + j];
        peak = std::max(peak, std::fabs(fd));
        worst = std::max(worst, std::fabs(exact - fd));
      }
      // Every parameter moves both outputs (through the orbit and the spring preload).
      EXPECT_GT(peak, 0.0) << "slot " << kAllSlots[j] << " output " << c;
      EXPECT_LE(worst, 1e-5 * peak + 20.0 * tight.rtol * scale[c] / h)
          << "d output" << c << " / d log p(slot " << kAllSlots[j] << "): worst " << worst
          << ", column peak " << peak;
    }
  }
}

// A noisy synthetic trace of `truth` with the model file's controller (sign -1, Table I gains,
// growing at +4.7 1/s, docs/tuned_lc.md section 6), 40 samples per period, e noise-free.
// (At 20 per period the spline of e errs by (5/384)(w h)^4 = 1.3e-4 of the carrier, which
// shifts the mean force and so the gap by ~1e-7 m: chi²/n of x was 1.97 instead of 1.)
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
  LcIdentifyOptions o;
  o.free = {"R", "C", "m"};
  o.noise = {{"i", sigma_i}, {"x", sigma_x}};
  o.initial_gap_offset = 2e-6;
  std::vector<LcTraceData> traces = {LoadLcTrace(trace)};
  const LcIdentifyResult r = IdentifyTunedLc(start, std::move(traces), o);
  const FitReport& rep = r.report;
  ASSERT_TRUE(rep.converged) << rep.Summary();
  // The noise levels are the true ones, so at the truth chi²/n ≈ 1; a fit that explains the
  // data has chi²/n within a few 1/sqrt(n) (n = 2001) of 1.
  for (const ChannelStatistics& c : rep.channels) EXPECT_NEAR(c.chi2_per_sample, 1.0, 0.15) << c.channel;
  const std::pair<const char*, double> expected[] = {{"R", 17.1}, {"C", 9.70e-6}, {"m", 1.12}};
  for (const auto& [name, value] : expected) {
    const FitParameter& p = rep.Parameter(name);
    ASSERT_TRUE(p.std_error) << name << "\n" << rep.Summary();
    // The truth within 4 reported standard errors (issue 4).
    EXPECT_LT(std::fabs(p.value - value), 4.0 * *p.std_error) << name << "\n" << rep.Summary();
    // And the standard error is small enough for that to mean something: well below the
    // 3-5 % by which the start differs from the truth.
    EXPECT_LT(*p.std_error, 0.01 * value) << name << "\n" << rep.Summary();
  }
  EXPECT_TRUE(rep.Parameter("k1").fixed);
}

TEST(LcIdentification, RejectsRingParametersAndChannels) {
  TempDir dir;
  const TunedLcModel model = LoadTunedLcModel(kLcModel);
  const std::string trace = WriteLcTrace(model, 0.01, 2e-8, dir.File("lc.csv"));
  LcIdentifyOptions o;
  o.free = {"alpha1"};
  std::vector<LcTraceData> traces = {LoadLcTrace(trace)};
  try {  // message text: ResolveFree in lc_identification.cc
    IdentifyTunedLc(model, traces, o);
    ADD_FAILURE() << "alpha1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'alpha1'"), std::string::npos) << e.what();
  }
  // A ring trace's column in an LC trace (LoadLcTrace's message).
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
