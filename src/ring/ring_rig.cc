#include "ring/ring_rig.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "ring/ring_dynamics.h"
#include "ring/ring_sensitivity.h"
#include "signal/noise_estimate.h"
#include "signal/whittaker_smoother.h"

namespace maglev {
namespace {

const RigDescription& Describe() {
  static const RigDescription d = [] {
    RigDescription r;
    r.system = "thomson_ring";
    r.input = "v";
    r.input_unit = "V";
    // Ranges (OutputInfo::range): a 120 V rms supply peaks at 170 V, the coil carries ~11 A,
    // the ring ~100 A (i1 M/l2), and it jumps ~0.2 m at ~2 m/s: each bound far above, and
    // under 1/1000 of the value of a channel written in the next smaller unit (mV, mA, mm).
    r.outputs = {{"v", "V", false, {-2000.0, 2000.0}}, {"i1", "A", true, {-200.0, 200.0}},
                 {"i2", "A", true, {-5000.0, 5000.0}}, {"z", "m", true, {-2.0, 2.0}},
                 {"zdot", "m/s", false, {-100.0, 100.0}}};
    r.states = {{"i1", "A", kOutI1, -1}, {"i2", "A", kOutI2, -1}, {"z", "m", kOutZ, -1}, {"zdot", "m/s", -1, kOutZ}};
    r.options = {
        {"V-rms-per-trace", "V",
         "supply V_rms of each trace, V, for traces without a v column (one per --trace)", true,
         0.0, 1e5},
        {"v-smoothing", "",
         "cutoff of the zero-phase smoother of the measured v, as a multiple of the supply\n"
         "frequency (0: drive the model with the raw samples; default 10)", false, 0.0, 1e4}};
    r.parameters_help =
        "R1,l1,R2,l2,m,beta, and alpha1,alpha2,beta1,beta2 (exponential M) or gamma,delta\n"
        "    (semi_empirical M)";
    // DOP853, the sensitivities outside its error test (ring_sensitivity.h): at 1e-9 its optimum
    // lies within 0.003 of the best cost on the bench and the lab-like traces; at 1e-8 0.024
    // above it on the lab-like ones (a 100 kHz supply), at 1e-6 0.35 (bench/README.md).
    r.rtol = 1e-9;
    // DOP853 carries S outside its error test and f is computed alike with and without S
    // (ring_sensitivity.cc; test RingSensitivityDop853.TheForwardRunIsBitForBit...).
    r.forward_run_is_exact = true;
    return r;
  }();
  return d;
}

// InputError unless the measured v has at least 10 samples per supply period (median interval):
// a coarser v cannot drive the model, and usually means t is in another unit than s.
void RequireResolvedSupply(const TraceData& trace, double f) {
  const double typical = MedianInterval(trace.input->t);
  if (typical <= 0.1 / f) return;
  std::ostringstream os;
  os << trace.file << ": v is sampled every " << typical << " s, fewer than 10 samples per period of the "
     << f << " Hz supply, so it cannot drive the model; if t is not in seconds, label its header "
     << "(e.g. 't [ms]') or give --columns t=<header>:ms";
  throw InputError(os.str());
}

// Smooths the trace's measured v (whittaker_smoother.h) and says what was done.
std::string SmoothSupply(TraceData& trace, double supply_f, double harmonic) {
  const std::vector<double>& t = trace.input->t;
  const size_t n = t.size();
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  bool uniform = n >= 5;
  for (size_t k = 1; k < n && uniform; ++k) uniform = std::fabs(t[k] - t[k - 1] - dt) < 0.01 * dt;
  const double rate = 1.0 / dt, cutoff = harmonic * supply_f;
  std::ostringstream os;
  os.precision(3);
  if (!uniform || !(cutoff < 0.45 * rate)) {
    os << trace.file << ": v drives the model unsmoothed ("
       << (uniform ? "the cutoff is too close to the Nyquist frequency" : "v is not uniformly sampled")
       << ")";
    return os.str();
  }
  auto w = std::make_shared<Waveform>(*trace.input);
  const double lambda = WhittakerLambda(cutoff, rate);
  w->v = WhittakerSmooth(w->v, lambda);
  w->FitCubicSpline();
  os << trace.file << ": v (noise ~" << EstimateNoise(trace.input->v) << " V from 4th differences) "
     << "smoothed zero-phase with cutoff " << cutoff << " Hz; gain error at " << supply_f
     << " Hz " << 1.0 - WhittakerGain(lambda, supply_f, rate) << ", at " << 3 * supply_f
     << " Hz " << 1.0 - WhittakerGain(lambda, 3 * supply_f, rate);
  trace.input = w;
  return os.str();
}

}  // namespace

RigEntry RingRigEntry() {
  return {Describe(), [](const std::string& path) -> std::unique_ptr<Rig> {
            return std::make_unique<RingRig>(LoadRingModel(path));
          }};
}

RingRig::RingRig(RingModel model) : model_(std::move(model)) {}

const RigDescription& RingRig::Description() const { return Describe(); }

std::vector<ParameterSlot> RingRig::Parameters() const {
  std::vector<ParameterSlot> out;
  for (const ParameterInfo& i : RingParameterInfo(model_.mutual_inductance.kind))
    out.push_back({i.slot, i.name, i.unit, FitCoordinate::kLog});
  return out;
}

double RingRig::Value(int slot) const { return model_.parameters[static_cast<size_t>(slot)]; }

std::string RingRig::Variant() const {
  return std::string("M(z) ") + MzKindName(model_.mutual_inductance.kind);
}

void RingRig::SetOption(const std::string& name, const std::vector<double>& values) {
  if (name == "V-rms-per-trace") {
    for (double v : values)
      if (!(v > 0.0) || !std::isfinite(v)) throw InputError("--V-rms-per-trace: every V_rms must be > 0");
    V_rms_per_trace_ = values;
  } else if (name == "v-smoothing" && values.size() == 1) {
    v_smoothing_ = values[0];
  } else {
    throw std::logic_error("RingRig::SetOption: " + name);
  }
}

void RingRig::Prepare(std::vector<TraceData>& traces, double rtol, std::vector<std::string>* notes) {
  if (!V_rms_per_trace_.empty() && V_rms_per_trace_.size() != traces.size())
    throw InputError("--V-rms-per-trace: give one value per --trace (" +
                     std::to_string(traces.size()) + ")");
  for (size_t k = 0; k < traces.size(); ++k) {
    TraceData& trace = traces[k];
    if (!V_rms_per_trace_.empty()) {
      if (trace.input) notes->push_back(trace.file + ": driven by its measured v; --V-rms-per-trace ignored");
      else trace.settings["V_rms"] = V_rms_per_trace_[k];
    }
    if (!trace.input && !trace.settings.count("V_rms"))
      throw InputError(trace.file + ": the trace has no supply column 'v'. If v was measured in another file "
                       "of the same experiment (a camera beside the DAQ, each on its own clock), read them as one "
                       "trace: --trace daq.csv+" + trace.file + " (docs/file_formats.md); only if the model's "
                       "sine supply drove this trace from its first row (switch-on at t = 0), give its V_rms "
                       "(--V-rms-per-trace)");
    if (trace.input) RequireResolvedSupply(trace, model_.supply.f);
  }
  if (v_smoothing_ > 0.0)
    for (TraceData& trace : traces)
      if (trace.input) notes->push_back(SmoothSupply(trace, model_.supply.f, v_smoothing_));

  // Absolute tolerances: rtol × each state's peak in a forward run at the model's values.
  rtol_ = rtol;
  double peak[kRingStates] = {0.0, 0.0, 0.0, 0.0};
  RingSensitivityOptions forward;
  forward.ode.rtol = rtol;
  forward.ode.atol = {rtol * 1e-3};
  forward.sensitivities = false;
  for (const TraceData& trace : traces) {
    RingSensitivityResult sim;
    try {
      sim = SimulateRingSensitivities(ForTrace(trace, {}), {}, trace.t, forward);
    } catch (const SolverError& e) {
      throw SolverError("the model cannot be simulated at its starting values (" + model_.file +
                        ") for " + trace.file + ": " + e.what());
    }
    for (size_t k = 0; k < trace.t.size(); ++k)
      for (size_t i = 0; i < kRingStates; ++i)
        peak[i] = std::max(peak[i], std::fabs(sim.outputs.Value(k, RingOutputOfState(i))));
  }
  const double floors[kRingStates] = {1e-3, 1e-3, 1e-4, 1e-3};  // A, A, m, m/s
  atol_.clear();
  peak_.clear();
  for (int i = 0; i < kRingStates; ++i) {
    peak_.push_back(std::max(peak[i], floors[i]));
    atol_.push_back(rtol * peak_.back());
  }
}

void RingRig::SetRtol(double rtol) {
  rtol_ = rtol;
  for (size_t i = 0; i < atol_.size(); ++i) atol_[i] = rtol * peak_[i];
}

RingModel RingRig::With(const FreeParameters& p) const {
  RingModel m = model_;
  for (size_t j = 0; j < p.slots.size(); ++j)
    m.parameters[static_cast<size_t>(p.slots[j].slot)] = p.values[j];
  return m;
}

RingModel RingRig::ForTrace(const TraceData& trace, const FreeParameters& p) const {
  RingModel m = With(p);
  m.supply.measured = trace.input;
  if (!trace.input) m.supply.V_rms = trace.settings.at("V_rms");
  return m;
}

std::string RingRig::CheckValues(const FreeParameters& p) const { return CheckRingModel(With(p)); }

OutputRun RingRig::Simulate(const TraceData& trace, const FreeParameters& p,
                            const std::vector<double>& times, bool sensitivities) const {
  if (atol_.empty()) throw std::logic_error("RingRig::Simulate before Prepare");
  const RingModel model = ForTrace(trace, p);
  std::vector<int> slots;
  RingSensitivityOptions options;
  options.ode.rtol = rtol_;
  options.ode.atol = atol_;
  options.sensitivities = sensitivities;
  for (size_t j = 0; j < p.slots.size(); ++j) {
    slots.push_back(p.slots[j].slot);
    options.free_scale.push_back(ParameterScale(p.slots[j].coordinate, p.values[j]));
  }
  options.initial = p.initial;
  return SimulateRingSensitivities(model, slots, times, options).outputs;
}

std::vector<double> RingRig::InitialState(const TraceData&) const { return std::vector<double>(kRingStates, 0.0); }

std::vector<std::pair<double, double>> RingRig::StateRanges(const TraceData&) const {
  if (peak_.empty()) throw std::logic_error("RingRig::StateRanges before Prepare");
  // Currents and speed within 10× their peak in the switch-on runs at the model's values; the
  // height on the coil (0) or within the range of M(z).
  const double z_max = std::min(model_.mutual_inductance.z_max(), 10.0 * std::max(peak_[kZ], 0.01));
  return {{-10.0 * peak_[kI1], 10.0 * peak_[kI1]},
          {-10.0 * peak_[kI2], 10.0 * peak_[kI2]},
          {0.0, z_max},
          {-10.0 * peak_[kZdot], 10.0 * peak_[kZdot]}};
}

std::string RingRig::FormatModel(const FreeParameters& p,
                                 const std::vector<std::string>& header) const {
  return FormatRingModel(With(p), header);
}

std::string RingRig::ExtraRemedy(size_t traces) const {
  return traces < 2 ? "; or add a trace at another supply voltage" : "";
}

}  // namespace maglev
