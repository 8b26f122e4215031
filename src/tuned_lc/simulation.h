// Nonlinear time-domain simulation of the tuned-LC suspension: the full circuit (eq 1) at the
// supply frequency, L(x) of eq 5, the instantaneous force (1/2) i^2 dL/dx, the body under the
// leaf spring or gravity, and the current-feedback law with an amplitude demodulator.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tuned_lc/model.h"

namespace maglev {

struct TunedLcSimOptions {
  double duration = 0.4;             // [s]
  double initial_gap_offset = 1e-6;  // x(0) - x_e [m]; small, so the run stays linear
  int samples_per_period = 1;        // output samples per supply period, at fixed phase
  double rtol = 1e-10;               // CVODE relative tolerance
  // A planned experiment's signal u(t) [V] added to the supply amplitude: E = E_e + u(t)
  // (+ the controller's E_c); empty: none.
  std::function<double(double)> excitation;
  // Whether the returned trace holds the samples; false: they only go to the sink, so that
  // memory does not grow with the duration.
  bool keep_trace = true;
  std::string Validate() const;      // empty if usable
};

// Samples at t_k = k / (f samples_per_period).
struct TunedLcTrace {
  std::vector<double> t;  // [s]
  std::vector<double> x;  // gap [m]
  std::vector<double> i;  // coil current [A]
  std::vector<double> e;  // supply voltage E(t) sin(wt) [V]
  std::vector<double> H;  // demodulated feedback signal [A^2]
};

// One sample as it is computed: s, m, A, V, A^2.
struct TunedLcSample {
  double t, x, i, e, H;
};
using TunedLcSampleSink = std::function<void(const TunedLcSample&)>;

// States (q, lambda = L(x) i, x, dx/dt [, z]): capacitor charge [C], flux linkage [Wb], gap,
// velocity, lead-filter state [A^2]. The circuit starts on its equilibrium orbit
// (i = B_e, omega q = -A_e at t = 0) with the gap offset by `initial_gap_offset`.
// Demodulator: H = i^2 + (omega q)^2 - (A_e^2 + B_e^2), the squared amplitude from the coil
// current and the capacitor voltage q/C (scaled by omega C), which is the quadrature of i;
// it is exact, with no lag and no ripple, for a steady sinusoid (docs/tuned_lc.md section 7).
// The number of samples SimulateTunedLc delivers (t_k = k / (f samples_per_period) up to the
// duration, both ends included).
size_t TunedLcSampleCount(const TunedLcParameters& p, const TunedLcSimOptions& options);

// Each sample also goes to `sink` (if given) as soon as it is computed.
TunedLcTrace SimulateTunedLc(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains,
                             const TunedLcSimOptions& options, const TunedLcSampleSink& sink = {});

// The supply e(t_k) = E(t_k) sin(w t_k) of a planned experiment (`maglev plan`) at
// t_k = k / rate, k < rows: SimulateTunedLc with `excitation` [V] on E, with the controller
// `gains` (empty: uncontrolled), from the gap x_e + gap_offset. InputError unless rate is an
// integer multiple of f of at least 10 f (the rig's identification needs 10 samples per period).
std::vector<double> TunedLcPlannedSupply(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains,
                                         const std::function<double(double)>& excitation, double rate,
                                         size_t rows, double gap_offset);

// The oscillation of y(t) = x(t) - x_e: a Prony (linear-prediction) fit of `pairs` damped
// sinusoids plus a constant, y_k = sum_j c_j y_{k-j} + c_0 (j = 1..2 pairs), by least squares on
// the samples with t >= skip; the roots z of z^2p - sum c_j z^(2p-j) give s = ln(z) / dt. The
// amplitude of each pair follows from a second least-squares fit; the reported pair is the one
// with the largest real part among those carrying >= 5 % of the largest amplitude (a mode the
// fit invents for rounding noise carries almost none). Two pairs are needed because designed
// gains often leave two body/envelope pairs with nearly equal real parts.
struct MeasuredOscillation {
  bool oscillatory = false;  // a complex pair was found
  double rate = 0.0;         // Re s [1/s]: > 0 growth, < 0 decay
  double omega = 0.0;        // Im s [rad/s]
  double fit_rms = 0.0;      // rms residual of the fit relative to the rms of y
};
MeasuredOscillation MeasureOscillation(const TunedLcTrace& trace, double x_e, double skip,
                                       int pairs = 2);

}  // namespace maglev
