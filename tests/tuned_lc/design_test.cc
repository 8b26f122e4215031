#include <gtest/gtest.h>

#include "design/gain_design.h"
#include "design/verify.h"
#include "tests/tuned_lc/test_util.h"

namespace maglev {
namespace {

design::GainDesignOptions FullBox() {
  design::GainDesignOptions o;  // defaults: K_p in [0, 20], T in [1e-4, 1] s, n in [2, 20]
  o.signs = {-1, 1};
  o.seed = 7;
  return o;
}

TEST(TunedLcDesign, DesignIsStableByRootsAndInTheNonlinearRun) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  const auto r = design::DesignGains({p}, FullBox());
  ASSERT_TRUE(r.feasible());
  const design::SignDesign& best = r.by_sign[r.best];
  // Stable by its roots: every true root in the left half plane.
  for (const auto& s : best.modes.true_roots) EXPECT_LT(s.real(), 0.0) << s;
  // A coarse grid scan of the same box (41 x 41 per n, /tmp prototype) reached -17.0 1/s;
  // the search must do at least as well, less a 1 1/s slack for the grid's resolution.
  EXPECT_LT(best.spectral_abscissa, -16.0);
  // Stable in the nonlinear run from a perturbed start, decaying at the predicted rate of
  // the dominant pair within 15 %.
  const design::Verification v = design::VerifyGains(p, best.gains, TunedLcSimOptions{});
  EXPECT_TRUE(v.decays);
  EXPECT_NEAR(v.measured.rate, v.predicted_rate, 0.15 * std::abs(v.predicted_rate));
}

TEST(TunedLcDesign, SeededSearchIsReproducible) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  const auto a = design::DesignGains({p}, FullBox());
  const auto b = design::DesignGains({p}, FullBox());
  // Same seed, same arithmetic: bit-identical gains.
  EXPECT_EQ(a.by_sign[a.best].gains.Kp, b.by_sign[b.best].gains.Kp);
  EXPECT_EQ(a.by_sign[a.best].gains.T, b.by_sign[b.best].gains.T);
  EXPECT_EQ(a.by_sign[a.best].gains.n, b.by_sign[b.best].gains.n);
}

TEST(TunedLcDesign, PaperSignAloneCannotStabilise) {
  // With E = E_e - E_c (the paper's eq 12) no gains in the full box stabilise the derived
  // model (grid scan: best abscissa +0.21 1/s); the result must say so, not pretend.
  auto o = FullBox();
  o.signs = {-1};
  const auto r = design::DesignGains({testing::JinHiguchi().nominal}, o);
  EXPECT_FALSE(r.feasible());
  EXPECT_GT(r.by_sign[0].spectral_abscissa, 0.0);
}

TEST(TunedLcDesign, RobustDesignBoundsEverySet) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  TunedLcParameters heavy = p, lowC = p;
  heavy.m *= 1.2;
  lowC.C *= 0.99;
  auto o = FullBox();
  o.signs = {1};
  const auto r = design::DesignGains({p, heavy, lowC}, o);
  ASSERT_TRUE(r.feasible());
  const TunedLcGains g = r.by_sign[0].gains;
  // The reported worst-case abscissa is the max over the three sets, each checked directly.
  double worst = -HUGE_VAL;
  for (const auto& s : {p, heavy, lowC}) worst = std::max(worst, AnalyseModes(s, g).spectral_abscissa);
  EXPECT_DOUBLE_EQ(r.by_sign[0].spectral_abscissa, worst);
  EXPECT_LT(worst, 0.0);
}

}  // namespace
}  // namespace maglev
