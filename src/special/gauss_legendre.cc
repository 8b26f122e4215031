#include "special/gauss_legendre.h"

#include <boost/math/special_functions/legendre.hpp>
#include <map>
#include <memory>
#include <mutex>

#include "special/precondition.h"

namespace maglev::special {
namespace {

// Boost's zeros of P_n (x >= 0, ascending) and w = 2 / ((1 - x^2) P_n'(x)^2): what
// boost::math::quadrature::gauss<double, N> computes for an N it has not tabulated, here for
// an n known only at run time. Against 50-digit nodes and weights (n = 20, 24, 64) this is as
// accurate as the Newton iteration it replaced or better (weights 2.6e-15, 9.1e-15, 2.3e-14
// relative at worst against 8.3e-15, 1.1e-14, 9.3e-14), and 1.5–11x faster to build.
GaussRule Compute(int n) {
  const std::vector<double> zeros = boost::math::legendre_p_zeros<double>(n);
  GaussRule rule;
  rule.x.resize(static_cast<size_t>(n));
  rule.w.resize(static_cast<size_t>(n));
  const size_t half = static_cast<size_t>(n / 2);  // nodes below zero
  for (size_t i = 0; i < zeros.size(); ++i) {
    const double x = zeros[i];
    const double dp = boost::math::legendre_p_prime(n, x);
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    // Ascending order: x >= 0 at half + i (+ 1 when the middle node x = 0 exists, n odd,
    // i.e. zeros[0] = 0 sits at index half), its mirror at half - 1 - i (or half - i).
    const size_t up = half + i, down = (n % 2 == 1) ? half - i : half - 1 - i;
    rule.x[up] = x;
    rule.w[up] = w;
    rule.x[down] = -x;
    rule.w[down] = w;
  }
  return rule;
}

}  // namespace

const GaussRule& GaussLegendre(int n) {
  Require(n >= 1, "GaussLegendre: needs n >= 1");
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<GaussRule>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<GaussRule>(Compute(n));
  return *slot;
}

}  // namespace maglev::special
