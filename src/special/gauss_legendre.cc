#include "special/gauss_legendre.h"

#include <cassert>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

namespace maglev::special {
namespace {

GaussRule Compute(int n) {
  GaussRule rule;
  rule.x.resize(static_cast<size_t>(n));
  rule.w.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    // Tricomi's initial guess for the i-th root, then Newton on P_n.
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    const size_t j = static_cast<size_t>(n - 1 - i);  // ascending order
    rule.x[j] = x;
    rule.w[j] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return rule;
}

}  // namespace

const GaussRule& GaussLegendre(int n) {
  assert(n >= 1);
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<GaussRule>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<GaussRule>(Compute(n));
  return *slot;
}

}  // namespace maglev::special
