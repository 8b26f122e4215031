// The electromagnet–ball levitator as a rig of the identification engine (rig/rig.h),
// identified in closed loop: the trace's measured reference r drives the loop, the controller
// of the model file is known, and the plant and sensor parameters are fitted from any of the
// logged ADC reading y, DAC output u, coil current i and (with a second sensor) gap x.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ball_levitator/ball_model.h"
#include "rig/registry.h"

namespace maglev {

RigEntry BallRigEntry();

class BallRig final : public Rig {
 public:
  explicit BallRig(BallModel model) : model_(std::move(model)) {}

  const RigDescription& Description() const override;
  const std::string& ModelFile() const override { return model_.file; }
  std::vector<ParameterSlot> Parameters() const override;
  double Value(int slot) const override { return model_.values[static_cast<size_t>(slot)]; }
  std::string Variant() const override;
  void SetOption(const std::string& name, const std::vector<double>& values) override;
  void Prepare(std::vector<TraceData>& traces, double rtol, std::vector<std::string>* notes) override;
  void SetRtol(double rtol) override;
  std::string CheckValues(const FreeParameters& p) const override;
  OutputRun Simulate(const TraceData& trace, const FreeParameters& p,
                     const std::vector<double>& times, bool sensitivities) const override;
  std::string FormatModel(const FreeParameters& p, const std::vector<std::string>& header) const override;
  std::string ExtraRemedy(size_t traces) const override;

  const BallModel& Model() const { return model_; }
  // The model with the free parameters `p`.
  BallModel Fitted(const FreeParameters& p) const;

 private:
  BallModel model_;
  double rtol_ = 1e-7;
};

}  // namespace maglev
