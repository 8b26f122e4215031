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
  v.measured = MeasureOscillation(trace, p.x_e, 0.1 * options.duration);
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
  v.decays = v.measured.rate < 0.0;
  return v;
}

nlohmann::json ToJson(const Verification& v) {
  return {{"predicted_decay_rate", v.predicted_rate},
          {"predicted_frequency_hz", v.predicted_omega / (2.0 * M_PI)},
          {"spectral_abscissa", v.spectral_abscissa},
          {"measured_decay_rate", v.measured.rate},
          {"measured_frequency_hz", v.measured.omega / (2.0 * M_PI)},
          {"measured_oscillatory", v.measured.oscillatory},
          {"fit_relative_rms", v.measured.fit_rms},
          {"duration", v.duration},
          {"decays", v.decays},
          {"note", "rates are Re s [1/s] of the dominant complex pair; negative means decay"}};
}

}  // namespace maglev::design
