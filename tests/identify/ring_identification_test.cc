// Trace identification: recovery of known parameters from noisy synthetic transients (single
// and joint fits), each within 4 reported standard errors; identifiability warnings that
// fire for a real rank deficiency and not for a well-posed fit; bad input; non-convergence.
#include "identify/trace_identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "common/errors.h"
#include "identify_test_support.h"

namespace maglev::identify {
namespace {

using testing::IdentifyRing;
using testing::LoadRingTrace;
using testing::PerturbedTruth;
using testing::TempDir;
using testing::TraceSpec;
using testing::WriteSyntheticTrace;

// The truth with the free parameters reset to Table 1 (the fit's starting point).
RingModel StartModel(const std::vector<int>& free_slots) {
  RingModel start = PerturbedTruth();
  const RingModel table1 = testing::Table1();
  for (int s : free_slots) start.parameters[static_cast<size_t>(s)] = table1.parameters[static_cast<size_t>(s)];
  return start;
}

void ExpectWithin4Sigma(const FitReport& r, const std::string& name, double truth) {
  const FitParameter& p = r.Parameter(name);
  ASSERT_TRUE(p.std_error.has_value()) << name << " has no standard error";
  EXPECT_LE(std::fabs(p.value - truth), 4.0 * *p.std_error)
      << name << " = " << p.value << " +- " << *p.std_error << ", truth " << truth;
}

bool HasWarning(const FitReport& r, const std::string& kind) {
  for (const IdentifiabilityWarning& w : r.identifiability)
    if (w.kind == kind) return true;
  return false;
}

std::string Warnings(const FitReport& r) {
  std::string s;
  for (const IdentifiabilityWarning& w : r.identifiability) s += w.kind + ": " + w.message + "\n";
  return s;
}

class RingIdentification : public ::testing::Test {
 protected:
  TempDir dir_;
  std::string Trace(const std::string& name, const TraceSpec& spec) {
    return WriteSyntheticTrace(PerturbedTruth(), spec, dir_.File(name));
  }
};

TEST_F(RingIdentification, SingleTraceRecoversTheTruthWithin4Sigma) {
  // 170 V, 1 s, i1 and v at 5 kHz, z at 120 fps; five free parameters from Table 1.
  TraceSpec spec;
  spec.V_rms = 170.0;
  const std::vector<TraceData> traces = {LoadRingTrace(Trace("a.csv", spec))};
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1", "beta", "alpha1", "beta1"};
  const TraceIdentifyResult r = IdentifyRing(StartModel({kR1, kL1, kBeta, kMz0, kMz2}), traces, o);
  const RingModel truth = PerturbedTruth();
  ExpectWithin4Sigma(r.report, "R1", truth.parameters[kR1]);
  ExpectWithin4Sigma(r.report, "l1", truth.parameters[kL1]);
  ExpectWithin4Sigma(r.report, "beta", truth.parameters[kBeta]);
  ExpectWithin4Sigma(r.report, "alpha1", truth.parameters[kMz0]);
  ExpectWithin4Sigma(r.report, "beta1", truth.parameters[kMz2]);
  EXPECT_TRUE(r.report.identifiability.empty()) << Warnings(r.report);
  // The estimated noise levels are the generating ones, and the weighted residuals are white.
  for (const ChannelStatistics& c : r.report.channels) {
    EXPECT_TRUE(c.sigma_estimated);
    EXPECT_NEAR(c.sigma, c.channel == "i1" ? 0.05 : 0.001, c.channel == "i1" ? 0.004 : 0.0002) << c.channel;
    EXPECT_NEAR(c.chi2_per_sample, 1.0, 0.25) << c.channel;
  }
  EXPECT_NEAR(RingRig(PerturbedTruth()).With(r.fitted).parameters[kR1], r.report.Parameter("R1").value, 0.0);
}

TEST_F(RingIdentification, ALogThatStartsMidFlightIsFittedWithItsInitialState) {
  // 170 V, the log kept from 0.4 s on only (the ring flying, the currents on). With every
  // initial state fitted, R1, l1, beta and the initial height and coil current are within
  // 4σ̂ of the truth (the noise-free simulation's state at the first kept row).
  TraceSpec spec;
  spec.V_rms = 170.0;
  const std::string full = Trace("full.csv", spec);
  const double cut = 0.4;
  std::ifstream in(full);
  std::ofstream out(dir_.File("midflight.csv"));
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#' && std::stod(line) >= cut) out << line << "\n";
  out.close();
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1", "beta"};
  o.initial_state = {"i1", "i2", "z", "zdot"};
  const TraceIdentifyResult r =
      IdentifyRing(StartModel({kR1, kL1, kBeta}), {LoadRingTrace(dir_.File("midflight.csv"))}, o);
  const RingModel truth = PerturbedTruth();
  ExpectWithin4Sigma(r.report, "R1", truth.parameters[kR1]);
  ExpectWithin4Sigma(r.report, "l1", truth.parameters[kL1]);
  ExpectWithin4Sigma(r.report, "beta", truth.parameters[kBeta]);
  RingModel m = truth;
  m.supply.V_rms = spec.V_rms;
  RingSimulationOptions so;
  so.duration = spec.duration;
  so.rate = spec.rate;
  so.ode.rtol = 1e-10;
  so.ode.atol = {1e-12};
  const RingTrace sim = SimulateRing(m, so).trace;
  size_t first = 0;
  while (sim.t[first] < cut - 1e-9) ++first;
  ASSERT_GT(sim.z[first], 0.01);  // flying at the cut
  ExpectWithin4Sigma(r.report, "x0.z[1]", sim.z[first]);
  ExpectWithin4Sigma(r.report, "x0.i1[1]", sim.i1[first]);
  EXPECT_EQ(r.report.Parameter("x0.z[1]").unit, "m");
  EXPECT_FALSE(HasWarning(r.report, "misfit")) << Warnings(r.report);
}

TEST_F(RingIdentification, JointFitOfTwoTracesRecoversTheTruthWithin4Sigma) {
  TraceSpec a, b;
  a.V_rms = 120.0;
  b.V_rms = 170.0;
  b.seed = 2;
  const std::vector<TraceData> traces = {LoadRingTrace(Trace("a.csv", a)), LoadRingTrace(Trace("b.csv", b))};
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1", "beta", "alpha1", "alpha2", "beta1", "beta2"};
  o.noise = {{"i1", 0.05}, {"z", 0.001}};  // given: not estimated
  const TraceIdentifyResult r =
      IdentifyRing(StartModel({kR1, kL1, kBeta, kMz0, kMz1, kMz2, kMz3}), traces, o);
  const RingModel truth = PerturbedTruth();
  ExpectWithin4Sigma(r.report, "R1", truth.parameters[kR1]);
  ExpectWithin4Sigma(r.report, "l1", truth.parameters[kL1]);
  ExpectWithin4Sigma(r.report, "beta", truth.parameters[kBeta]);
  ExpectWithin4Sigma(r.report, "alpha1", truth.parameters[kMz0]);
  ExpectWithin4Sigma(r.report, "alpha2", truth.parameters[kMz1]);
  ExpectWithin4Sigma(r.report, "beta1", truth.parameters[kMz2]);
  ExpectWithin4Sigma(r.report, "beta2", truth.parameters[kMz3]);
  EXPECT_FALSE(HasWarning(r.report, "rank_deficient")) << Warnings(r.report);
  for (const ChannelStatistics& c : r.report.channels) EXPECT_FALSE(c.sigma_estimated);
  EXPECT_EQ(r.fitted_traces.size(), 2u);
}

TEST_F(RingIdentification, TransformerScalingIsReportedAsRankDeficient) {
  // Without the ring current, (alpha1, alpha2, l2, R2) -> (alpha/k, alpha/k, l2/k², R2/k²)
  // leaves i1 and z unchanged (the turns ratio of the coil-ring transformer is unobservable):
  // the fit must say so, give no standard errors for them, and name i2 as the remedy.
  TraceSpec spec;
  spec.V_rms = 170.0;
  spec.duration = 0.5;
  const std::vector<TraceData> traces = {LoadRingTrace(Trace("a.csv", spec))};
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R2", "l2", "alpha1", "alpha2"};
  const TraceIdentifyResult r = IdentifyRing(PerturbedTruth(), traces, o);
  ASSERT_TRUE(HasWarning(r.report, "rank_deficient")) << Warnings(r.report);
  for (const IdentifiabilityWarning& w : r.report.identifiability) {
    if (w.kind != "rank_deficient") continue;
    EXPECT_EQ(w.parameters.size(), 4u) << w.message;
    EXPECT_NE(w.remedy.find("i2"), std::string::npos) << w.remedy;
    // ...as the result of the simulated check (missing_channels.h), which the fit with i2
    // measured below confirms.
    EXPECT_NE(w.remedy.find("i2 (a simulated check"), std::string::npos) << w.remedy;
  }
  for (const char* name : {"R2", "l2", "alpha1", "alpha2"}) {
    EXPECT_FALSE(r.report.Parameter(name).identifiable) << name;
    EXPECT_FALSE(r.report.Parameter(name).std_error.has_value()) << name;
  }

  // With i2 measured the same four are identifiable.
  spec.channels = {"v", "i1", "i2", "z"};
  spec.noise = "i1=0.05,i2=0.5,v=0.2,z=0.001";
  const std::vector<TraceData> with_i2 = {LoadRingTrace(Trace("b.csv", spec))};
  const TraceIdentifyResult r2 = IdentifyRing(PerturbedTruth(), with_i2, o);
  EXPECT_FALSE(HasWarning(r2.report, "rank_deficient")) << Warnings(r2.report);
  for (const char* name : {"R2", "l2", "alpha1", "alpha2"})
    EXPECT_TRUE(r2.report.Parameter(name).std_error.has_value()) << name;
}

TEST_F(RingIdentification, HuberLossResistsOutliers) {
  // 1 % of the current samples carry a +3 A spike: plain least squares is pulled off, the
  // Huber fit must still hold the truth within 4σ and beat plain LS on R1.
  TraceSpec spec;
  spec.V_rms = 170.0;
  spec.duration = 0.5;
  const std::string path = Trace("a.csv", spec);
  TraceData trace = LoadRingTrace(path);
  for (MeasuredChannel& ch : trace.channels)
    if (ch.name == "i1")
      for (size_t k = 0; k < ch.values.size(); k += 100) ch.values[k] += 3.0;
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1"};
  o.noise = {{"i1", 0.05}, {"z", 0.001}};
  const RingModel start = StartModel({kR1, kL1});
  const TraceIdentifyResult plain = IdentifyRing(start, {trace}, o);
  o.loss = "huber";
  o.loss_scale = 3.0;
  const TraceIdentifyResult huber = IdentifyRing(start, {trace}, o);
  const double truth = PerturbedTruth().parameters[kR1];
  ExpectWithin4Sigma(huber.report, "R1", truth);
  ExpectWithin4Sigma(huber.report, "l1", PerturbedTruth().parameters[kL1]);
  EXPECT_LT(std::fabs(huber.report.Parameter("R1").value - truth),
            std::fabs(plain.report.Parameter("R1").value - truth));
}

TEST_F(RingIdentification, MultiStartIsSeededAndKeepsTheBestStart) {
  TraceSpec spec;
  spec.V_rms = 170.0;
  spec.duration = 0.5;
  const std::vector<TraceData> traces = {LoadRingTrace(Trace("a.csv", spec))};
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1", "beta"};
  o.starts = 3;
  o.seed = 7;
  const RingModel start = StartModel({kR1, kL1, kBeta});
  const TraceIdentifyResult a = IdentifyRing(start, traces, o);
  const TraceIdentifyResult b = IdentifyRing(start, traces, o);
  ASSERT_EQ(a.report.starts.size(), 3u);
  for (size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(a.report.starts[s].start, b.report.starts[s].start) << s;
    EXPECT_EQ(a.report.starts[s].final_cost, b.report.starts[s].final_cost) << s;
    if (s > 0) {
      EXPECT_NE(a.report.starts[s].start[0], a.report.starts[0].start[0]);
    }
  }
  for (const StartOutcome& s : a.report.starts)
    if (s.converged) {
      EXPECT_LE(a.report.final_cost, s.final_cost);
    }
}

TEST_F(RingIdentification, NonConvergenceIsASolverErrorWithTheReason) {
  TraceSpec spec;
  spec.duration = 0.3;
  const std::vector<TraceData> traces = {LoadRingTrace(Trace("a.csv", spec))};
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1", "alpha1"};
  o.max_iterations = 1;
  try {
    IdentifyRing(StartModel({kR1, kL1, kMz0}), traces, o);
    ADD_FAILURE() << "no SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("NO_CONVERGENCE"), std::string::npos) << e.what();
  }
}

// InputError whose message contains `needle`.
template <typename F>
void ExpectInputError(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected '" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST_F(RingIdentification, BadInputIsAnInputErrorNamingTheCause) {
  TraceSpec spec;
  spec.duration = 0.2;
  const std::string path = Trace("a.csv", spec);
  const std::vector<TraceData> traces = {LoadRingTrace(path)};
  const RingModel model = testing::Table1();
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "gamma"};
  ExpectInputError([&] { IdentifyRing(model, traces, o); }, "unknown parameter 'gamma'");
  o.free = {"R1", "R1"};
  ExpectInputError([&] { IdentifyRing(model, traces, o); }, "'R1' is given twice");
  o.free = {"R1"};
  o.bounds = {{"R1", {11.0, 20.0}}};
  ExpectInputError([&] { IdentifyRing(model, traces, o); }, "R1 = 10.2 lies outside its bounds [11, 20]");
  o.bounds = {{"l1", {1e-3, 1.0}}};
  ExpectInputError([&] { IdentifyRing(model, traces, o); }, "--bounds: 'l1' is not a free parameter");
  o.bounds.clear();
  o.noise = {{"x", 1e-4}};
  ExpectInputError([&] { IdentifyRing(model, traces, o); }, "no channel 'x'");
  o.noise.clear();

  // A trace without v needs its V_rms.
  std::ofstream(dir_.File("no_v.csv")) << "t,i1\n";
  {
    std::ofstream f(dir_.File("no_v.csv"));
    f << "t,i1\n";
    for (int k = 0; k < 40; ++k) f << k * 1e-3 << "," << 0.1 * k << "\n";
  }
  ExpectInputError([&] { IdentifyRing(model, {LoadRingTrace(dir_.File("no_v.csv"))}, o); },
                   "no supply column 'v'");
  // Too few samples; a channel the ring model lacks.
  {
    std::ofstream f(dir_.File("short.csv"));
    f << "t,v,i1\n";
    for (int k = 0; k < 5; ++k) f << k * 1e-3 << ",1," << 0.1 * k << "\n";
  }
  ExpectInputError([&] { LoadRingTrace(dir_.File("short.csv")); }, "short.csv: column 'i1' has 5 samples");
  {
    std::ofstream f(dir_.File("lc.csv"));
    f << "t,e,i,x\n0,1,0,0.001\n";
  }
  ExpectInputError([&] { LoadRingTrace(dir_.File("lc.csv")); }, "column 'e' is a tuned_lc channel");
}

}  // namespace
}  // namespace maglev::identify
