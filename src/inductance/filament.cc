#include "inductance/filament.h"

#include <boost/math/special_functions/ellint_rd.hpp>
#include <cmath>

namespace maglev {

double FilamentMutualInductance(double a, double b, double d) {
  constexpr double kMu0 = 4e-7 * M_PI;
  const double rho1 = std::hypot(a - b, d);  // least distance between the filaments
  const double rho2 = std::hypot(a + b, d);  // greatest distance
  if (rho1 == 0.0) return INFINITY;
  const double s = rho1 + rho2;
  const double k1 = 4.0 * a * b / (s * s);
  const double kc2 = 4.0 * rho1 * rho2 / (s * s);  // 1 - k1^2
  return 2.0 * kMu0 / 3.0 * std::sqrt(a * b) * k1 * std::sqrt(k1) *
         boost::math::ellint_rd(0.0, kc2, 1.0);
}

}  // namespace maglev
