#include "inductance/spectral_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace maglev {
namespace {

SpectralTable::Values Sample(const CoilRingSpectrum& spectrum, double k) {
  const std::complex<double> core = spectrum.Core(k);
  return {spectrum.AirRemainder(k), core.real(), core.imag()};
}

}  // namespace

SpectralTable::SpectralTable(const CoilRingSpectrum& spectrum, double k_lo, double k_hi,
                             const Options& options)
    : options_(options), k_lo_(k_lo), k_hi_(k_hi) {
  if (!(0.0 < k_lo && k_lo < k_hi))
    throw std::logic_error("SpectralTable: needs 0 < k_lo < k_hi");
  for (double lo = k_lo; lo < k_hi; lo *= 2.0) Build(spectrum, lo, std::min(2.0 * lo, k_hi), 0);
}

void SpectralTable::Build(const CoilRingSpectrum& spectrum, double lo, double hi, int depth) {
  const int n = options_.degree;
  // Values at the Chebyshev–Lobatto points x_j = cos(pi j/n), mapped to [lo, hi].
  std::vector<Values> f(static_cast<size_t>(n + 1));
  Values panel_max{};
  for (int j = 0; j <= n; ++j) {
    const double k = 0.5 * (lo + hi) + 0.5 * (hi - lo) * std::cos(M_PI * j / n);
    f[j] = Sample(spectrum, k);
    ++evaluations_;
    for (int c = 0; c < kComponents; ++c) panel_max[c] = std::max(panel_max[c], std::abs(f[j][c]));
  }
  // Coefficients by the discrete cosine transform (Lobatto: end points weighted 1/2).
  Panel panel{lo, hi, std::vector<Values>(static_cast<size_t>(n + 1)), {}};
  for (int m = 0; m <= n; ++m) {
    Values sum{};
    for (int j = 0; j <= n; ++j) {
      const double weight = (j == 0 || j == n) ? 0.5 : 1.0;
      const double t = weight * std::cos(M_PI * m * j / n);
      for (int c = 0; c < kComponents; ++c) sum[c] += t * f[j][c];
    }
    const double scale = (m == 0 || m == n ? 1.0 : 2.0) / n;
    for (int c = 0; c < kComponents; ++c) panel.coef[m][c] = scale * sum[c];
  }
  bool accepted = true;
  for (int c = 0; c < kComponents; ++c) max_abs_[c] = std::max(max_abs_[c], panel_max[c]);
  for (int c = 0; c < kComponents; ++c) {
    // Interpolation error estimate: the size of the last three coefficients.
    const double tail = std::abs(panel.coef[n][c]) + std::abs(panel.coef[n - 1][c]) +
                        std::abs(panel.coef[n - 2][c]);
    panel.error[c] = tail;
    // Relative to the panel, with a floor far below the largest value met so far (panels are
    // built from low k up, where the spectrum is largest): values below the floor are
    // rounding noise (e.g. the air remainder, a difference of two ~k^-2 terms) or underflow.
    // Re and Im of the core share one scale (Im alone can be pure noise for tiny sigma).
    const double scale = c == 0 ? max_abs_[0] : std::max(max_abs_[1], max_abs_[2]);
    const double floor = options_.abs_floor * scale;
    if (tail > options_.rel_tol * panel_max[c] + floor) accepted = false;
  }
  if (!accepted && depth < options_.max_splits) {
    const double mid = 0.5 * (lo + hi);
    Build(spectrum, lo, mid, depth + 1);
    Build(spectrum, mid, hi, depth + 1);
    return;
  }
  panels_.push_back(std::move(panel));
}

const SpectralTable::Panel& SpectralTable::Find(double k) const {
  auto it = std::upper_bound(panels_.begin(), panels_.end(), k,
                             [](double value, const Panel& p) { return value < p.hi; });
  if (it == panels_.end()) --it;
  return *it;
}

SpectralTable::Values SpectralTable::operator()(double k) const {
  k = std::clamp(k, k_lo_, k_hi_);
  const Panel& p = Find(k);
  const double t = (2.0 * k - p.lo - p.hi) / (p.hi - p.lo);
  // Clenshaw recurrence for sum' c_m T_m(t), kept by hand: the three components' independent
  // recurrences run in one loop and overlap in the pipeline, 62-75 ns per lookup (degree 32)
  // against 135-155 ns for three boost::math::chebyshev_clenshaw_recurrence calls, with
  // bit-identical values (measured 2026-12-15; the single-component sum in geometry_curve.cc
  // is Boost's, 37.7 ns against our 38.8 ns).
  Values b1{}, b2{};
  const int n = static_cast<int>(p.coef.size()) - 1;
  for (int m = n; m >= 1; --m) {
    for (int c = 0; c < kComponents; ++c) {
      const double b0 = 2.0 * t * b1[c] - b2[c] + p.coef[m][c];
      b2[c] = b1[c];
      b1[c] = b0;
    }
  }
  Values out;
  for (int c = 0; c < kComponents; ++c) out[c] = t * b1[c] - b2[c] + p.coef[0][c];
  return out;
}

std::vector<double> SpectralTable::Breaks() const {
  std::vector<double> breaks;
  for (const Panel& p : panels_) breaks.push_back(p.lo);
  breaks.push_back(k_hi_);
  return breaks;
}

SpectralTable::Values SpectralTable::ErrorAt(double k) const {
  return Find(std::clamp(k, k_lo_, k_hi_)).error;
}

}  // namespace maglev
