#include "signal/whittaker_smoother.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace maglev {

double WhittakerLambda(double cutoff, double rate) {
  const double x = std::pow(2.0 * std::sin(M_PI * cutoff / rate), 8);
  return 1.0 / x;
}

double WhittakerGain(double lambda, double f, double rate) {
  return 1.0 / (1.0 + lambda * std::pow(2.0 * std::sin(M_PI * f / rate), 8));
}

std::vector<double> WhittakerSmooth(const std::vector<double>& y, double lambda) {
  constexpr int kBand = 4;  // half-bandwidth of I + λ DᵀD
  const size_t n = y.size();
  if (n < 5) throw std::invalid_argument("WhittakerSmooth needs at least 5 samples");
  constexpr std::array<double, 5> c = {1.0, -4.0, 6.0, -4.0, 1.0};
  // band[i][d] = A(i, i + d), d = 0..4.
  std::vector<std::array<double, kBand + 1>> band(n);
  for (auto& row : band) row.fill(0.0);
  for (size_t i = 0; i < n; ++i) band[i][0] = 1.0;
  for (size_t k = 0; k + 4 < n; ++k)
    for (size_t a = 0; a < 5; ++a)
      for (size_t b = a; b < 5; ++b) band[k + a][b - a] += lambda * c[a] * c[b];
  // Banded Cholesky A = Rᵀ R, R upper with the same band, in place.
  for (size_t i = 0; i < n; ++i) {
    for (size_t d = 0; d <= kBand && i + d < n; ++d) {
      double s = band[i][d];
      for (size_t k = 1; k <= kBand - d && k <= i; ++k) s -= band[i - k][k] * band[i - k][k + d];
      band[i][d] = d == 0 ? std::sqrt(s) : s / band[i][0];
    }
  }
  // Rᵀ w = y, then R s = w.
  std::vector<double> s(y);
  for (size_t i = 0; i < n; ++i) {
    for (size_t k = 1; k <= kBand && k <= i; ++k) s[i] -= band[i - k][k] * s[i - k];
    s[i] /= band[i][0];
  }
  for (size_t i = n; i-- > 0;) {
    for (size_t d = 1; d <= kBand && i + d < n; ++d) s[i] -= band[i][d] * s[i + d];
    s[i] /= band[i][0];
  }
  return s;
}

}  // namespace maglev
