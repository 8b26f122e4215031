// The tuned-LC loop broken at the supply amplitude (design/lc_loop.h, docs/tuned_lc.md section 8)
// against independent computations: the loop transfer against the eigenvalues of the envelope
// model's complex-step Jacobian (no polynomial algebra), the gain margins against the roots of
// the loop with its controller scaled, the sensitivity peak against a dense grid.
#include <gtest/gtest.h>

#include <cmath>

#include "design/lc_loop.h"
#include "tests/tuned_lc/test_util.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/envelope_model.h"
#include "tuned_lc/polynomial.h"

namespace maglev {
namespace {

using cd = std::complex<double>;

// The design of sign +1 (docs/tuned_lc.md section 8) and another stabilising corner.
std::vector<TunedLcGains> Gains() { return {{0.0, 0.00698931, 4, 1}, {0.5, 0.005, 4, 1}}; }

// 1 + L(s) = det(sI − J_closed)/[det(sI − J_open) (s + 1/T)] for a loop broken at one signal
// (the determinant lemma; both sides → 1 as s → ∞, L being strictly proper), with J the
// Jacobians of the nonlinear envelope model (TunedLcEnvelopeRhs) at equilibrium, with and
// without the controller, taken by complex-step differentiation: 1e-8 relative.
TEST(TunedLcLoop, LoopTransferMatchesTheEnvelopeModelsJacobian) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  const std::vector<cd> open = TunedLcEnvelopeEigenvalues(p, std::nullopt);
  for (TunedLcGains g : Gains()) {
    for (int sign : {1, -1}) {
      g.sign = sign;
      const TunedLcTrueSplit split = SplitTrueCharacteristic(p, sign);
      const std::vector<cd> closed = TunedLcEnvelopeEigenvalues(p, g);
      for (double w : {1.0, 30.0, 100.0, 150.0, 200.0, 1000.0, 2500.0}) {
        const cd s(0.0, w);
        cd L, K, num = 1.0, den = s + 1.0 / g.T;
        design::TunedLcLoopResponse(split, g, w, &L, &K);
        for (const cd& z : closed) num *= s - z;
        for (const cd& z : open) den *= s - z;
        EXPECT_LT(std::abs(1.0 + L - num / den), 1e-8 * std::abs(num / den)) << sign << " " << w;
      }
    }
  }
}

// The gain margins bound the stable interval of the loop gain: N_c scaled by k (L scaled by k)
// keeps every root of D_c P + k N_c Q in the left half plane 0.1 % inside either margin and puts
// one in the right half plane 0.1 % beyond (roots, not the frequency response). The sign +1
// designs have both margins finite (they are fragile: under 1 dB up, 3 dB down).
TEST(TunedLcLoop, GainMarginsBoundTheStableGainInterval) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  for (const TunedLcGains& g : Gains()) {
    const TunedLcTrueSplit split = SplitTrueCharacteristic(p, g.sign);
    const LoopMargins m = design::TunedLcMargins(split, g, true);
    ASSERT_EQ(m.problem, "");
    ASSERT_TRUE(std::isfinite(m.gain_margin_up_db) && std::isfinite(m.gain_margin_down_db));
    auto abscissa = [&](double k) {
      std::array<double, 8> c{};
      const double n0 = k * (g.Kp + 1.0), n1 = k * (g.Kp + g.n) * g.T;
      for (size_t i = 0; i < 7; ++i) c[i] += split.P[i], c[i + 1] += g.T * split.P[i];
      for (size_t i = 0; i < 6; ++i) c[i] += n0 * split.Q[i], c[i + 1] += n1 * split.Q[i];
      double a = -HUGE_VAL;
      for (const cd& z : PolynomialRoots(std::vector<double>(c.begin(), c.end()))) a = std::max(a, z.real());
      return a;
    };
    const double up = std::pow(10.0, m.gain_margin_up_db / 20), down = std::pow(10.0, -m.gain_margin_down_db / 20);
    EXPECT_LT(abscissa(1.0), 0.0);
    EXPECT_LT(abscissa(up * 0.999), 0.0);
    EXPECT_GT(abscissa(up * 1.001), 0.0);
    EXPECT_LT(abscissa(down * 1.001), 0.0);
    EXPECT_GT(abscissa(down * 0.999), 0.0);
  }
}

// Ms and the noise peak against a dense grid of 2e5 frequencies (log-spaced over the margins'
// band, 0.1 rad/s to ω), 1e-6 relative; the phase margin from |L| = 1 located on that grid.
TEST(TunedLcLoop, PeaksMatchADenseGrid) {
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  for (const TunedLcGains& g : Gains()) {
    const TunedLcTrueSplit split = SplitTrueCharacteristic(p, g.sign);
    const LoopMargins m = design::TunedLcMargins(split, g, true);
    double ms = 0.0, noise = 0.0;
    const int n = 200000;
    for (int k = 0; k <= n; ++k) {
      const double w = 0.1 * std::pow(split.omega / 0.1, static_cast<double>(k) / n);
      cd L, K;
      design::TunedLcLoopResponse(split, g, w, &L, &K);
      ms = std::max(ms, 1.0 / std::abs(1.0 + L));
      noise = std::max(noise, std::abs(K) / std::abs(1.0 + L));
    }
    EXPECT_NEAR(m.Ms, ms, 1e-6 * ms);
    EXPECT_NEAR(m.noise_peak, noise, 1e-6 * noise);
    cd L, K;
    design::TunedLcLoopResponse(split, g, m.crossover_rad_s, &L, &K);
    EXPECT_NEAR(std::abs(L), 1.0, 1e-9);
    EXPECT_NEAR(180.0 - std::fabs(std::arg(L)) * 180.0 / M_PI, m.phase_margin_deg, 1e-6);
  }
}

}  // namespace
}  // namespace maglev
