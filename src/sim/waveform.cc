#include "sim/waveform.h"

#include <algorithm>

namespace maglev {
namespace {

// The index of the first sample time after `time` (std::upper_bound's), found in O(1) for
// (nearly) uniform sampling: a guess from the mean interval, then a short walk; a binary search
// if the walk is long. An integrator calls Evaluate ~16 times per step.
size_t UpperBound(const std::vector<double>& t, double time) {
  const size_t n = t.size();
  if (n < 2 || !(time >= t.front())) return time < t.front() ? 0 : n;
  if (time >= t.back()) return n;
  const double position = (time - t.front()) / (t.back() - t.front()) * static_cast<double>(n - 1);
  size_t i = std::min(n - 1, static_cast<size_t>(position) + 1);  // t[i] > time is the goal
  for (int walk = 0; walk < 8; ++walk) {
    if (t[i] <= time) ++i;                      // too early: step right
    else if (i > 0 && t[i - 1] > time) --i;     // too late: step left
    else return i;                              // t[i−1] <= time < t[i]
  }
  return static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
}

}  // namespace

double Waveform::Evaluate(double time) const {
  const size_t i = UpperBound(t, time);
  if (i == 0) return v.front();
  if (i == t.size()) return v.back();
  const double h = t[i] - t[i - 1];
  const double s = (time - t[i - 1]) / h;
  if (curvature.empty()) return v[i - 1] + s * (v[i] - v[i - 1]);
  const double a = 1.0 - s;
  return a * v[i - 1] + s * v[i] +
         ((a * a * a - a) * curvature[i - 1] + (s * s * s - s) * curvature[i]) * h * h / 6.0;
}

double Waveform::Slope(double time) const {
  if (t.size() < 2 || time < t.front() || time > t.back()) return 0.0;
  const size_t i = std::min(UpperBound(t, time), t.size() - 1);
  const double h = t[i] - t[i - 1];
  const double s = (time - t[i - 1]) / h;
  const double secant = (v[i] - v[i - 1]) / h;
  if (curvature.empty()) return secant;
  const double a = 1.0 - s;  // d/dt of Evaluate's cubic terms: (∓3a² ± 1, 3s² − 1) h / 6
  return secant + ((1.0 - 3.0 * a * a) * curvature[i - 1] + (3.0 * s * s - 1.0) * curvature[i]) * h / 6.0;
}

void Waveform::FitCubicSpline() {
  // Natural spline: tridiagonal system for the second derivatives (Thomas algorithm).
  const size_t n = t.size();
  curvature.assign(n, 0.0);
  if (n < 3) return;
  std::vector<double> c(n, 0.0), d(n, 0.0);
  for (size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const double rhs = 6.0 * ((v[k + 1] - v[k]) / h1 - (v[k] - v[k - 1]) / h0);
    const double diag = 2.0 * (h0 + h1) - h0 * c[k - 1];
    c[k] = h1 / diag;
    d[k] = (rhs - h0 * d[k - 1]) / diag;
  }
  for (size_t k = n - 2; k >= 1; --k) curvature[k] = d[k] - c[k] * curvature[k + 1];
}

double MedianInterval(const std::vector<double>& t) {
  std::vector<double> dt(t.size() - 1);
  for (size_t k = 1; k < t.size(); ++k) dt[k - 1] = t[k] - t[k - 1];
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

}  // namespace maglev
