#include "signal/noise_estimate.h"

#include <algorithm>
#include <cmath>

namespace maglev {

double EstimateNoise(const std::vector<double>& y) {
  if (y.size() < 5) return NAN;
  std::vector<double> d(y.size() - 4);
  for (size_t k = 0; k + 4 < y.size(); ++k)
    d[k] = std::fabs(y[k] - 4.0 * y[k + 1] + 6.0 * y[k + 2] - 4.0 * y[k + 3] + y[k + 4]);
  std::vector<double> sorted = d;
  auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double robust = 1.4826 * *mid;  // sd of d from its median absolute value
  // Refined: the RMS of the differences within 4 robust sds (Gaussian efficiency ~100 %
  // instead of the median's 37 %; the cut loses 6e-5 of a Gaussian's mass).
  double sum = 0.0;
  size_t used = 0;
  for (double x : d)
    if (x <= 4.0 * robust) {
      sum += x * x;
      ++used;
    }
  if (used == 0 || !(robust > 0.0)) return robust / std::sqrt(70.0);
  return std::sqrt(sum / static_cast<double>(used) / 70.0);
}

}  // namespace maglev
