// Zero-phase smoothing of a uniformly sampled input channel (the measured supply v) before it
// drives the model: the Whittaker–Henderson smoother
//   s = argmin Σ (y_k − s_k)² + λ Σ (Δ⁴ s)_k²,   i.e. (I + λ DᵀD) s = y,
// with D the 4th-difference operator. Its response to a sinusoid at θ rad/sample is
// 1 / (1 + λ (2 sin(θ/2))⁸), a Butterworth-like low-pass of order 4 with no phase shift;
// λ is chosen so that the half-power point lies at the cutoff frequency.
// Why: measurement noise on v makes any interpolant rough, and CVODES then has to resolve
// the model's response to that noise (5-10x more steps) although it changes the fitted
// currents by far less than their own noise (docs/identification.md).
#pragma once

#include <vector>

namespace maglev {

// λ for a half-power point at cutoff [Hz] when sampling at rate [Hz] (cutoff < rate / 2).
double WhittakerLambda(double cutoff, double rate);

// Amplitude response at frequency f [Hz]: 1 / (1 + λ (2 sin(π f / rate))⁸).
double WhittakerGain(double lambda, double f, double rate);

// The smoothed samples (banded Cholesky, O(N)); y.size() >= 5.
std::vector<double> WhittakerSmooth(const std::vector<double>& y, double lambda);

}  // namespace maglev
