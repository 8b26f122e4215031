#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/tuned_lc/test_util.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/envelope_model.h"

namespace maglev {
namespace {

// Every eigenvalue of the envelope model's Jacobian (complex-step, independent of eqs 17-27)
// must be matched by a true root of the polynomial to `rel` relative.
void ExpectSameSpectrum(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains) {
  const TunedLcModes modes = AnalyseModes(p, gains);
  const auto ev = TunedLcEnvelopeEigenvalues(p, gains);
  // State count: 6 (A, A', B, B', x, x') + 1 lead-filter state; the polynomial has one more
  // root, the spurious one.
  ASSERT_EQ(ev.size(), modes.true_roots.size());
  ASSERT_EQ(modes.roots.size(), modes.true_roots.size() + (gains ? 1u : 0u));
  for (const auto& e : ev) {
    double best = HUGE_VAL;
    for (const auto& r : modes.true_roots) best = std::min(best, std::abs(r - e));
    // Agreement to 1e-6 relative (both are double-precision eigenproblems of
    // well-separated roots, so the actual agreement is ~1e-10).
    EXPECT_LT(best, 1e-6 * std::abs(e)) << "eigenvalue " << e;
  }
}

TEST(TunedLcCharacteristic, UncontrolledMatchesEnvelopeJacobian) {
  ExpectSameSpectrum(testing::JinHiguchi().nominal, std::nullopt);
}

TEST(TunedLcCharacteristic, ControlledMatchesEnvelopeJacobianBothSigns) {
  TunedLcGains g = testing::JinHiguchi().gains;  // Table I: 0.94, 0.01 s, 5
  ExpectSameSpectrum(testing::JinHiguchi().nominal, g);
  g.sign = 1;
  ExpectSameSpectrum(testing::JinHiguchi().nominal, g);
  g = {3.0, 2e-3, 12, 1};  // another corner of the design box
  ExpectSameSpectrum(testing::JinHiguchi().nominal, g);
}

TEST(TunedLcCharacteristic, GravityVariantMatchesEnvelopeJacobian) {
  TunedLcParameters p = testing::JinHiguchi().nominal;
  p.restoring = TunedLcRestoring::kGravity;
  const TunedLcStatic s0 = ComputeTunedLcStatic(p);
  p.E *= std::sqrt(p.m * p.g / s0.F_e);  // eqs 10-11: F_e = m g
  ExpectSameSpectrum(p, TunedLcGains{0.94, 0.01, 5, 1});
}

TEST(TunedLcCharacteristic, SpuriousRootIsMinusOneOverT) {
  const TunedLcGains g{0.94, 0.01, 5, -1};
  const TunedLcModes m = AnalyseModes(testing::JinHiguchi().nominal, g);
  ASSERT_EQ(m.spurious_roots.size(), 1u);  // one factor 1 + T s multiplied in
  // The construction makes alpha divisible by 1 + T s (docs/tuned_lc.md section 5), so a
  // computed root sits at -1/T = -100 1/s to rounding (1e-8 relative).
  EXPECT_NEAR(m.spurious_roots[0].real(), -100.0, 1e-6);
  EXPECT_EQ(m.spurious_roots[0].imag(), 0.0);
}

TEST(TunedLcCharacteristic, UncontrolledRigIsUnstable) {
  // Section 6 / Fig. 4: without control the suspended magnet diverges. The body pair is
  // unstable (about +5.8 1/s at 16 Hz), so the spectral abscissa is positive.
  const TunedLcModes m = AnalyseModes(testing::JinHiguchi().nominal, std::nullopt);
  EXPECT_GT(m.spectral_abscissa, 0.0);
  ASSERT_TRUE(m.dominant_pair.has_value());
  // Undamped body frequency sqrt((K_s - q3 + magnetic stiffness)/m) lies between the spring's
  // alone, sqrt(K_s/m)/2pi = 17.8 Hz, and zero; the 10-25 Hz bracket is loose on purpose.
  EXPECT_GT(m.dominant_pair->imag() / (2 * M_PI), 10.0);
  EXPECT_LT(m.dominant_pair->imag() / (2 * M_PI), 25.0);
}

}  // namespace
}  // namespace maglev
