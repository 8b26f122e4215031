// The ball levitator's gain design (design/ball_gain_design.h, docs/ball_levitator_design.md):
// the designed margin against the bundled gains, an independent neighbourhood check of the
// optimum, the nonlinear loop's measured decay against the predicted dominant |z|, the
// saturation constraint in the verification run, robust draws from identify results, and the
// command line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "design/ball_gain_design.h"
#include "tests/test_support.h"

namespace maglev::design {
namespace {

using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kModel = SourcePath("datasets/ball_levitator/quanser_maglev.toml");

BallModel Bundled() { return LoadBallModel(kModel); }

BallGains ModelGains(const BallModel& m) {
  return {m.controller.Kp, m.controller.Ki, m.controller.Kd, m.controller.Tf, m.controller.Tr};
}

// One design of the bundled file with the defaults, shared by the tests (about 0.2 s CPU).
const BallDesignResult& Design() {
  static const BallDesignResult r = [] {
    const BallModel m = Bundled();
    BallDesignOptions o;
    o.bounds = DefaultBallBounds(m);
    return DesignBallGains(m, {m.values}, o);
  }();
  return r;
}

// The goals switched off (margins, overshoot) and no prefilter: the pole criterion alone.
BallDesignOptions Unconstrained(const BallModel& m) {
  BallDesignOptions o;
  o.bounds = DefaultBallBounds(m);
  o.bounds.Tr_min = o.bounds.Tr_max = 0.0;
  o.goals.max_overshoot = 10.0;
  o.goals.max_Ms = 100.0;
  o.goals.min_gain_margin_db = 0.0;
  o.goals.min_phase_margin_deg = 0.0;
  return o;
}

// Expectation from the search's definition: the default box is the model file's gains ×
// [0.1, 10] on log axes, whose centre, DIRECT-L's first point, is the bundled gains; they
// meet the margins (Ms 1.80, gain margins +11.0/−7.8 dB, phase margin 35.7°) but not the
// overshoot (62 %), which the prefilter then brings down. Every goal's row passes, the margins
// meet their goals, and the radius beats the bundled gains' 0.9817 by at least 0.05 (a
// regression guard; the search finds 0.921).
TEST(BallDesign, DefaultDesignMeetsEveryGoalAndBeatsTheBundledGains) {
  const BallDesignResult& r = Design();
  ASSERT_TRUE(r.feasible) << r.failure;
  EXPECT_NEAR(r.model_poles.spectral_radius, 0.981738, 1e-5);  // the figure for the bundled gains
  EXPECT_LE(r.worst_radius, r.model_poles.spectral_radius - 0.05);
  EXPECT_LE(r.margins.Ms, 2.0);
  EXPECT_GE(r.margins.gain_margin_up_db, 6.0);
  EXPECT_GE(r.margins.gain_margin_down_db, 6.0);
  EXPECT_GE(r.margins.phase_margin_deg, 30.0);
  EXPECT_GT(r.gains.Tr, 0.0);
  ASSERT_GE(r.checks.size(), 8u);
  for (const GoalCheck& g : r.checks) EXPECT_TRUE(g.passes || g.sense.empty()) << g.name;
  for (const BallStepCheck& k : r.steps) {
    EXPECT_TRUE(k.within_limits) << k.r_from << " -> " << k.r_to;
    EXPECT_LE(k.overshoot, 0.25) << k.r_from << " -> " << k.r_to;  // measured in the nonlinear loop
  }
}

// The constrained optimum differs from the unconstrained one and is found. Unconstrained (the
// pole criterion alone, no prefilter) the search reaches |z| 0.904 with Ms 2.006 and a phase
// margin of 29.5°, which break the default goals; the constrained design moves away from it
// (radius at least 0.005 larger) and meets them. Independent check of the constrained optimum:
// no point of a 14³ grid over the box (log axes) that meets the goals (the search's own
// objective evaluated there, prefilter at the box's top as in its first stage) has a radius
// below the design's by more than 1e-4.
TEST(BallDesign, ConstrainedOptimumDiffersFromTheUnconstrainedAndIsFound) {
  const BallModel m = Bundled();
  const BallDesignResult free = DesignBallGains(m, {m.values}, Unconstrained(m));
  ASSERT_TRUE(free.feasible) << free.failure;
  EXPECT_TRUE(free.margins.Ms > 2.0 || free.margins.phase_margin_deg < 30.0)
      << free.margins.Ms << " " << free.margins.phase_margin_deg;
  const BallDesignResult& r = Design();
  EXPECT_GT(r.worst_radius, free.worst_radius + 0.005);
  BallDesignOptions o;
  o.bounds = DefaultBallBounds(m);
  std::vector<BallGains> grid;
  const int n = 14;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c) {
        const auto at = [n](double lo, double hi, int k) { return lo * std::pow(hi / lo, k / (n - 1.0)); };
        grid.push_back({at(o.bounds.Kp_min, o.bounds.Kp_max, a), at(o.bounds.Ki_min, o.bounds.Ki_max, b),
                        at(o.bounds.Kd_min, o.bounds.Kd_max, c), m.controller.Tf, o.bounds.Tr_max});
      }
  double grid_best = HUGE_VAL;
  for (double v : BallDesignObjectives(m, {m.values}, grid, o, o.goals.max_overshoot))
    if (v < 1.0) grid_best = std::min(grid_best, v);  // feasible: the value is the radius
  ASSERT_LT(grid_best, 1.0);
  EXPECT_LE(r.worst_radius, grid_best + 1e-4);
}

// Independent check of the optimum's neighbourhood: no gains on the 26 neighbours g* exp(±h)
// (every combination of −h, 0, +h on the three log axes, h = 0.01 and 0.05) have a smaller
// objective by more than 1e-3 (Subplex stops at 1e-7 of the unit box; the objective is a max
// over poles and jumps at the goals' boundary, where the search stalls on a kink).
TEST(BallDesign, NoNearbyGainsAreBetter) {
  const BallModel m = Bundled();
  BallDesignOptions o;
  o.bounds = DefaultBallBounds(m);
  const BallDesignResult& r = Design();
  BallGains at = r.gains;
  at.Tr = o.bounds.Tr_max;  // the first stage's prefilter
  const double best = BallDesignObjective(m, {m.values}, at, o, o.goals.max_overshoot);
  EXPECT_NEAR(best, r.worst_radius, 1e-12);  // feasible there: the value is the radius
  for (double h : {0.01, 0.05})
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c) {
          if (a == 0 && b == 0 && c == 0) continue;
          BallGains g = at;
          g.Kp *= std::exp(a * h), g.Ki *= std::exp(b * h), g.Kd *= std::exp(c * h);
          EXPECT_GE(BallDesignObjective(m, {m.values}, g, o, o.goals.max_overshoot), best - 1e-3) << h << " " << a << b << c;
        }
}

