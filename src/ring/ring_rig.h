// Thomson's jumping ring as a rig of the identification engine (rig/rig.h): parameters R1,
// l1, R2, l2, m, beta and those of its M(z) model; each trace's experiment is the switch-on
// transient from rest driven by the trace's measured v (smoothed zero-phase), or by a sinusoid
// at the trace's V_rms; outputs v [V], i1, i2 [A], z [m] and zdot [m/s] (the last not a channel).
#pragma once

#include <string>
#include <vector>

#include "rig/registry.h"
#include "ring/ring_model.h"

namespace maglev {

RigEntry RingRigEntry();

class RingRig final : public Rig {
 public:
  explicit RingRig(RingModel model);

  const RigDescription& Description() const override;
  const std::string& ModelFile() const override { return model_.file; }
  std::vector<ParameterSlot> Parameters() const override;
  double Value(int slot) const override;
  std::string Variant() const override;
  void SetOption(const std::string& name, const std::vector<double>& values) override;
  void Prepare(std::vector<TraceData>& traces, double rtol, std::vector<std::string>* notes) override;
  void SetRtol(double rtol) override;
  std::string CheckValues(const FreeParameters& p) const override;
  OutputRun Simulate(const TraceData& trace, const FreeParameters& p,
                     const std::vector<double>& times, bool sensitivities) const override;
  std::vector<double> InitialState(const TraceData& trace) const override;  // rest
  std::vector<std::pair<double, double>> StateRanges(const TraceData& trace) const override;
  std::string FormatModel(const FreeParameters& p,
                          const std::vector<std::string>& header) const override;
  std::string ExtraRemedy(size_t traces) const override;

  // The model with `p`, and driven as `trace` is.
  RingModel With(const FreeParameters& p) const;
  RingModel ForTrace(const TraceData& trace, const FreeParameters& p) const;

 private:
  RingModel model_;
  std::vector<double> V_rms_per_trace_;  // the supply of traces without v [V]
  // The measured v is smoothed with its half-power point at v_smoothing_ × the supply
  // frequency (attenuation 1e-8 at f for 10 and 5 kHz sampling); 0 drives the model raw.
  double v_smoothing_ = 10.0;
  double rtol_ = 1e-6;
  std::vector<double> atol_;  // per state: rtol × its peak in a run at the model's values
  std::vector<double> peak_;  // that peak, floored (A, A, m, m/s)
};

}  // namespace maglev
