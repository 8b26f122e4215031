// The closed-loop characteristic polynomial of the linearised tuned-LC suspension, eqs 17-27,
// built as derived in docs/tuned_lc.md (spring term, force sign and typos corrected), and the
// modal analysis of its roots.
#pragma once

#include <complex>
#include <optional>
#include <vector>

#include "tuned_lc/model.h"
#include "tuned_lc/polynomial.h"
#include "tuned_lc/static_state.h"

namespace maglev {

struct TunedLcCharacteristic {
  // sum alpha_k s^k (eq 27, ascending): degree 8 with control, 6 without (E_c = 0).
  Polynomial alpha;
  // The factor the construction multiplies in: both rows of eq 19 are multiplied by the lead
  // filter's denominator D_c(s) = 1 + T s to clear it (eq 20), which multiplies gamma, p, eta
  // and so alpha by D_c once more than the true closed loop needs (docs/tuned_lc.md, section 5).
  // Its root s = -1/T is spurious. {1} without control.
  Polynomial spurious_factor;
};

// `gains` empty: the uncontrolled rig (E_c = 0).
TunedLcCharacteristic BuildCharacteristic(const TunedLcParameters& p, const TunedLcStatic& s,
                                          const std::optional<TunedLcGains>& gains);

struct TunedLcModes {
  std::vector<std::complex<double>> roots;           // all roots of alpha [1/s]
  std::vector<std::complex<double>> true_roots;      // roots minus the spurious ones
  std::vector<std::complex<double>> spurious_roots;  // computed roots matched to D_c's zeros
  double spectral_abscissa = 0.0;  // max real part of the true roots [1/s]
  // The complex pair of true roots with the largest real part (upper member), if any.
  std::optional<std::complex<double>> dominant_pair;
  // Smallest damping ratio -Re/|s| over true complex pairs with |Im s| < omega (the slow
  // envelope and body modes; the carrier-sideband pair near omega + omega_0 is excluded,
  // docs/tuned_lc.md section 6). 1 if there is no such pair.
  double min_slow_damping = 1.0;
  double omega = 0.0;  // supply angular frequency, for the classification [rad/s]
};

// Roots of the characteristic polynomial, with the spurious ones identified.
TunedLcModes AnalyseModes(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains);

}  // namespace maglev
