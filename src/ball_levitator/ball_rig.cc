#include "ball_levitator/ball_rig.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ball_levitator/ball_closed_loop.h"
#include "common/errors.h"

namespace maglev {
namespace {

const RigDescription& Describe() {
  static const RigDescription d = [] {
    RigDescription r;
    r.system = "ball_levitator";
    r.input = "r";
    r.input_unit = "m";
    r.input_required = true;
    r.max_span = 600.0;
    // Ranges (OutputInfo::range): the ball hangs ~6 mm below the magnet, sensor and control
    // voltages are a few volts, the coil current under 1 A: each bound far above, and under
    // 1/1000 of the value of a channel written in the next smaller unit (mm, mV, mA).
    r.outputs = {{"r", "m", false, {-0.5, 0.5}}, {"y", "V", true, {-100.0, 100.0}}, {"u", "V", true, {-100.0, 100.0}},
                 {"i", "A", true, {-100.0, 100.0}}, {"x", "m", true, {-0.5, 0.5}}};
    r.parameters_help =
        "k_F,x0,m,K_a,sensor_gain,sensor_offset,sensor_delay; R,L_inf with a voltage-source amplifier; tau_a, "
        "tau_e and i_sat where the model file gives them (> 0)";
    r.rtol = 1e-7;
    return r;
  }();
  return d;
}

}  // namespace

RigEntry BallRigEntry() {
  return {Describe(), [](const std::string& path) { return std::make_unique<BallRig>(LoadBallModel(path)); }};
}

const RigDescription& BallRig::Description() const { return Describe(); }

std::vector<ParameterSlot> BallRig::Parameters() const {
  auto slot = [&](int s, FitCoordinate c = FitCoordinate::kLog,
                  std::optional<std::pair<double, double>> bounds = std::nullopt) {
    return ParameterSlot(s, BallSlotName(s), BallSlotUnit(s, model_.amplifier), c, bounds);
  };
  std::vector<ParameterSlot> p;
  if (model_.amplifier == BallAmplifier::kVoltage) p = {slot(kBallR), slot(kBallLInf)};  // a current source hides them
  for (const ParameterSlot& s : {slot(kBallForce), slot(kBallX0, FitCoordinate::kLinear, std::pair(0.0, 0.05)),
                                 slot(kBallMass), slot(kBallAmpGain)})
    p.push_back(s);
  if (model_.values[kBallAmpTau] > 0.0) p.push_back(slot(kBallAmpTau));
  if (model_.values[kBallEddyTau] > 0.0) p.push_back(slot(kBallEddyTau));
  if (model_.saturation) p.push_back(slot(kBallSatCurrent));
  const double g = model_.values[kBallSensorGain];
  p.push_back(slot(kBallSensorGain, FitCoordinate::kLinear,
                   g > 0 ? std::pair(0.2 * g, 5.0 * g) : std::pair(5.0 * g, 0.2 * g)));
  p.push_back(slot(kBallSensorOffset, FitCoordinate::kLinear, std::pair(-1.0, 1.0)));  // V
  p.push_back(slot(kBallSensorDelay, FitCoordinate::kLinear, std::pair(0.0, 0.999 * model_.controller.Ts)));
  return p;
}

std::string BallRig::Variant() const {
  std::string v = model_.amplifier == BallAmplifier::kVoltage ? "voltage source" : "current source";
  if (model_.values[kBallEddyTau] > 0.0) v += ", eddy-current lag";
  if (model_.saturation) v += ", saturating iron";
  return v;
}

void BallRig::SetOption(const std::string& name, const std::vector<double>&) {
  throw std::logic_error("ball_levitator has no option " + name);
}

void BallRig::SetRtol(double rtol) { rtol_ = rtol; }

void BallRig::Prepare(std::vector<TraceData>& traces, double rtol, std::vector<std::string>* notes) {
  rtol_ = rtol;
  for (const TraceData& t : traces) {
    // The loop is taken at rest at the first row's reference; a trace that starts mid-motion
    // misfits its first samples.
    const BallOperatingPoint op = OperatingPoint(model_, model_.values, t.input->Evaluate(t.t.front()));
    if (!op.problem.empty()) throw InputError(t.file + ": at its first row, " + op.problem);
  }
  if (notes)
    notes->push_back("ball_levitator: each trace starts with the loop at rest at its first row's reference; "
                     "the controller of " + model_.file + " is taken as known");
}

BallModel BallRig::Fitted(const FreeParameters& p) const {
  BallModel m = model_;
  for (size_t j = 0; j < p.slots.size(); ++j) m.values[static_cast<size_t>(p.slots[j].slot)] = p.values[j];
  return m;
}

std::string BallRig::CheckValues(const FreeParameters& p) const {
  const BallModel m = Fitted(p);
  for (const ParameterSlot& s : Parameters()) {
    const double v = m.values[static_cast<size_t>(s.slot)];
    if (!std::isfinite(v)) return s.name + " is not finite";
    if (s.coordinate == FitCoordinate::kLog && !(v > 0.0)) return s.name + " must be > 0";
  }
  if (m.values[kBallX0] < 0.0) return "x0 must be >= 0";
  if (m.values[kBallSensorGain] == 0.0) return "sensor_gain must not be 0";
  const double d = m.values[kBallSensorDelay];
  if (!(d >= 0.0 && d < m.controller.Ts)) return "sensor_delay must lie in [0, Ts)";
  return "";
}

OutputRun BallRig::Simulate(const TraceData& trace, const FreeParameters& p, const std::vector<double>& times,
                            bool sensitivities) const {
  if (!p.initial.empty()) throw std::logic_error("ball_levitator: no fitted initial state");
  BallLoopRequest request;
  const BallModel m = Fitted(p);
  request.values = m.values;
  for (size_t j = 0; j < p.slots.size(); ++j) {
    request.free_slots.push_back(p.slots[j].slot);
    request.free_scale.push_back(ParameterScale(p.slots[j].coordinate, p.values[j]));
  }
  const Waveform& r = *trace.input;
  request.reference = [&r](double t) { return r.Evaluate(t); };
  request.reference_rate = [&r](double t) { return r.Slope(t); };
  request.rtol = rtol_;
  request.sensitivities = sensitivities;
  return SimulateBallLoop(model_, request, times);
}

std::string BallRig::FormatModel(const FreeParameters& p, const std::vector<std::string>& header) const {
  return FormatBallModel(Fitted(p), header);
}

std::string BallRig::ExtraRemedy(size_t) const {
  return "; weigh the ball (m) and fix it: in closed loop only k_F/m is pinned by the motion; or add a "
         "reference multisine so that the loop moves over a wider band";
}

}  // namespace maglev
