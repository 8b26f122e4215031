// The goodness-of-fit tests of identify/goodness_of_fit.h on residuals of known law: under the
// model (white Gaussian residuals of the weighted size) each test's p-value is uniform, so the
// fraction below 0.1 lies within binomial bounds and `misfit` (every test at alpha = 1e-3) is
// rare; each kind of misfit (too large, coloured, following the input) is rejected.
#include "identify/goodness_of_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "signal/noise_estimate.h"

namespace maglev::identify {
namespace {

constexpr size_t kN = 2000;  // samples of a channel
constexpr int kSeeds = 300;

std::vector<double> White(std::mt19937_64& rng, double sd = 1.0) {
  std::normal_distribution<double> n(0.0, sd);
  std::vector<double> r(kN);
  for (double& v : r) v = n(rng);
  return r;
}

// A 60 Hz supply sampled at 5 kHz (strongly self-correlated: the case the input test
// decorrelates), with a little noise.
std::vector<double> Supply(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 0.2);
  std::vector<double> u(kN);
  for (size_t k = 0; k < kN; ++k) u[k] = 170.0 * std::cos(2.0 * M_PI * 60.0 * static_cast<double>(k) / 5000.0 + 0.3) + n(rng);
  return u;
}

TEST(GoodnessOfFit, UnderTheModelPValuesAreUniformAndMisfitIsRare) {
  // 300 replicates: the fraction of p < 0.1 is 0.1 ± 3 sqrt(0.09/300) = [0.048, 0.152] for
  // each test; `misfit` (three tests at 1e-3) is expected in ~0.3 % of them, asserted <= 2 %.
  std::mt19937_64 rng(1);
  int chi2_low = 0, white_low = 0, input_low = 0, misfits = 0;
  for (int s = 0; s < kSeeds; ++s) {
    const ChannelGoodness g = AssessChannelFit(White(rng), Supply(rng), 3.0, false);
    chi2_low += *g.chi2_p_value < 0.1;
    white_low += g.whiteness_p < 0.1;
    input_low += *g.input_p < 0.1;
    misfits += g.misfit;
  }
  const double lo = 0.1 - 3.0 * std::sqrt(0.09 / kSeeds), hi = 0.1 + 3.0 * std::sqrt(0.09 / kSeeds);
  for (const auto& [name, count] : {std::pair{"chi2", chi2_low}, {"whiteness", white_low}, {"input", input_low}}) {
    EXPECT_GE(count / double(kSeeds), lo) << name;
    EXPECT_LE(count / double(kSeeds), hi) << name;
  }
  EXPECT_LE(misfits, kSeeds / 50);
}

TEST(GoodnessOfFit, EstimatedNoiseRatioStaysUnderItsLimitUnderTheModel) {
  // σ estimated from the data's 4th differences (signal/noise_estimate.h, as the engine does):
  // rms/σ̂ stays under its 1 − 1e-3 limit, whose spread allows for σ̂'s own, in all but a few
  // replicates (asserted <= 2 %), and σ̂'s spread is what the limit assumes: the sd of
  // σ̂²/σ² over the replicates is within 25 % of sqrt(5.26/N).
  std::mt19937_64 rng(2);
  int over = 0;
  double sum = 0.0, sum2 = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    std::vector<double> r = White(rng);
    const double sigma = EstimateNoise(r);
    sum += sigma * sigma;
    sum2 += sigma * sigma * sigma * sigma;
    for (double& v : r) v /= sigma;
    const ChannelGoodness g = AssessChannelFit(r, {}, 3.0, true);
    over += *g.noise_ratio > *g.noise_ratio_limit;
  }
  EXPECT_LE(over, kSeeds / 50);
  const double mean = sum / kSeeds, sd = std::sqrt(sum2 / kSeeds - mean * mean);
  EXPECT_NEAR(sd, std::sqrt(5.26 / kN), 0.25 * std::sqrt(5.26 / kN));
}

TEST(GoodnessOfFit, EachKindOfMisfitIsRejected) {
  std::mt19937_64 rng(3);
  // Noise 15 % larger than the σ the residuals were weighted by (a wrong --noise, or a model
  // error of that size): χ²/ν = 1.32 on 2000 samples.
  const ChannelGoodness big = AssessChannelFit(White(rng, 1.15), {}, 3.0, false);
  EXPECT_TRUE(big.misfit);
  EXPECT_LT(*big.chi2_p_value, 1e-6);
  // Coloured residuals (AR(1), coefficient 0.3, rescaled to unit variance): not white.
  std::vector<double> ar = White(rng);
  for (size_t k = 1; k < kN; ++k) ar[k] = 0.3 * ar[k - 1] + std::sqrt(1.0 - 0.09) * ar[k];
  const ChannelGoodness coloured = AssessChannelFit(ar, {}, 3.0, false);
  EXPECT_TRUE(coloured.misfit);
  EXPECT_LT(coloured.whiteness_p, 1e-6);
  EXPECT_GE(coloured.lags_outside_band, 1);
  // Residuals that follow the input (an impedance error): a delayed copy of the supply with an
  // amplitude of 0.35 of the noise sd (correlation ~0.25).
  const std::vector<double> u = Supply(rng);
  std::vector<double> follows = White(rng);
  for (size_t k = 3; k < kN; ++k) follows[k] += 0.35 * u[k - 3] / 170.0;
  const ChannelGoodness input = AssessChannelFit(follows, u, 3.0, false);
  EXPECT_TRUE(input.misfit);
  EXPECT_LT(*input.input_p, 1e-6);
}

}  // namespace
}  // namespace maglev::identify
