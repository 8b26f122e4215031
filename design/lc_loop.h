// The tuned-LC suspension's feedback loop broken at the supply amplitude E (the amplifier's
// input, where the controller acts; docs/tuned_lc.md section 8): from the true characteristic's
// split (tuned_lc/true_characteristic.h), D_c P + N_c Q = D_c P (1 + L), so
//   L(s) = N_c(s) Q(s) / (D_c(s) P(s)),   N_c = (K_p + 1) + (K_p + n) T s,  D_c = 1 + T s,
// the sign convention inside Q; the controller from the demodulated envelope H to E_c is
// K(s) = N_c/D_c [V/A^2]. Continuous: the margins are read over 0.1 rad/s to the supply's ω,
// where the envelope description holds (its fast pair near ω + ω_0 is an artefact, section 6).
#pragma once

#include <complex>

#include "results/loop_margins.h"
#include "tuned_lc/model.h"
#include "tuned_lc/true_characteristic.h"

namespace maglev::design {

// L(jω) and K(jω) of `gains` (gains.sign must be split.sign).
void TunedLcLoopResponse(const TunedLcTrueSplit& split, const TunedLcGains& gains, double omega,
                         std::complex<double>* L, std::complex<double>* K);

// The margins of `gains` (closed_loop_stable: every true root in the left half plane).
LoopMargins TunedLcMargins(const TunedLcTrueSplit& split, const TunedLcGains& gains, bool closed_loop_stable);

}  // namespace maglev::design
