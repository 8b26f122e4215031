// Verification of a gain design: the nonlinear simulation from a perturbed start, its measured
// oscillation beside the roots' prediction (the struct and the pass rule are in
// results/command_results.h, shared with the report).
#pragma once

#include "results/command_results.h"
#include "tuned_lc/model.h"
#include "tuned_lc/simulation.h"

namespace maglev::design {

using maglev::Verification;

// Simulates `options.duration` seconds, fits the gap's oscillation after
// VerificationSkip(duration) and judges it by VerificationPasses.
Verification VerifyGains(const TunedLcParameters& p, const TunedLcGains& gains,
                         const TunedLcSimOptions& options);

}  // namespace maglev::design
