// The noise level of a measured channel estimated from the data alone.
#pragma once

#include <vector>

namespace maglev {

// Noise standard deviation of a smoothly varying, uniformly sampled signal from its
// high-frequency content: 4th differences d_k = y_k − 4y_{k+1} + 6y_{k+2} − 4y_{k+3} + y_{k+4}
// of white noise have variance 70 σ², and the signal's share is O((ωΔt)⁴); the median
// absolute difference makes it robust to the few samples around lift-off:
//   σ₀ = 1.4826 · median|d|, then σ̂ = RMS(d over |d| <= 4 σ₀) / √70.
// NaN for fewer than 5 values.
double EstimateNoise(const std::vector<double>& values);

}  // namespace maglev
