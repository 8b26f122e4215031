// The experiment plan's promise (identify::PredictPrecision, docs/experiment_planning.md): the
// standard error it predicts from the expected Fisher information is what replicated fits of
// that experiment achieve. The case of the issue: the ring's R2 is barely determined by i1 and z;
// a measured ring current i2 pins it down.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "identify/experiment_plan.h"
#include "identify_test_support.h"

namespace maglev::identify {
namespace {

using testing::PerturbedTruth;
using testing::TempDir;
using testing::TraceSpec;
using testing::WriteSyntheticTrace;

// Two switch-on traces (120 and 170 V, 0.5 s, i1 at 5 kHz, z at 120 fps, v noise-free), with
// i2 too if asked; `seed` draws the noise of the replicate.
std::vector<TraceData> Experiment(const TempDir& dir, bool with_i2, uint64_t seed) {
  std::vector<TraceData> traces;
  for (double V : {120.0, 170.0}) {
    TraceSpec spec;
    spec.V_rms = V;
    spec.duration = 0.5;
    spec.seed = seed * 2 + (V > 150.0);
    spec.noise = with_i2 ? "i1=0.05,i2=2,z=0.001" : "i1=0.05,z=0.001";
    spec.channels = with_i2 ? std::vector<std::string>{"v", "i1", "i2", "z"} : std::vector<std::string>{"v", "i1", "z"};
    const std::string name = "e" + std::to_string(seed) + "_" + std::to_string(static_cast<int>(V)) + ".csv";
    traces.push_back(testing::LoadRingTrace(WriteSyntheticTrace(PerturbedTruth(), spec, dir.File(name))));
  }
  return traces;
}

TraceIdentifyOptions Options() {
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = {"R1", "l1", "R2", "beta"};
  o.noise = {{"i1", 0.05}, {"i2", 2.0}, {"z", 0.001}};
  o.starts = 1;
  return o;
}

TEST(ExperimentPlan, AnI2ChannelPredictsTheR2PrecisionThatReplicatedFitsAchieve) {
  // Predicted: σ̂(R2) at the truth from F = Jᵀ W J of the experiment. Achieved: the standard
  // deviation of R2 over 60 seeded replicate fits (each from the truth, noise as planned). Its
  // own sampling error is 1/√(2·59) = 9 %, so the two must agree within 20 % (2.2 of that).
  // Without i2 the prediction must be at least 3× worse (R2 barely seen through i1 and z:
  // measured 104 % of R2 without i2, 22 % with it).
  TempDir dir;
  RingRig rig(PerturbedTruth());
  const PredictedPrecision with = PredictPrecision(rig, Experiment(dir, true, 1000), Options());
  RingRig rig_without(PerturbedTruth());
  const PredictedPrecision without = PredictPrecision(rig_without, Experiment(dir, false, 1000), Options());
  ASSERT_EQ(with.names[2], "R2");
  ASSERT_TRUE(with.std_error[2] && without.std_error[2]);
  EXPECT_GT(*without.std_error[2], 3.0 * *with.std_error[2]) << *without.std_error[2] << " vs " << *with.std_error[2];
  EXPECT_GT(with.d_score, without.d_score);

  const int N = 60;
  double sum = 0.0, sum2 = 0.0;
  for (int r = 0; r < N; ++r) {
    RingRig fit_rig(PerturbedTruth());
    const FitReport f = IdentifyTraces(fit_rig, Experiment(dir, true, static_cast<uint64_t>(r + 1)), Options()).report;
    ASSERT_TRUE(f.converged) << f.Summary();
    const double R2 = f.Parameter("R2").value;
    sum += R2, sum2 += R2 * R2;
  }
  const double mean = sum / N, sd = std::sqrt((sum2 - N * mean * mean) / (N - 1));
  std::cout << "R2: predicted " << *with.std_error[2] << ", achieved " << sd << "\n";
  EXPECT_NEAR(*with.std_error[2] / sd, 1.0, 0.2) << "predicted " << *with.std_error[2] << " Ohm, achieved " << sd
                                                  << " Ohm over " << N << " fits (mean " << mean << ")";
}

}  // namespace
}  // namespace maglev::identify

namespace maglev::identify {
namespace {

TEST(ExperimentPlan, ExpectedProfileWidthIsTheQuadraticOneWhereTheFitIsLocallyLinear) {
  // One 0.3 s trace at 170 V (i1, i2, z at 120 fps; 2 kHz rows), R1, l1, R2 and beta free.
  // beta is determined to 0.2 %, where the model is linear in it over the interval: the
  // expected profile of the noise-free experiment (Raue et al. 2009) must cross 3.84 at the
  // quadratic approximation's ends, a width of 2 x 1.96 sd. Tolerance 1 %: the ends are
  // interpolated in sqrt(delta) between profile points (measured: 1e-4).
  // R2 (sd 56 %) is not locally linear: its profile is reported as an open side or an interval
  // that differs from the Gaussian one, never as a width of a side that did not cross.
  RingRig rig(testing::PerturbedTruth());
  CandidateExperiment c;
  c.name = "one trace with i2";
  c.V_rms = {170.0};
  c.duration = 0.3;
  c.rate = 2000.0;
  c.noise = {{"i1", 0.05}, {"i2", 2.0}, {"z", 0.001}};
  c.rates = {{"z", 120.0}};
  PlanOptions plan;
  plan.free = {"R1", "l1", "R2", "beta"};
  TraceIdentifyOptions o = testing::RingOptions();
  o.free = plan.free;
  o.noise = c.noise;
  const PredictedPrecision p = PredictPrecision(rig, CandidateTraces(rig, c), o);
  ASSERT_EQ(p.names[3], "beta");
  ASSERT_TRUE(p.std_error[3]);
  const std::vector<ExpectedProfile> profiles = ExpectedProfiles(rig, c, plan, {"R2", "beta"});
  ASSERT_EQ(profiles.size(), 2u);
  const ExpectedProfile& beta = profiles[1];
  ASSERT_EQ(beta.name, "beta");
  ASSERT_TRUE(beta.lower && beta.upper) << beta.lower_termination << " / " << beta.upper_termination;
  const double quadratic = 2.0 * 1.96 * *p.std_error[3];
  std::cout << "beta: expected profile width " << *beta.upper - *beta.lower << ", 2 x 1.96 sd " << quadratic << "\n";
  EXPECT_NEAR((*beta.upper - *beta.lower) / quadratic, 1.0, 0.01);
  EXPECT_LT(*beta.lower, p.values[3]);
  EXPECT_GT(*beta.upper, p.values[3]);
  const ExpectedProfile& R2 = profiles[0];
  EXPECT_EQ(R2.lower.has_value(), R2.lower_termination == "threshold");
  EXPECT_EQ(R2.upper.has_value(), R2.upper_termination == "threshold");
}

}  // namespace
}  // namespace maglev::identify
