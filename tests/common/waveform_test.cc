// Waveform lookup: the O(1) interval guess (src/sim/waveform.cc) must pick the same sample
// interval as a binary search, so interpolated values are bit for bit those of the plain
// definition, written out here independently (linear and natural-cubic-spline forms).
#include "sim/waveform.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace maglev {
namespace {

// The interpolant on the interval found by std::upper_bound (the definition).
double Reference(const Waveform& w, double time) {
  const auto it = std::upper_bound(w.t.begin(), w.t.end(), time);
  if (it == w.t.begin()) return w.v.front();
  if (it == w.t.end()) return w.v.back();
  const size_t i = static_cast<size_t>(it - w.t.begin());
  const double h = w.t[i] - w.t[i - 1], s = (time - w.t[i - 1]) / h, a = 1.0 - s;
  if (w.curvature.empty()) return w.v[i - 1] + s * (w.v[i] - w.v[i - 1]);
  return a * w.v[i - 1] + s * w.v[i] +
         ((a * a * a - a) * w.curvature[i - 1] + (s * s * s - s) * w.curvature[i]) * h * h / 6.0;
}

void ExpectSameEverywhere(Waveform w) {
  std::mt19937 rng(7);
  const double t0 = w.t.front(), t1 = w.t.back(), span = t1 - t0;
  std::uniform_real_distribution<double> u(t0 - 0.05 * span, t1 + 0.05 * span);
  for (bool spline : {false, true}) {
    if (spline) w.FitCubicSpline();
    for (int k = 0; k < 20000; ++k) {
      const double time = u(rng);
      ASSERT_EQ(w.Evaluate(time), Reference(w, time)) << "t = " << time;
    }
    for (double time : w.t) ASSERT_EQ(w.Evaluate(time), Reference(w, time)) << "at a sample " << time;
  }
}

TEST(Waveform, UniformJitteredAndUnevenSamplingAllFindTheBinarySearchInterval) {
  Waveform uniform, jittered, uneven, repeated;
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 2e-5);  // 10 % of the 0.2 ms interval
  for (int k = 0; k <= 5000; ++k) {
    const double t = 2e-4 * k;
    uniform.t.push_back(t);
    jittered.t.push_back(t + (k > 0 && k < 5000 ? jitter(rng) : 0.0));
    uneven.t.push_back(1e-3 * std::pow(1.002, k));  // intervals growing 20 000-fold
    for (Waveform* w : {&uniform, &jittered, &uneven}) w->v.push_back(std::sin(377.0 * t) + 0.1 * (k % 3));
  }
  for (int k = 0; k < 400; ++k) repeated.t.push_back(k < 200 ? 0.0 : 1.0 + k);  // 200 equal times
  for (size_t k = 0; k < repeated.t.size(); ++k) repeated.v.push_back(static_cast<double>(k % 7));
  ExpectSameEverywhere(uniform);
  ExpectSameEverywhere(jittered);
  ExpectSameEverywhere(uneven);
  Waveform linear_only = repeated;  // a spline is not defined across equal times
  std::mt19937 rng2(5);
  std::uniform_real_distribution<double> u(-1.0, 401.0);
  for (int k = 0; k < 5000; ++k) {
    const double time = u(rng2);
    ASSERT_EQ(linear_only.Evaluate(time), Reference(linear_only, time)) << time;
  }
}

}  // namespace
}  // namespace maglev
