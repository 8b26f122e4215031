// The tuned-LC suspension as a rig of the identification engine (rig/rig.h): parameters R, C,
// L_inf, k1, k2, m and K_s (spring rigs) of dynamics.h; the model is driven by the measured
// supply voltage e = E(t) sin(wt), interpolated at the carrier (carrier_interpolant.h), and
// starts on the equilibrium orbit at the trace's first row with the gap x_e + gap offset;
// outputs e [V], the coil current i [A] and the gap x [m].
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rig/registry.h"
#include "tuned_lc/carrier_interpolant.h"
#include "tuned_lc/model.h"

namespace maglev {

RigEntry TunedLcRigEntry();

class TunedLcRig final : public Rig {
 public:
  explicit TunedLcRig(TunedLcModel model);

  const RigDescription& Description() const override;
  const std::string& ModelFile() const override { return model_.file; }
  std::vector<ParameterSlot> Parameters() const override;
  double Value(int slot) const override;
  void SetOption(const std::string& name, const std::vector<double>& values) override;
  void Prepare(std::vector<TraceData>& traces, double rtol, std::vector<std::string>* notes) override;
  void SetRtol(double rtol) override;
  std::string CheckValues(const FreeParameters& p) const override;
  OutputRun Simulate(const TraceData& trace, const FreeParameters& p,
                     const std::vector<double>& times, bool sensitivities) const override;
  std::vector<double> InitialState(const TraceData& trace) const override;  // on its orbit
  std::vector<std::pair<double, double>> StateRanges(const TraceData& trace) const override;
  std::string FormatModel(const FreeParameters& p,
                          const std::vector<std::string>& header) const override;
  std::string ExtraRemedy(size_t traces) const override;
  std::string NoiseCaveat() const override;

  // The experiment driven by `supply` (Simulate with the trace's measured e). The outputs'
  // rates leave out de/dt: of the measurable outputs none depends on e directly.
  OutputRun SimulateDriven(const std::function<double(double)>& supply, const FreeParameters& p,
                           const std::vector<double>& times, bool sensitivities) const;
  // The model with `p`; a robust set overrides some keys of the nominal parameters (k1 and
  // L_inf as scale factors, docs/tuned_lc.md §8) and elsewhere follows the fitted values.
  TunedLcModel Fitted(const FreeParameters& p) const;

 private:
  TunedLcModel model_;
  double gap_offset_ = 1e-6;  // [m] initial x - x_e, as `maglev simulate --gap-offset`
  double rtol_ = 1e-8;
  // Each prepared trace's supply (the trace's input, kept alive) and its carrier interpolant.
  std::vector<std::pair<std::shared_ptr<const Waveform>, CarrierInterpolant>> supplies_;
};

}  // namespace maglev
