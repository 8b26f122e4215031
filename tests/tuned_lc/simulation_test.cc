#include <gtest/gtest.h>

#include <cmath>

#include "tests/tuned_lc/test_util.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/simulation.h"

namespace maglev {
namespace {

// The nonlinear run (full circuit at 400 Hz, no envelope approximation) against the dominant
// pair of the polynomial: within 15 % on the rate and the frequency.
void ExpectRunMatchesRoots(const std::optional<TunedLcGains>& gains) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  const TunedLcModes modes = AnalyseModes(p, gains);
  ASSERT_TRUE(modes.dominant_pair.has_value());
  TunedLcSimOptions opt;
  opt.duration = 0.4;  // ~6 body periods; the 1 um start grows at most e^(0.4*|rate|)
  const TunedLcTrace trace = SimulateTunedLc(p, gains, opt);
  const MeasuredOscillation m = MeasureOscillation(trace, p.x_e, 0.04);  // skip circuit transient
  ASSERT_TRUE(m.oscillatory);
  const auto s = *modes.dominant_pair;
  EXPECT_NEAR(m.rate, s.real(), 0.15 * std::abs(s.real())) << "predicted " << s;
  EXPECT_NEAR(m.omega, s.imag(), 0.15 * s.imag());
  EXPECT_LT(m.fit_rms, 0.05);  // one damped pair explains the gap's motion
}

TEST(TunedLcSimulation, UncontrolledGrowthMatchesDominantRoot) {
  ExpectRunMatchesRoots(std::nullopt);
}

TEST(TunedLcSimulation, TableOneGainsMatchDominantRoot) {
  ExpectRunMatchesRoots(testing::JinHiguchi().gains);
}

TEST(TunedLcSimulation, DampedCaseMatchesDominantRoot) {
  // Positive-feedback sign with gains in the stabilising region found by `maglev design`.
  ExpectRunMatchesRoots(TunedLcGains{0.5, 5e-3, 4, 1});
}

}  // namespace
}  // namespace maglev
