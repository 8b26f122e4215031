#include "tuned_lc/carrier_interpolant.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace maglev {

CarrierInterpolant::CarrierInterpolant(std::vector<double> t, const std::vector<double>& v,
                                       double omega)
    : t_(std::move(t)), omega_(omega) {
  const size_t n = t_.size();
  if (n < 4 || v.size() != n || !(omega > 0.0))
    throw std::invalid_argument("CarrierInterpolant: needs >= 4 samples and omega > 0");
  c_.resize(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const size_t j0 = std::min(i > 0 ? i - 1 : 0, n - 4);
    const double tm = 0.5 * (t_[i] + t_[i + 1]), h = t_[i + 1] - t_[i];
    if (!(h > 0.0)) throw std::invalid_argument("CarrierInterpolant: t must increase");
    Eigen::Matrix4d M;
    Eigen::Vector4d rhs;
    for (int r = 0; r < 4; ++r) {
      const double tj = t_[j0 + static_cast<size_t>(r)];
      const double s = (tj - tm) / h, phi = omega * (tj - tm);
      M.row(r) << std::sin(phi), s * std::sin(phi), std::cos(phi), s * std::cos(phi);
      rhs(r) = v[j0 + static_cast<size_t>(r)];
    }
    // The basis is near-dependent as w h -> 0 (condition ~ (w h)^-3, 1e3 at 40 samples per
    // period); a pivoted QR keeps the interpolation conditions to rounding.
    const Eigen::Vector4d c = M.colPivHouseholderQr().solve(rhs);
    c_[i] = {c(0), c(1), c(2), c(3)};
  }
}

double CarrierInterpolant::operator()(double time) const {
  auto it = std::upper_bound(t_.begin(), t_.end(), time);
  size_t i = it == t_.begin() ? 0 : static_cast<size_t>(it - t_.begin()) - 1;
  i = std::min(i, c_.size() - 1);
  const double tm = 0.5 * (t_[i] + t_[i + 1]), h = t_[i + 1] - t_[i];
  const double s = (time - tm) / h, phi = omega_ * (time - tm);
  const std::array<double, 4>& c = c_[i];
  return (c[0] + c[1] * s) * std::sin(phi) + (c[2] + c[3] * s) * std::cos(phi);
}

}  // namespace maglev