// The verification of the default design: every goal's row passes in the nonlinear loop; the
// margins read from the loop's measured frequency response agree with the predicted ones
// (0.05 dB, 0.2°, 0.5 % for Ms: the measurement's frequency is the nearest that fits whole
// periods, within 0.2 % of the predicted one); the loop's decay per sample (unquantised, no
// prefilter) matches the dominant |z| at the new level within 10 % of 1 − |z|. The overshoot the
// linear model predicts at each step's new level and the one measured in the quantised
// nonlinear loop agree within 1.5 percentage points, for the design and for the bundled gains
// (no prefilter, 62 %): measured 0.4–0.7 points apart (the 12-bit ADC step is 0.7 % of the step).
TEST(BallDesign, VerificationMeasuresEveryGoalAndAgreesWithThePrediction) {
  const BallModel m = Bundled();
  BallDesignOptions o;
  o.bounds = DefaultBallBounds(m);
  const BallVerification v = VerifyBallGains(m, Design().gains, o);
  EXPECT_TRUE(v.passes);
  ASSERT_EQ(v.steps.size(), 2u);
  for (const GoalCheck& g : v.checks) EXPECT_TRUE(g.passes || g.sense.empty()) << g.name;
  const LoopMargins& p = Design().margins;
  const LoopMargins& q = v.measured_margins;
  ASSERT_EQ(q.problem, "");
  EXPECT_NEAR(q.gain_margin_up_db, p.gain_margin_up_db, 0.05);
  EXPECT_NEAR(q.gain_margin_down_db, p.gain_margin_down_db, 0.05);
  EXPECT_NEAR(q.phase_margin_deg, p.phase_margin_deg, 0.2);
  EXPECT_NEAR(q.Ms, p.Ms, 5e-3 * p.Ms);
  EXPECT_NEAR(v.measured_decay, v.predicted_decay, 0.1 * (1.0 - v.predicted_decay));
  EXPECT_GE(v.fit_samples, 50);
  for (const BallStepCheck& k : v.steps) EXPECT_NEAR(k.overshoot, k.predicted.overshoot, 0.015) << k.r_to;
  const BallVerification bundled = VerifyBallGains(m, ModelGains(m), o);
  for (const BallStepCheck& k : bundled.steps) {
    EXPECT_NEAR(k.overshoot, k.predicted.overshoot, 0.015) << k.r_to;
    EXPECT_GT(k.overshoot, 0.5);  // the bundled gains miss the overshoot goal, and the verification says so
  }
  EXPECT_FALSE(bundled.passes);
}

