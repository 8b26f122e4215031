// The stable filament kernel (Maxwell's formula in the Landen/Carlson form).
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/ellint_2.hpp>
#include <cmath>

#include "inductance/filament.h"

namespace maglev {
namespace {

constexpr double kMu0 = 4e-7 * M_PI;

// Maxwell's closed form M = mu0 sqrt(a b) [(2/k - k) K(k) - (2/k) E(k)] with Boost's K, E.
double MaxwellKE(double a, double b, double d) {
  const double k = std::sqrt(4 * a * b / ((a + b) * (a + b) + d * d));
  return kMu0 * std::sqrt(a * b) *
         ((2 / k - k) * boost::math::ellint_1(k) - 2 / k * boost::math::ellint_2(k));
}

// NASA Ames space-settlement design study, Appendix A: radii 0.2 and
// 0.25 m at 0.1 m and 0.2 m: 2.4877e-7 H and 1.23945e-7 H, printed with ~1e-4 relative error
// (tolerance 1.5e-4); Maxwell's closed form evaluated there gives 2.487874e-7 H and
// 1.239574e-7 H (7 digits: tolerance 5e-7).
TEST(Filament, MatchesPublishedValues) {
  EXPECT_NEAR(FilamentMutualInductance(0.2, 0.25, 0.1) / 2.4877e-7, 1.0, 1.5e-4);
  EXPECT_NEAR(FilamentMutualInductance(0.2, 0.25, 0.2) / 1.23945e-7, 1.0, 1.5e-4);
  EXPECT_NEAR(FilamentMutualInductance(0.2, 0.25, 0.1) / 2.487874e-7, 1.0, 5e-7);
  EXPECT_NEAR(FilamentMutualInductance(0.2, 0.25, 0.2) / 1.239574e-7, 1.0, 5e-7);
}

// Against the K/E form where that is well conditioned (modulus k not small): 1e-13.
// Far apart (k -> 0) the K/E form loses ~2 log10(1/k) digits; there the dipole limit
// mu0 pi a^2 b^2 / (2 d^3) (1 - 3 (a^2 + b^2)/(2 d^2)...) checks the stable form to 1e-9.
TEST(Filament, StableFormAgreesWithMaxwellAndDipole) {
  for (double d : {0.0005, 0.01, 0.1, 0.3}) {
    EXPECT_NEAR(FilamentMutualInductance(0.05, 0.06, d) / MaxwellKE(0.05, 0.06, d), 1.0, 1e-13) << d;
  }
  const double a = 0.01, b = 0.02, d = 50.0;
  const double dipole = kMu0 * M_PI * a * a * b * b / (2 * d * d * d);
  // Next term of the multipole expansion: -3 (a^2 + b^2) / (2 d^2)... relative 1.5e-7 here,
  // included; the remaining terms are O((r/d)^4) ~ 1e-13.
  const double corrected = dipole * (1.0 - 3.0 * (a * a + b * b) / (2.0 * d * d));
  EXPECT_NEAR(FilamentMutualInductance(a, b, d) / corrected, 1.0, 1e-9);
  // The K/E form at this separation is off by far more than the stable one:
  EXPECT_GT(std::abs(MaxwellKE(a, b, d) / corrected - 1.0), 1e-7);
}

// Symmetric in the radii and even in the separation.
TEST(Filament, Symmetry) {
  EXPECT_DOUBLE_EQ(FilamentMutualInductance(0.03, 0.05, 0.02), FilamentMutualInductance(0.05, 0.03, 0.02));
  EXPECT_DOUBLE_EQ(FilamentMutualInductance(0.03, 0.05, 0.02), FilamentMutualInductance(0.03, 0.05, -0.02));
}

}  // namespace
}  // namespace maglev
