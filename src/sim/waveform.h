// A sampled signal u(t) (a measured supply voltage, a drive input), interpolated between its
// samples: linearly, or by a natural cubic spline once FitCubicSpline() was called.
#pragma once

#include <string>
#include <vector>

namespace maglev {

// Defined on [t.front(), t.back()]; outside, the nearest end value.
struct Waveform {
  std::vector<double> t, v;  // s, signal unit (V for a supply)
  std::string source;        // file name, for messages
  std::vector<double> curvature;  // spline d2v/dt2 at the samples; empty: linear
  double Evaluate(double time) const;
  // du/dt of the interpolant (one-sided at a sample; 0 outside [t.front(), t.back()]).
  double Slope(double time) const;
  // C2 interpolation with error O(h^4 v^(4)) instead of the linear O(h^2 v''): linear
  // interpolation of a sampled sinusoid shrinks its mean amplitude by (omega h)^2/12
  // (5e-4 for 60 Hz at 5 kHz), which biases identified impedances by as much.
  void FitCubicSpline();
};

// The median interval between successive sample times `t` (increasing, at least 2 of them).
double MedianInterval(const std::vector<double>& t);

}  // namespace maglev