// The saturation check is not vacuous: a 3 mm step down (6 → 9 mm) with the bundled gains asks
// for Kp·Δr = 1.8 V below the 1.21 V rest command at once, so u hits u_min = 0.
TEST(BallDesign, SaturationCheckSeesALimitHit) {
  const BallModel m = Bundled();
  const BallStepCheck k = SimulateStep(m, m.values, m.controller, {0.006, 0.009}, 0.3);
  ASSERT_EQ(k.problem, "");
  EXPECT_FALSE(k.within_limits);
  EXPECT_EQ(k.u_min, m.controller.u_min);
}

// The prefilter the design chooses is a controller key: written by FormatBallModel (only when
// there is one) and read back by LoadBallModel as written (to the 17 digits FormatBallModel
// prints); a model file without it has none (the bundled file).
TEST(BallDesign, PrefilterRoundTripsThroughTheModelFile) {
  BallModel m = Bundled();
  EXPECT_EQ(m.controller.Tr, 0.0);
  EXPECT_EQ(FormatBallModel(m, {}).find("Tr ="), std::string::npos);
  m.controller.Tr = Design().gains.Tr;
  TempDir dir;
  const std::string path = dir.File("with_tr.toml", FormatBallModel(m, {"with the designed prefilter"}));
  EXPECT_EQ(LoadBallModel(path).controller.Tr, m.controller.Tr);
}

// Deterministic for a seed (DIRECT-L and Subplex are deterministic; the restart points come
// from the seeded generator): two runs with a small budget give identical gains.
TEST(BallDesign, SeededSearchIsDeterministic) {
  const BallModel m = Bundled();
  BallDesignOptions o;
  o.bounds = DefaultBallBounds(m);
  o.global_evaluations = 40, o.local_evaluations = 40, o.restarts = 1, o.seed = 7;
  const BallDesignResult a = DesignBallGains(m, {m.values}, o), b = DesignBallGains(m, {m.values}, o);
  EXPECT_EQ(a.gains.Kp, b.gains.Kp);
  EXPECT_EQ(a.gains.Ki, b.gains.Ki);
  EXPECT_EQ(a.gains.Kd, b.gains.Kd);
}

// The command line on the bundled file: exit 0 and the JSON fields; the expectations as in
// DesignedRadiusIsBelowTheBundledGains and the verification test.
TEST(BallDesignCli, DesignsVerifiesAndWritesJson) {
  TempDir dir;
  const std::string json = dir.File("design.json");
  const auto r = RunMaglev("design --model " + kModel + " --verify --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("designed gains:"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(json));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["system"], "ball_levitator");
  EXPECT_LT(j["worst_spectral_radius"].get<double>(), j["model_worst_spectral_radius"].get<double>() - 0.05);
  EXPECT_GT(j["gains"]["Kp"].get<double>(), 0.0);
  EXPECT_EQ(j["gains"]["Tf"].get<double>(), 0.001);  // fixed from the model file
  EXPECT_TRUE(j["verify"]["passes"].get<bool>());
  for (const auto& k : j["verify"]["steps"]) EXPECT_LT(k["u_max"].get<double>(), 8.0);  // u_max of the model file
  EXPECT_EQ(j["parameter_sets"], 1);
  EXPECT_NE(j["command"].get<std::string>().find("--Kp 60:6000"), std::string::npos);  // the default box
  EXPECT_NE(j["command"].get<std::string>().find("--max-Ms 2"), std::string::npos);   // the goals as used
  // A row per goal in the JSON: asked, predicted, measured; every one with a goal passes.
  bool ms = false;
  for (const auto& g : j["verify"]["checks"]) {
    if (g["sense"] != "") {
      EXPECT_TRUE(g["passes"].get<bool>()) << g["name"];
    }
    if (g["name"] == "Ms") {
      ms = true;
      EXPECT_EQ(g["bound"].get<double>(), 2.0);
      EXPECT_NEAR(g["measured"].get<double>(), g["predicted"].get<double>(), 0.01);
    }
  }
  EXPECT_TRUE(ms);
  EXPECT_LE(j["margins"]["Ms"].get<double>(), 2.0);
  EXPECT_NE(r.output.find("verify (every step"), std::string::npos) << r.output;
}

// The case: --max-overshoot 0.3 on the bundled file succeeds, with the overshoot
// measured in the nonlinear loop's steps at most 30 % (the run's own rows; expectation: the
// goal as asked). An overshoot goal the prefilter box cannot reach (--Tr 0:0, no prefilter, and
// 30 %: the grid of the analysis puts the least overshoot of a PID meeting the margins
// at 49 %) fails with exit 1 naming the goal.
TEST(BallDesignCli, MaxOvershootIsMetInTheNonlinearLoopOrTheFailureSaysWhich) {
  TempDir dir;
  const std::string json = dir.File("design.json");
  const auto r = RunMaglev("design --model " + kModel + " --max-overshoot 0.3 --verify --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(json));
  for (const auto& k : j["verify"]["steps"]) EXPECT_LE(k["overshoot"].get<double>(), 0.3);
  EXPECT_LE(j["verify"]["overshoot"].get<double>(), 0.3);
  const auto no = RunMaglev("design --model " + kModel + " --max-overshoot 0.3 --Tr 0:0 --json " + json);
  EXPECT_EQ(no.status, 1) << no.output;
  EXPECT_NE(no.output.find("overshoot"), std::string::npos) << no.output;
}

// Bad input exits 2 naming the option.
TEST(BallDesignCli, BadRangesExitTwoNamingTheOption) {
  TempDir dir;
  const std::string json = dir.File("design.json");
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"--Ki 5:1", "--Ki"}, {"--Kd abc", "--Kd"}, {"--Kp -1:5", "--Kp"}, {"--T 1:2", "--T"},
           {"--min-damping 1.5", "--min-damping"}, {"--max-Ms 0.5", "--max-Ms"}, {"--Tr 1:0.5", "--Tr"},
           {"--min-phase-margin 95", "--min-phase-margin"}, {"--max-noise-gain -1", "--max-noise-gain"}}) {
    const auto r = RunMaglev("design --model " + kModel + " " + args + " --json " + json);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << ": " << r.output;
  }
}

