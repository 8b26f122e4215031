// The true closed-loop characteristic polynomial of the tuned-LC suspension (degree 7, the
// spurious factor D_c of eq 20 divided out), split so the gain design builds it in a few flops
// per evaluation. Every row entry of eq 20 is D_c X_D + N_c X_N (docs/tuned_lc.md section 4), and
// gamma, p, eta are quadratic forms in (D_c, N_c) with a common factor D_c and no N_c^2 term (its
// coefficient, 2A_e s 2wB_e - 2B_e s 2wA_e, vanishes: section 5), so
//   alpha(s) = D_c(s) [D_c(s) P(s) + N_c(s) Q(s)],   N_c = (K_p+1) + (K_p+n) T s,  D_c = 1 + T s,   (1)
// where P (degree 6) and Q (degree 5, proportional to the sign) depend on the rig and sign only.
#pragma once

#include <array>

#include "tuned_lc/model.h"

namespace maglev {

struct TunedLcTrueSplit {
  std::array<double, 7> P{};  // ascending coefficients of P(s) in eq 1
  std::array<double, 6> Q{};  // ascending coefficients of Q(s) in eq 1, for `sign`
  int sign = -1;
  double omega = 0.0;  // supply angular frequency [rad/s]: the slow-mode bound, as in TunedLcModes
};

// P and Q of eq 1 for the rig `p` (its statics computed here) and the feedback sign (-1 or 1).
TunedLcTrueSplit SplitTrueCharacteristic(const TunedLcParameters& p, int sign);

// Ascending coefficients of D_c P + N_c Q (degree 7; leading coefficient T m L_e^2 > 0).
// Throws std::logic_error if gains.sign differs from split.sign.
std::array<double, 8> TrueCharacteristic(const TunedLcTrueSplit& split, const TunedLcGains& gains);

struct TunedLcStability {
  double spectral_abscissa = 0.0;  // max real part of the 7 true roots [1/s]
  double min_slow_damping = 1.0;   // as TunedLcModes::min_slow_damping
};

// The abscissa and slow damping from the 7 roots of eq 1 (SmallPolynomialRoots, no heap
// allocation). They equal AnalyseModes' to rounding (~1e-12 relative, tests/tuned_lc/
// true_characteristic_test.cc) except where a true root lies at -1/T, which AnalyseModes may
// remove in place of the spurious one; here the spurious root is divided out exactly.
TunedLcStability TrueStability(const TunedLcTrueSplit& split, const TunedLcGains& gains);

}  // namespace maglev
