// A cached, z-independent table of the spectral density of CoilRingSpectrum: piecewise
// Chebyshev interpolants of (W - model, Re core, Im core) on geometrically graded panels of
// [k_lo, k_hi]. Building it costs ~1e3 evaluations of the spectrum; each lookup afterwards is
// a Clenshaw sum, so every z of a curve (and dM/dz) reuses the same expensive work.
#pragma once

#include <array>
#include <vector>

#include "inductance/spectrum.h"

namespace maglev {

class SpectralTable {
 public:
  static constexpr int kComponents = 3;  // air remainder, Re core, Im core (m^4)
  using Values = std::array<double, kComponents>;

  struct Options {
    // A panel is accepted when its last Chebyshev coefficients are below this fraction of the
    // panel's largest value (per component), i.e. the interpolation is good to ~this relative.
    double rel_tol = 1e-12;
    // ... plus this fraction of the largest |value| of the component over all panels.
    double abs_floor = 1e-15;
    int degree = 32;      // Chebyshev degree per panel (degree + 1 Lobatto points)
    int max_splits = 12;  // bisections allowed below an octave
  };

  SpectralTable(const CoilRingSpectrum& spectrum, double k_lo, double k_hi, const Options& options);

  // Interpolated values; for k < k_lo the values at k_lo (the spectrum is flat there).
  Values operator()(double k) const;
  double k_lo() const { return k_lo_; }
  double k_hi() const { return k_hi_; }
  // Panel boundaries (ascending, first k_lo, last k_hi), to seed the k quadrature.
  std::vector<double> Breaks() const;
  // Estimated interpolation error (absolute, per component) on the panel holding k.
  Values ErrorAt(double k) const;
  int evaluations() const { return evaluations_; }
  // The largest |value| seen per component, for scaling.
  const Values& max_abs() const { return max_abs_; }

  struct Panel {
    double lo, hi;
    std::vector<Values> coef;  // Chebyshev coefficients c_0..c_n in t = (2k - lo - hi)/(hi - lo)
    Values error;              // estimated interpolation error (absolute)
  };
  const std::vector<Panel>& panels() const { return panels_; }

 private:
  void Build(const CoilRingSpectrum& spectrum, double lo, double hi, int depth);
  const Panel& Find(double k) const;

  Options options_;
  double k_lo_, k_hi_;
  std::vector<Panel> panels_;
  Values max_abs_{};
  int evaluations_ = 0;
};

}  // namespace maglev
