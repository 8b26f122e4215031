// Goodness of fit of a measured channel at the optimum (docs/identification.md, "Goodness of
// fit"): do the weighted residuals r_k = (model − data)/σ look like the noise they are weighted
// by? Three tests, each rejecting at p < alpha (1e-3, so that a fit of the true model with a
// few channels raises `misfit` in well under 5 % of experiments):
//   * size: σ given, Σ r² against χ²(ν), ν = N − the channel's share of the free parameters;
//     σ estimated (4th differences), rms/σ̂ against its spread under the model,
//     var(rms²/σ̂²) ≈ (2 + 5.26)/N (5.26/N from the correlated 4th differences);
//   * whiteness: the autocorrelation r_k, k = 1…K (K = min(20, N/10)), against its 99 % band
//     ±2.576/√N as MATLAB's `resid` shows it, and the Ljung–Box statistic
//     Q = N(N+2) Σ r_k²/(N−k) against χ²(K);
//   * independence from the input: the cross-correlations c_k = corr(r_{i}, u_{i−k}),
//     k = 0…K, tested by T = N cᵀ R⁺ c against χ²(rank R), N⁻¹R the covariance of the c_k for
//     white residuals (a sinusoidal input makes them strongly dependent; R⁺ over R's
//     well-conditioned directions accounts for it).
#pragma once

#include <vector>

#include "results/fit_report.h"

namespace maglev::identify {

// `residuals`: a channel's weighted residuals in time order; `input`: the measured input at the
// same samples (empty if the trace has none); `parameter_share`: the free parameters this
// channel accounts for (P N / N_total); `sigma_estimated`: σ came from the data.
ChannelGoodness AssessChannelFit(const std::vector<double>& residuals,
                                 const std::vector<double>& input, double parameter_share,
                                 bool sigma_estimated, double alpha = 1e-3);

}  // namespace maglev::identify
