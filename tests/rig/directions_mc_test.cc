// Monte-Carlo checks of the engine's identifiability verdicts on the RL spring–mass test rig
// (rl_spring_rig.cc), seeded and deterministic:
//   * the direction verdict (identify/uncertainty.h) on a design with a known near-degenerate
//     combination is the same, with the same direction, in every replicate;
//   * local_minima fires exactly when a start ends in a second minimum of a known landscape,
//     and the best start is the global minimum;
//   * on a design with a single minimum, local_minima and starts_disagree are rare.
#include <gtest/gtest.h>

#include <cmath>

#include "identify/trace_identification.h"
#include "io/trace_reader.h"
#include "rl_spring_support.h"
#include "test_support.h"

namespace maglev::identify {
namespace {

using testing::RlSpringValues;
using testing::TempDir;

bool HasWarning(const FitReport& r, const std::string& kind) {
  for (const IdentifiabilityWarning& w : r.identifiability)
    if (w.kind == kind) return true;
  return false;
}

// The input of rig_engine_test.cc: a 2 V step with a 1.2 V, 7 Hz sine, 1 s at 2 kHz.
TraceData StepAndSine() {
  return testing::RlSpringInput([](double t) { return 2.0 + 1.2 * std::sin(2.0 * M_PI * 7.0 * t); }, 1.0, 2000.0);
}

// The force-scale degeneracy. For x ≪ x0, L'(x) ≈ −L0/x0, so the force is −½ i² L0/x0 and
//   x = −½ i² (L0/(x0 m)) / (s² + (c/m) s + k/m):
// y depends on x0·m, c/m and k/m only, and (x0, m, k, c) → (x0/a, a m, a k, a c) leaves it
// unchanged; only the O(x/x0) terms of L(x) and L'(x) break it. With x0 = 0.15 m (x/x0 ≈ 1e-3;
// the peak force 13 % of rig_engine_test.cc's, m, k, c and R, L0 as there) the data fix
// x0·m⁻¹·k⁻¹·c⁻¹, the direction (1, −1, −1, −1)/2 in log coordinates, to 25–60 % (unit
// direction, over the replicates), 2.5–6× the 10 % threshold. With x0 = 0.04 m the same direction is fixed to ~1.8 %
// although every pair correlates at |ρ| > 0.9999: no direction is poor.
struct DirectionTally {
  int replicates = 0, poor = 0, along_analytic = 0, along_first = 0, strong_correlation = 0;
  double min_std_error = INFINITY, max_std_error = 0.0;  // σ_k of the weakest direction
};

DirectionTally TallyDirections(double x0, int replicates) {
  TempDir dir;
  RlSpringValues truth;
  truth.x0 = x0;
  const double sigma_i = 2e-3, sigma_y = 2e-6;  // A, m
  const auto clean = testing::RlSpringTruth(dir.File("truth.toml", truth.Toml()), StepAndSine());
  RlSpringValues start = truth;  // a few per cent off
  start.x0 *= 1.05;
  start.m *= 0.97;
  start.k *= 0.96;
  start.c *= 1.1;
  std::unique_ptr<Rig> rig = LoadRig(dir.File("start.toml", start.Toml()));
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
  o.free = {"x0", "m", "k", "c"};
  o.noise = {{"i", sigma_i}, {"y", sigma_y}};
  const Eigen::Vector4d analytic(0.5, -0.5, -0.5, -0.5);
  Eigen::Vector4d first = Eigen::Vector4d::Zero();
  DirectionTally t;
  for (int r = 0; r < replicates; ++r) {
    const std::string csv = testing::WriteRlSpringTrace(clean, sigma_i, sigma_y, 100 + r, dir.File("trace.csv"));
    const FitReport rep = IdentifyTraces(*rig, {ReadTrace(csv, rig->Description())}, o).report;
    EXPECT_TRUE(rep.directions.has_value());
    if (!rep.directions) continue;
    const FitDirection& weak = rep.directions->directions.front();
    const Eigen::Vector4d v(weak.components.data());
    if (r == 0) first = v;
    ++t.replicates;
    t.poor += weak.poorly_determined && HasWarning(rep, "poor_direction");
    t.along_analytic += std::fabs(v.dot(analytic)) > 0.99;
    t.along_first += std::fabs(v.dot(first)) > 0.99;
    double max_rho = 0.0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) max_rho = std::max(max_rho, std::fabs(rep.correlation(a, b)));
    t.strong_correlation += max_rho > 0.99;
    if (weak.std_error) {
      t.min_std_error = std::min(t.min_std_error, *weak.std_error);
      t.max_std_error = std::max(t.max_std_error, *weak.std_error);
    }
    if (r == 0 && x0 > 0.1) {
      for (const IdentifiabilityWarning& w : rep.identifiability)
        if (w.kind == "poor_direction") std::printf("%s\n", w.message.c_str());
      EXPECT_EQ(weak.combination, "x0·m⁻¹·k⁻¹·c⁻¹") << rep.Summary();
      EXPECT_NE(rep.Summary().find("POORLY DETERMINED"), std::string::npos) << rep.Summary();
    }
  }
  return t;
}

TEST(DirectionsMonteCarlo, TheForceScaleDegeneracyIsNamedInEveryReplicate) {
  // 30 seeded replicates; "≥ 95 % give the same verdict and direction" is asserted as at most
  // one disagreement: were the true rate of disagreement 0.5 %, P(≥ 2 of 30) = 1 %.
  const DirectionTally poor = TallyDirections(0.15, 30);
  std::printf("x0 = 0.15 m: weakest sigma_k %.3g ... %.3g\n", poor.min_std_error, poor.max_std_error);
  EXPECT_EQ(poor.replicates, 30);
  EXPECT_GE(poor.poor, 29);
  EXPECT_GE(poor.along_analytic, 29);  // the derived direction (1, −1, −1, −1)/2, cosine > 0.99
  EXPECT_GE(poor.along_first, 29);
  // A better design (x0 = 0.04 m): strongly correlated pairs in every replicate (the former
  // `correlated` warning), but the combination is fixed to ~2 %: no poor direction.
  const DirectionTally fixed = TallyDirections(0.04, 10);
  std::printf("x0 = 0.04 m: weakest sigma_k %.3g ... %.3g\n", fixed.min_std_error, fixed.max_std_error);
  EXPECT_EQ(fixed.strong_correlation, 10);
  EXPECT_EQ(fixed.poor, 0);
  EXPECT_GE(fixed.along_first, 9);
}

// A lightly damped oscillator rung by a short pulse (c = 0.05 N s/m: decay 0.5 /s, 16 cycles at
// 15.9 Hz in the 1 s trace), k free alone: the cost in k has a minimum wherever the model's
// ringing re-aligns with the data's, about every 1.2/T in frequency (the sidelobes of the
// cross-correlation of two decaying sinusoids), i.e. every ~15 % in k. The scan below finds them
// on the noise-free trace, independently of the solver.
TEST(DirectionsMonteCarlo, LocalMinimaFiresExactlyWhenAStartEndsInASecondMinimum) {
  TempDir dir;
  RlSpringValues truth;
  truth.c = 0.05;
  const double sigma_i = 2e-3, sigma_y = 2e-6;
  const TraceData pulse = testing::RlSpringInput(
      [](double t) { return t < 0.02 ? 4.0 * std::pow(std::sin(M_PI * t / 0.02), 2) : 0.0; }, 1.0, 1000.0);
  const auto clean = testing::RlSpringTruth(dir.File("truth.toml", truth.Toml()), pulse);
  // The scan: cost of y against the noise-free trace over k in [250, 1000], log-spaced.
  std::vector<double> minima;  // local minima other than the truth
  {
    std::vector<double> ks, cost;
    for (int g = 0; g <= 200; ++g) {
      RlSpringValues v = truth;
      v.k = 250.0 * std::pow(4.0, g / 200.0);
      const auto sim = testing::RlSpringTruth(dir.File("scan.toml", v.Toml()), pulse);
      double c = 0.0;
      for (size_t r = 0; r < sim[3].size(); ++r) c += std::pow((sim[3][r] - clean[3][r]) / sigma_y, 2);
      ks.push_back(v.k);
      cost.push_back(c);
    }
    for (size_t g = 1; g + 1 < ks.size(); ++g)
      if (cost[g] < cost[g - 1] && cost[g] < cost[g + 1] && std::fabs(ks[g] / 500.0 - 1.0) > 0.02) minima.push_back(ks[g]);
  }
  ASSERT_GE(minima.size(), 4u);  // 426 and 582 N/m next to the truth, and further ones
  RlSpringValues start = truth;
  start.k = 520.0;  // the model file: 4 % off, in the global basin
  std::unique_ptr<Rig> rig = LoadRig(dir.File("start.toml", start.Toml()));
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
  o.free = {"k"};
  o.noise = {{"i", sigma_i}, {"y", sigma_y}};
  o.starts = 6;
  int warned = 0, quiet = 0;
  for (int r = 0; r < 10; ++r) {
    const std::string csv = testing::WriteRlSpringTrace(clean, sigma_i, sigma_y, 200 + r, dir.File("trace.csv"));
    o.seed = 1 + static_cast<uint64_t>(r);
    // The default spread (0.3 in log k) reaches the neighbouring basins; a narrow one (0.02)
    // mostly stays in the global basin (±8 %), so that both outcomes occur.
    o.start_spread = r % 2 == 0 ? LeastSquaresOptions{}.start_spread : 0.02;
    const FitReport rep = IdentifyTraces(*rig, {ReadTrace(csv, rig->Description())}, o).report;
    const FitParameter& k = rep.Parameter("k");
    ASSERT_TRUE(k.std_error.has_value());
    EXPECT_LT(std::fabs(k.value - 500.0), 4.0 * *k.std_error) << "replicate " << r << ": the best start is not the global minimum";
    bool in_second = false;  // a converged start ended within 2 % of a scanned second minimum
    for (const StartOutcome& s : rep.starts)
      for (double m : minima) in_second |= s.converged && std::fabs(s.final[0] / m - 1.0) < 0.02;
    EXPECT_EQ(HasWarning(rep, "local_minima"), in_second) << "replicate " << r << "\n" << rep.Summary();
    (in_second ? warned : quiet)++;
  }
  // Both branches are exercised.
  EXPECT_GT(warned, 0);
  EXPECT_GT(quiet, 0);
  std::printf("local_minima in %d of 10 replicates (no start in a second minimum: %d)\n", warned, quiet);
}

TEST(DirectionsMonteCarlo, ASingleMinimumRarelyRaisesStartWarnings) {
  // The same light oscillator (c = 0.05 N s/m) driven by a 2 V step: the static deflection
  // F/k dominates the ringing, and the scan of the cost in k (as above) has one minimum, at the
  // truth. k and c free, 4 starts (sd 0.3 in log), 20 seeded replicates. Bound: at a
  // false-alarm rate of 5 %, P(≥ 4 of 20) = 1.6 %, so ≤ 3 is asserted.
  TempDir dir;
  RlSpringValues truth;
  truth.c = 0.05;
  const double sigma_i = 2e-3, sigma_y = 2e-6;
  const TraceData step = testing::RlSpringInput([](double) { return 2.0; }, 1.0, 1000.0);
  const auto clean = testing::RlSpringTruth(dir.File("truth.toml", truth.Toml()), step);
  int scanned_minima = 0;
  {
    std::vector<double> cost;
    for (int g = 0; g <= 100; ++g) {
      RlSpringValues v = truth;
      v.k = 250.0 * std::pow(4.0, g / 100.0);
      const auto sim = testing::RlSpringTruth(dir.File("scan.toml", v.Toml()), step);
      double c = 0.0;
      for (size_t r = 0; r < sim[3].size(); ++r) c += std::pow((sim[3][r] - clean[3][r]) / sigma_y, 2);
      cost.push_back(c);
    }
    for (size_t g = 1; g + 1 < cost.size(); ++g) scanned_minima += cost[g] < cost[g - 1] && cost[g] < cost[g + 1];
  }
  ASSERT_EQ(scanned_minima, 1);
  RlSpringValues start = truth;
  start.k = 520.0;
  start.c = 0.055;
  std::unique_ptr<Rig> rig = LoadRig(dir.File("start.toml", start.Toml()));
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
  o.free = {"k", "c"};
  o.noise = {{"i", sigma_i}, {"y", sigma_y}};
  o.starts = 4;
  int alarms = 0;
  for (int r = 0; r < 20; ++r) {
    const std::string csv = testing::WriteRlSpringTrace(clean, sigma_i, sigma_y, 300 + r, dir.File("trace.csv"));
    o.seed = 1 + static_cast<uint64_t>(r);
    const FitReport rep = IdentifyTraces(*rig, {ReadTrace(csv, rig->Description())}, o).report;
    alarms += HasWarning(rep, "local_minima") || HasWarning(rep, "starts_disagree");
    EXPECT_FALSE(HasWarning(rep, "poor_direction")) << rep.Summary();
  }
  EXPECT_LE(alarms, 3);
  std::printf("false start alarms: %d of 20\n", alarms);
}

}  // namespace
}  // namespace maglev::identify
