// A small test rig that proves "adding a rig is one folder" (docs/architecture.md): an RL
// circuit driving a spring–mass through a position-dependent inductance. It goes through the
// whole engine (simulate, identify with uncertainty, fitted traces) in rig_engine_test.cc.
//   L(x) = L0 / (1 + x/x0),  flux λ = L(x) i:  dλ/dt = u − R i
//     ⇒ di/dt = (u − R i − L'(x) ẋ i) / L(x),   L'(x) = −L0 / (x0 (1 + x/x0)²)
//   m ẍ = −k x − c ẋ + ½ i² L'(x)   (the force from the co-energy ½ L(x) i²; attractive)
// From rest (i = x = ẋ = 0), or from a fitted initial state. Outputs: u [V] (the input), i [A], y = x + y_offset [m] (a
// position sensor with an offset, fitted in the linear coordinate).
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/model_system.h"
#include "rig/registry.h"
#include "sim/forward_sensitivity.h"

namespace maglev::testing {
namespace {

enum Slot { kR, kL0, kX0, kMass, kStiffness, kDamping, kOffset, kNumSlots };

struct RlSpringSystem {
  static constexpr size_t kStates = 3, kOutputs = 3;  // (i, x, ẋ); (u, i, y)
  template <typename T>
  struct Bound {
    std::vector<T> p;
    T dL(const T& x) const {
      const T s = 1.0 + x / p[kX0];
      return -p[kL0] / (p[kX0] * s * s);
    }
    void Initial(double, T* s) const { s[0] = s[1] = s[2] = T(0.0); }
    void Rhs(double, const T& u, const T* s, T* ds) const {
      const T L = p[kL0] / (1.0 + s[1] / p[kX0]), dl = dL(s[1]);
      ds[0] = (u - p[kR] * s[0] - dl * s[2] * s[0]) / L;
      ds[1] = s[2];
      ds[2] = (-p[kStiffness] * s[1] - p[kDamping] * s[2] + 0.5 * s[0] * s[0] * dl) / p[kMass];
    }
    void Outputs(double, const T& u, const T* s, T* y) const {
      y[0] = u;
      y[1] = s[0];
      y[2] = s[1] + p[kOffset];
    }
  };
  template <typename T>
  Bound<T> At(const std::vector<T>& p) const { return {p}; }
};

const RigDescription& Describe() {
  static const RigDescription d = [] {
    RigDescription r;
    r.system = "rl_spring";
    r.input = "u";
    r.input_unit = "V";
    r.input_required = true;
    r.outputs = {{"u", "V", false}, {"i", "A", true}, {"y", "m", true}};
    r.states = {{"i", "A", 1, -1}, {"x", "m", 2, -1}, {"xdot", "m/s", -1, 2}};
    r.parameters_help = "R,L0,x0,m,k,c,y_offset";
    r.rtol = 1e-8;
    return r;
  }();
  return d;
}

class RlSpringRig final : public Rig {
 public:
  explicit RlSpringRig(const std::string& path) : file_(path) {
    TomlSection root = ParseModelFile(path, "rl_spring");
    TomlSection s = root.Section("parameters");
    for (const ParameterSlot& slot : Parameters())
      values_[static_cast<size_t>(slot.slot)] =
          slot.coordinate == FitCoordinate::kLog ? s.Positive(slot.name) : s.Number(slot.name);
    s.Finish();
    // Test hook: above this R, CVODE gets one step between outputs and so fails for real
    // (CV_TOO_MUCH_WORK), a stand-in for a region of parameters where a model cannot be integrated.
    step_budget_above_R_ = root.OptionalPositive("step_budget_above_R");
    root.Finish();
  }
  const RigDescription& Description() const override { return Describe(); }
  const std::string& ModelFile() const override { return file_; }
  std::vector<ParameterSlot> Parameters() const override {
    return {{kR, "R", "Ohm"},     {kL0, "L0", "H"},     {kX0, "x0", "m"},
            {kMass, "m", "kg"},   {kStiffness, "k", "N/m"},
            {kDamping, "c", "N s/m", FitCoordinate::kLog, std::pair(1e-3, 10.0)},
            {kOffset, "y_offset", "m", FitCoordinate::kLinear}};
  }
  double Value(int slot) const override { return values_[static_cast<size_t>(slot)]; }
  void SetOption(const std::string& name, const std::vector<double>&) override {
    throw std::logic_error("rl_spring has no option " + name);
  }
  void Prepare(std::vector<TraceData>&, double rtol, std::vector<std::string>*) override {
    rtol_ = rtol;
  }
  void SetRtol(double rtol) override { rtol_ = rtol; }
  std::string CheckValues(const FreeParameters& p) const override {
    const std::vector<double> v = With(p);
    for (int s = kR; s < kOffset; ++s)
      if (!(v[static_cast<size_t>(s)] > 0.0)) return Parameters()[static_cast<size_t>(s)].name + " must be > 0";
    return "";
  }
  OutputRun Simulate(const TraceData& trace, const FreeParameters& p,
                     const std::vector<double>& times, bool sensitivities) const override {
    SensitivityRequest request;
    request.parameters = With(p);
    for (size_t j = 0; j < p.slots.size(); ++j) {
      request.free_slots.push_back(p.slots[j].slot);
      request.free_scale.push_back(ParameterScale(p.slots[j].coordinate, p.values[j]));
    }
    const Waveform& u = *trace.input;
    request.input = [&u](double t) { return u.Evaluate(t); };
    request.input_rate = [&u](double t) { return u.Slope(t); };
    request.ode.rtol = rtol_;
    request.ode.atol = {rtol_ * 1e-1, rtol_ * 1e-4, rtol_ * 1e-3};  // A, m, m/s
    if (step_budget_above_R_ && request.parameters[kR] > *step_budget_above_R_)
      request.ode.max_steps_between_outputs = 1;
    request.sensitivities = sensitivities;
    request.initial = p.initial;
    return IntegrateWithSensitivities<kNumSlots + RlSpringSystem::kStates>(RlSpringSystem{}, request, times);
  }
  std::vector<double> InitialState(const TraceData&) const override { return {0.0, 0.0, 0.0}; }
  std::vector<std::pair<double, double>> StateRanges(const TraceData&) const override {
    return {{-10.0, 10.0}, {-0.05, 0.05}, {-1.0, 1.0}};  // A, m, m/s
  }
  std::string FormatModel(const FreeParameters& p, const std::vector<std::string>& header) const override {
    std::string text;
    for (const std::string& line : header) text += "# " + line + "\n";
    text += "system = \"rl_spring\"\n[parameters]\n";
    const std::vector<double> v = With(p);
    char line[64];
    for (const ParameterSlot& s : Parameters()) {
      std::snprintf(line, sizeof line, " = %.17g\n", v[static_cast<size_t>(s.slot)]);
      text += s.name + line;
    }
    return text;
  }

 private:
  std::vector<double> With(const FreeParameters& p) const {
    std::vector<double> v(values_.begin(), values_.end());
    for (size_t j = 0; j < p.slots.size(); ++j) v[static_cast<size_t>(p.slots[j].slot)] = p.values[j];
    return v;
  }
  std::string file_;
  std::array<double, kNumSlots> values_{};
  double rtol_ = 1e-8;
  std::optional<double> step_budget_above_R_;
};

}  // namespace

// The one registration line.
const bool kRlSpringRegistered =
    RegisterRig({Describe(), [](const std::string& path) { return std::make_unique<RlSpringRig>(path); }});

}  // namespace maglev::testing
