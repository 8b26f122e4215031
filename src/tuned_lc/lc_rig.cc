#include "tuned_lc/lc_rig.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <sstream>

#include "common/errors.h"
#include "sim/forward_sensitivity.h"
#include "tuned_lc/dynamics.h"

namespace maglev {
namespace {

enum LcOutput { kOutE, kOutI, kOutX, kNumOutputs };

// The tuned-LC rig for IntegrateWithSensitivities: states y = (q, lambda, x, dx/dt).
struct LcSystem {
  static constexpr size_t kStates = 4, kOutputs = kNumOutputs;
  const TunedLcParameters& params;  // the non-slot values: E, f, x_e, g, restoring
  double gap_offset;

  template <typename T>
  struct Bound {
    TunedLcDynamics<T> d;
    TunedLcOrbit<T> orbit;
    double gap;
    void Initial(double t0, T* y) const { TunedLcOrbitState(d, orbit, t0, T(gap), y); }
    void Rhs(double, const T& u, const T* y, T* yd) const { TunedLcRhs(d, orbit.x_0, u, y, yd); }
    void Outputs(double t, const T& u, const T* y, T* out) const {
      if (!(y[2] > 0.0))
        throw SolverError("tuned-LC model: the gap closed (x <= 0) at t = " + std::to_string(t) + " s");
      out[kOutE] = u;
      out[kOutI] = TunedLcCurrent(d, y);  // i = lambda / L(x)
      out[kOutX] = y[2];
    }
  };
  template <typename T>
  Bound<T> At(const std::vector<T>& p) const {
    Bound<T> b{MakeTunedLcDynamics<T>(params), {}, params.x_e + gap_offset};
    for (size_t s = 0; s < kNumLcSlots; ++s) b.d.p[s] = p[s];
    b.orbit = TunedLcEquilibriumOrbit(b.d);
    return b;
  }
};

TunedLcParameters WithFree(const TunedLcParameters& base, const FreeParameters& p) {
  TunedLcParameters out = base;
  for (size_t j = 0; j < p.slots.size(); ++j) TunedLcSlotValue(out, p.slots[j].slot) = p.values[j];
  return out;
}

const RigDescription& Describe() {
  static const RigDescription d = [] {
    RigDescription r;
    r.system = "tuned_lc";
    r.input = "e";
    r.input_unit = "V";
    r.input_required = true;
    // Ranges (OutputInfo::range): a supply of tens of volts, a coil current of amps and an air
    // gap of millimetres, each bound far above and under 1/1000 of the next smaller unit's value.
    r.outputs = {{"e", "V", false, {-2000.0, 2000.0}}, {"i", "A", true, {-200.0, 200.0}},
                 {"x", "m", true, {-0.1, 0.1}}};
    r.states = {{"q", "C", -1, -1}, {"lambda", "Wb", -1, -1}, {"x", "m", kOutX, -1}, {"xdot", "m/s", -1, kOutX}};
    r.options = {{"gap-offset", "m",
                  "initial gap x - x_e at the trace's first row, m (default 1e-6, as\n"
                  "simulate); the circuit starts on its equilibrium orbit", false, -1.0, 1.0}};
    r.parameters_help = "R,C,L_inf,k1,k2,m,K_s";
    r.rtol = 1e-8;
    // Tighter than the ring's: an LC fit is cheap.
    r.function_tolerance = 1e-8;
    r.parameter_tolerance = 1e-10;
    r.gradient_tolerance = 1e-12;
    return r;
  }();
  return d;
}

}  // namespace

RigEntry TunedLcRigEntry() {
  return {Describe(), [](const std::string& path) -> std::unique_ptr<Rig> {
            return std::make_unique<TunedLcRig>(LoadTunedLcModel(path));
          }};
}

TunedLcRig::TunedLcRig(TunedLcModel model) : model_(std::move(model)) {}

const RigDescription& TunedLcRig::Description() const { return Describe(); }

std::vector<ParameterSlot> TunedLcRig::Parameters() const {
  std::vector<ParameterSlot> out;
  for (const TunedLcSlotInfo& i : kTunedLcSlots)
    if (i.slot != kLcKs || model_.nominal.restoring == TunedLcRestoring::kSpring)
      out.push_back({i.slot, i.name, i.unit, FitCoordinate::kLog});
  return out;
}

double TunedLcRig::Value(int slot) const { return TunedLcSlotValue(model_.nominal, slot); }

void TunedLcRig::SetOption(const std::string& name, const std::vector<double>& values) {
  if (name != "gap-offset" || values.size() != 1)
    throw std::logic_error("TunedLcRig::SetOption: " + name);
  if (!std::isfinite(values[0])) throw InputError("--gap-offset: the initial gap offset must be finite");
  gap_offset_ = values[0];
}

void TunedLcRig::SetRtol(double rtol) { rtol_ = rtol; }  // atol scales with it in Simulate

void TunedLcRig::Prepare(std::vector<TraceData>& traces, double rtol,
                         std::vector<std::string>* /*notes*/) {
  rtol_ = rtol;
  const double f = model_.nominal.f, period = 1.0 / f;
  for (const TraceData& trace : traces) {
    double widest = 0.0;
    for (size_t k = 1; k < trace.input->t.size(); ++k)
      widest = std::max(widest, trace.input->t[k] - trace.input->t[k - 1]);
    if (widest > period / 10.0 * (1.0 + 1e-9)) {
      std::ostringstream os;
      os << trace.file << ": the supply e has a gap of " << widest << " s between samples; it "
         << "must resolve the " << f << " Hz carrier with at least 10 samples per "
         << "period (spacing <= " << period / 10.0 << " s)";
      throw InputError(os.str());
    }
    if (trace.input->t.size() < 4)
      throw InputError(trace.file + ": the supply e has fewer than 4 samples");
    const bool known = std::any_of(supplies_.begin(), supplies_.end(),
                                   [&](const auto& s) { return s.first == trace.input; });
    if (!known)
      supplies_.emplace_back(trace.input,
                             CarrierInterpolant(trace.input->t, trace.input->v, 2.0 * M_PI * f));
  }
}

std::string TunedLcRig::CheckValues(const FreeParameters& p) const {
  return WithFree(model_.nominal, p).Check();
}

OutputRun TunedLcRig::Simulate(const TraceData& trace, const FreeParameters& p,
                               const std::vector<double>& times, bool sensitivities) const {
  for (const auto& [input, e] : supplies_)
    if (input == trace.input)
      return SimulateDriven([&e = e](double t) { return e(t); }, p, times, sensitivities);
  throw std::logic_error("TunedLcRig::Simulate: the trace " + trace.file + " was not prepared");
}

OutputRun TunedLcRig::SimulateDriven(const std::function<double(double)>& supply,
                                     const FreeParameters& p, const std::vector<double>& times,
                                     bool sensitivities) const {
  const TunedLcParameters params = WithFree(model_.nominal, p);
  SensitivityRequest request;
  for (int s = 0; s < kNumLcSlots; ++s) request.parameters.push_back(TunedLcSlotValue(params, s));
  for (size_t j = 0; j < p.slots.size(); ++j) {
    request.free_slots.push_back(p.slots[j].slot);
    request.free_scale.push_back(ParameterScale(p.slots[j].coordinate, p.values[j]));
  }
  request.initial = p.initial;
  request.input = supply;
  request.sensitivities = sensitivities;
  // Adams; each state's (and its sensitivities') atol is rtol times its scale on the orbit:
  // charge (|A_e| + |B_e|)/w, flux L_e (|A_e| + |B_e|), gap x_e, velocity x_e · 1/s.
  const TunedLcDynamics<double> d = MakeTunedLcDynamics<double>(params);
  const TunedLcOrbit<double> orbit = TunedLcEquilibriumOrbit(d);
  const double amplitude = std::fabs(orbit.A_e) + std::fabs(orbit.B_e);
  request.ode.method = OdeMethod::kAdams;
  request.ode.rtol = rtol_;
  request.ode.atol = {rtol_ * amplitude / d.omega, rtol_ * orbit.L_e * amplitude, rtol_ * d.x_e,
                      rtol_ * d.x_e};
  request.ode.max_step = 2.0 * M_PI / (20.0 * d.omega);  // as SimulateTunedLc
  const LcSystem system{params, gap_offset_};
  if (p.initial.empty()) return IntegrateWithSensitivities<kNumLcSlots>(system, request, times);
  return IntegrateWithSensitivities<kNumLcSlots + LcSystem::kStates>(system, request, times);
}

std::vector<double> TunedLcRig::InitialState(const TraceData& trace) const {
  std::vector<double> y(LcSystem::kStates);
  std::vector<double> slots;
  for (int s = 0; s < kNumLcSlots; ++s) slots.push_back(TunedLcSlotValue(model_.nominal, s));
  LcSystem{model_.nominal, gap_offset_}.At(slots).Initial(trace.t.front(), y.data());
  return y;
}

std::vector<std::pair<double, double>> TunedLcRig::StateRanges(const TraceData&) const {
  // Charge and flux within 10× their amplitude on the equilibrium orbit; the gap open and
  // below 10 x_e; the speed below 1000 x_e per second.
  const TunedLcDynamics<double> d = MakeTunedLcDynamics<double>(model_.nominal);
  const TunedLcOrbit<double> orbit = TunedLcEquilibriumOrbit(d);
  const double amplitude = std::fabs(orbit.A_e) + std::fabs(orbit.B_e), x_e = d.x_e;
  return {{-10.0 * amplitude / d.omega, 10.0 * amplitude / d.omega},
          {-10.0 * orbit.L_e * amplitude, 10.0 * orbit.L_e * amplitude},
          {0.01 * x_e, 10.0 * x_e},
          {-1000.0 * x_e, 1000.0 * x_e}};
}

TunedLcModel TunedLcRig::Fitted(const FreeParameters& p) const {
  TunedLcModel fitted = model_;
  fitted.nominal = WithFree(model_.nominal, p);
  for (TunedLcRobustSet& set : fitted.robust_sets) {
    for (size_t j = 0; j < p.slots.size(); ++j) {
      const int slot = p.slots[j].slot;
      double& v = TunedLcSlotValue(set.parameters, slot);
      const double before = TunedLcSlotValue(model_.nominal, slot);
      if (slot == kLcK1 || slot == kLcLinf)
        v = before != 0.0 ? v / before * p.values[j] : p.values[j];
      else if (v == before)
        v = p.values[j];
    }
  }
  return fitted;
}

std::string TunedLcRig::FormatModel(const FreeParameters& p,
                                    const std::vector<std::string>& header) const {
  return FormatTunedLcModel(Fitted(p), header);
}

std::string TunedLcRig::ExtraRemedy(size_t) const {
  return "; or record a longer trace with a larger gap excursion (--gap-offset) so that the "
         "body's motion carries more information";
}

std::string TunedLcRig::NoiseCaveat() const {
  return " (includes the carrier's own 4th differences, ~(w dt)^4/sqrt(70) of its amplitude;"
         " give --noise when the carrier is not finely sampled)";
}

}  // namespace maglev
