#include "design/verify.h"

#include <cmath>

#include "tuned_lc/characteristic.h"

namespace maglev::design {

Verification VerifyGains(const TunedLcParameters& p, const TunedLcGains& gains,
                         const TunedLcSimOptions& options) {
  Verification v;
  const TunedLcModes modes = AnalyseModes(p, gains);
  v.spectral_abscissa = modes.spectral_abscissa;
  const TunedLcTrace trace = SimulateTunedLc(p, gains, options);
  v.duration = options.duration;
  v.measured = MeasureOscillation(trace, p.x_e, VerificationSkip(options.duration));
  // The predicted pair is the true root nearest the measured one: at an optimum two pairs
  // often share the largest real part, and the run shows whichever the gap excites more.
  const std::complex<double> measured(v.measured.rate, v.measured.omega);
  double distance = HUGE_VAL;
  for (const auto& r : modes.true_roots) {
    if (r.imag() > 0.0 && std::abs(r - measured) < distance) {
      distance = std::abs(r - measured);
      v.predicted_rate = r.real();
      v.predicted_omega = r.imag();
    }
  }
  v.decays = VerificationPasses(v.measured);
  return v;
}

}  // namespace maglev::design