// A box with nothing stable in it (Kp of 1-2 V/m, a few hundredths of the bundled 600 V/m, is
// too weak to hold the open-loop unstable ball; the search's best radius there is 1.003) fails
// with exit 1, naming the best radius found, and still writes its JSON with "status": "failed".
TEST(BallDesignCli, NothingStableExitsOneWithTheBestRadius) {
  TempDir dir;
  const std::string json = dir.File("design.json");
  const auto r = RunMaglev("design --model " + kModel + " --Kp 1:2 --json " + json);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("no gains within the bounds stabilise the loop (best worst spectral radius"),
            std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(json));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_GE(j["worst_spectral_radius"].get<double>(), 1.0);
}

// --robust-from: an identification of k_F, K_a and tau_a from a simulated log of the bundled
// file; the design over the nominal and 6 draws reports 7 sets, a worst radius no smaller than
// the nominal set's (it is a max over sets that include the nominal), and still beats the
// bundled gains by the margin above (the draws' σ are 0.2-0.7 %, which move |z| by ~1e-3).
// Designing from the unfitted model is refused naming --robust-from (its values differ).
TEST(BallDesignCli, RobustFromIdentifyResults) {
  TempDir dir;
  const std::string trace = dir.File("trace.csv"), id = dir.File("id.json"), fit = dir.File("fit.toml"),
                    json = dir.File("design.json");
  ASSERT_EQ(RunMaglev("simulate --model " + kModel + " --noise y=0.002,i=0.002 --out " + trace).status, 0);
  const auto ident = RunMaglev("identify --model " + kModel + " --trace " + trace +
                               " --free k_F,K_a,tau_a --noise y=0.002,i=0.002 --starts 1 --threads 1 --json " + id +
                               " --out-model " + fit);
  ASSERT_EQ(ident.status, 0) << ident.output;
  const auto r = RunMaglev("design --model " + fit + " --robust-from " + id + " --robust-samples 6 --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(json));
  EXPECT_EQ(j["parameter_sets"], 7);
  EXPECT_EQ(j["robust_from"]["sets"].size(), 6u);
  EXPECT_GE(j["worst_spectral_radius"].get<double>(), j["design_poles"]["spectral_radius"].get<double>());
  // The robust design reports the worst member's margins: no better than the nominal set's.
  EXPECT_GE(j["worst_margins"]["Ms"].get<double>(), j["margins"]["Ms"].get<double>());
  EXPECT_LE(j["worst_margins"]["phase_margin_deg"].get<double>(), j["margins"]["phase_margin_deg"].get<double>());
  EXPECT_LT(j["worst_spectral_radius"].get<double>(), j["model_worst_spectral_radius"].get<double>() - 0.05);
  const auto bad = RunMaglev("design --model " + kModel + " --robust-from " + id + " --json " + json);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--robust-from"), std::string::npos) << bad.output;
  // A correlation matrix that is none (every entry 5.0, the case) is bad input, exit 2,
  // naming the file and the defect (design/identified_sets.cc).
  nlohmann::json broken = nlohmann::json::parse(testing::ReadFile(id));
  for (auto& row : broken["correlation"]["matrix"])
    for (auto& x : row) x = 5.0;
  const std::string fives = dir.File("fives.json");
  std::ofstream(fives) << broken.dump();
  const auto five = RunMaglev("design --model " + fit + " --robust-from " + fives + " --json " + json);
  EXPECT_EQ(five.status, 2) << five.output;
  EXPECT_NE(five.output.find(fives + ": --robust-from: the correlation matrix's diagonal entry"), std::string::npos)
      << five.output;
}

}  // namespace
}  // namespace maglev::design
