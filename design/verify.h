// Verification of a gain design: the nonlinear simulation from a perturbed start, its measured
// oscillation beside the roots' prediction.
#pragma once

#include <nlohmann/json.hpp>

#include "tuned_lc/model.h"
#include "tuned_lc/simulation.h"

namespace maglev::design {

struct Verification {
  double predicted_rate = 0.0;   // Re of the true root pair nearest the measured one [1/s]
  double predicted_omega = 0.0;  // Im of that pair [rad/s]
  double spectral_abscissa = 0.0;  // of the roots [1/s]
  MeasuredOscillation measured;  // from the simulated gap
  double duration = 0.0;         // simulated time [s]
  bool decays = false;           // the measured oscillation decays
};

// Simulates `options.duration` seconds (the fit skips the first 10 %, where the fast circuit
// transients die out) and fits the gap's oscillation.
Verification VerifyGains(const TunedLcParameters& p, const TunedLcGains& gains,
                         const TunedLcSimOptions& options);

nlohmann::json ToJson(const Verification& v);

}  // namespace maglev::design
