// Thomson's jumping ring: the coupled-circuit and motion model of Maximov et al. (2020),
// eqs 5–7, with its parameters, supply and M(z) model, and the model-file reader.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ring/mutual_inductance.h"
#include "ring/ring_parameters.h"
#include "sim/waveform.h"

namespace maglev {

struct Supply {
  double V_rms = 0.0;  // V; V(t) = √2 V_rms cos(2π f t + phase)
  double f = 60.0;     // Hz
  double phase = 0.0;  // rad
  std::shared_ptr<const Waveform> measured;  // if set, used instead of the sinusoid
  double omega() const { return 2.0 * M_PI * f; }
  double Voltage(double t) const;
};

struct RingModel {
  RingParameters<double> parameters{};
  MzModel mutual_inductance;
  Supply supply;
  std::string file;  // the model file it came from

  double omega() const { return supply.omega(); }
};

// Reads a `system = "thomson_ring"` model file (format in docs/file_formats.md). Unknown or
// missing keys, wrong types and non-physical values are InputErrors naming file and key.
RingModel LoadRingModel(const std::string& path);

// Checks physical consistency: R, l, m > 0, β >= 0, M-model parameters > 0, and
// l1·l2 > M(z)² over the model's range (the inductance matrix must be positive definite).
// Returns the reason, or "" if the model is usable.
std::string CheckRingModel(const RingModel& model);

// The model file text for `model` (used by --out-model); `header` lines become comments.
std::string FormatRingModel(const RingModel& model, const std::vector<std::string>& header = {});

// Names and SI units of the identifiable parameters of `model`, in RingParameter slot order
// ("R1", "Ohm"), ..., then the M(z) parameters of its kind.
struct ParameterInfo {
  int slot;
  std::string name;
  std::string unit;
};
std::vector<ParameterInfo> RingParameterInfo(MzKind kind);

}  // namespace maglev
