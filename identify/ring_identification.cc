// The trace identification's Ceres problem: one residual block per trace, whose cost
// function runs the sensitivity-augmented simulation of ring_sensitivity.h.
#include "identify/ring_identification.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "common/errors.h"
#include "identify/missing_channels.h"
#include "identify/parameter_bounds.h"
#include "identify/ring_sensitivity.h"
#include "identify/signal_smoothing.h"
#include "identify/trace_least_squares.h"
#include "identify/uncertainty.h"
#include "ring/ring_dynamics.h"

namespace maglev::identify {
namespace {

// The model for one trace at parameter values p_free: its supply is the trace's measured v,
// or a sinusoid at the trace's V_rms.
RingModel TraceModel(const RingModel& base, const RingTraceData& trace,
                     const std::vector<int>& slots, const double* p_free) {
  RingModel m = base;
  for (size_t j = 0; j < slots.size(); ++j) m.parameters[static_cast<size_t>(slots[j])] = p_free[j];
  m.supply.measured = trace.v;
  if (!trace.v) m.supply.V_rms = *trace.V_rms;
  return m;
}

// One trace's residuals (x_c(t_k) − y_k)/σ_c, robustified, and their Jacobian from the
// sensitivities. Every evaluation integrates the sensitivities and caches the result: Ceres
// evaluates a trial point without the Jacobian and, once the step is accepted, asks for it
// at the same point (as do Problem::Evaluate and ceres::Covariance at the optimum), so the
// cache saves a whole forward solve per iteration at the price of a costlier rejected step.
class TraceCost final : public ceres::CostFunction {
 public:
  TraceCost(const RingModel& base, const RingTraceData& trace, const std::vector<int>& slots,
            const RobustResidual& robust, const OdeOptions& ode)
      : base_(base),
        trace_(trace),
        slots_(slots),
        robust_(robust),
        schedule_(MakeSchedule(trace.t, trace.channels)) {
    ode_.ode = ode;
    set_num_residuals(static_cast<int>(schedule_.residuals));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(slots.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const size_t P = slots_.size(), N = schedule_.residuals;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    std::lock_guard<std::mutex> lock(cache_.mutex);
    if (!cache_.valid || !std::equal(cache_.theta.begin(), cache_.theta.end(), parameters[0])) {
      cache_.theta.assign(parameters[0], parameters[0] + P);
      cache_.valid = Compute(parameters[0]);
    }
    if (!cache_.valid) return false;
    std::copy(cache_.residuals.begin(), cache_.residuals.end(), residuals);
    if (want_jacobian) std::copy(cache_.jacobian.begin(), cache_.jacobian.begin() + static_cast<std::ptrdiff_t>(N * P), jacobians[0]);
    return true;
  }

 private:
  bool Compute(const double* theta) const {
    const size_t P = slots_.size();
    std::vector<double> p(P);
    for (size_t j = 0; j < P; ++j) p[j] = std::exp(theta[j]);
    const RingModel model = TraceModel(base_, trace_, slots_, p.data());
    if (!CheckRingModel(model).empty()) return false;  // outside the physical region
    RingSensitivityResult sim;
    try {
      sim = SimulateRingSensitivities(model, slots_, schedule_.times, ode_);
    } catch (const SolverError&) {
      return false;  // Ceres shrinks the step
    }
    cache_.residuals.resize(schedule_.residuals);
    cache_.jacobian.resize(schedule_.residuals * P);
    size_t row = 0;
    for (size_t c = 0; c < trace_.channels.size(); ++c) {
      const MeasuredChannel& ch = trace_.channels[c];
      const size_t state = static_cast<size_t>(ch.info.state);
      for (size_t k = 0; k < ch.values.size(); ++k, ++row) {
        const size_t at = schedule_.index[c][k];
        const double r = (sim.states[kRingStates * at + state] - ch.values[k]) / ch.sigma;
        double slope = 1.0;
        cache_.residuals[row] = robust_.Apply(r, &slope);
        const double* s = &sim.sensitivities[(kRingStates * at + state) * P];
        for (size_t j = 0; j < P; ++j) cache_.jacobian[row * P + j] = slope * s[j] / ch.sigma;
      }
    }
    return true;
  }

  struct Cache {
    std::mutex mutex;
    bool valid = false;
    std::vector<double> theta, residuals, jacobian;
  };

  const RingModel& base_;
  const RingTraceData& trace_;
  const std::vector<int>& slots_;
  const RobustResidual& robust_;
  TraceSchedule schedule_;
  RingSensitivityOptions ode_;  // sensitivities on
  mutable Cache cache_;
};

struct FreeParameter {
  ParameterInfo info;
  double start = 0.0, lower = 0.0, upper = 0.0;
};

std::vector<FreeParameter> ResolveFree(const RingModel& model, const RingIdentifyOptions& o) {
  const std::vector<ParameterInfo> all = RingParameterInfo(model.mutual_inductance.kind);
  auto list = [&] {
    std::string s;
    for (const ParameterInfo& i : all) s += (s.empty() ? "" : ", ") + i.name;
    return s;
  };
  if (o.free.empty()) throw InputError("--free: name at least one parameter to fit (" + list() + ")");
  std::vector<FreeParameter> out;
  std::set<std::string> seen;
  for (const std::string& name : o.free) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const ParameterInfo& i) { return i.name == name; });
    if (it == all.end())
      throw InputError("--free: unknown parameter '" + name + "' for this model (M(z) " +
                       MzKindName(model.mutual_inductance.kind) + "); known: " + list());
    if (!seen.insert(name).second) throw InputError("--free: '" + name + "' is given twice");
    const double start = model.parameters[static_cast<size_t>(it->slot)];
    const ParameterBox box = FreeParameterBox(name, start, o.bounds, model.file);
    out.push_back(FreeParameter{*it, start, box.lower, box.upper});
  }
  RequireBoundsOnFreeParameters(o.bounds, seen);
  return out;
}

void AssignNoise(std::vector<RingTraceData>& traces, const RingIdentifyOptions& o,
                 std::vector<std::string>* notes) {
  for (const auto& [name, sd] : o.noise) {
    const bool known = std::any_of(RingChannels().begin(), RingChannels().end(),
                                   [&](const RingChannelInfo& c) { return name == c.name; });
    if (!known)
      throw InputError("--noise: the thomson_ring model has no channel '" + name +
                       "' (its channels: i1, i2, z)");
    if (!(sd > 0.0)) throw InputError("--noise " + name + ": the standard deviation must be > 0");
  }
  for (RingTraceData& trace : traces)
    for (MeasuredChannel& ch : trace.channels)
      if (auto note = AssignChannelNoise(ch, o.noise, trace.file)) notes->push_back(*note);
}

// Smooths each trace's measured v (signal_smoothing.h) and reports what was done.
void SmoothSupply(std::vector<RingTraceData>& traces, double supply_f, double harmonic,
                  std::vector<std::string>* notes) {
  if (!(harmonic > 0.0)) return;
  for (RingTraceData& trace : traces) {
    if (!trace.v) continue;
    const std::vector<double>& t = trace.v->t;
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
      notes->push_back(os.str());
      continue;
    }
    auto w = std::make_shared<Waveform>(*trace.v);
    const double lambda = WhittakerLambda(cutoff, rate);
    w->v = WhittakerSmooth(w->v, lambda);
    w->FitCubicSpline();
    os << trace.file << ": v (noise ~" << EstimateNoise(trace.v->v) << " V from 4th differences) "
       << "smoothed zero-phase with cutoff " << cutoff << " Hz; gain error at " << supply_f
       << " Hz " << 1.0 - WhittakerGain(lambda, supply_f, rate) << ", at " << 3 * supply_f
       << " Hz " << 1.0 - WhittakerGain(lambda, 3 * supply_f, rate);
    notes->push_back(os.str());
    trace.v = w;
  }
}

struct Setup {
  const RingModel& model;
  const std::vector<RingTraceData>& traces;
  const std::vector<int>& slots;
  const std::vector<FreeParameter>& free;
  const RobustResidual& robust;
  const OdeOptions& ode;

  // The problem over θ (log p) with one residual block per trace, and the bounds.
  std::unique_ptr<ceres::Problem> Build(double* theta) const {
    auto problem = std::make_unique<ceres::Problem>();
    for (const RingTraceData& trace : traces)
      problem->AddResidualBlock(new TraceCost(model, trace, slots, robust, ode), nullptr, theta);
    for (size_t j = 0; j < free.size(); ++j) {
      problem->SetParameterLowerBound(theta, static_cast<int>(j), std::log(free[j].lower));
      problem->SetParameterUpperBound(theta, static_cast<int>(j), std::log(free[j].upper));
    }
    return problem;
  }
};

}  // namespace

std::string RingIdentifyOptions::Validate() const {
  if (std::string why = LeastSquaresOptions::Validate(); !why.empty()) return why;
  return ode.Validate(kRingStates);
}

RingIdentifyResult IdentifyRing(const RingModel& model, std::vector<RingTraceData> traces,
                                const RingIdentifyOptions& options,
                                Progress* progress) {
  const auto t_begin = std::chrono::steady_clock::now();
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  if (traces.empty()) throw InputError("give at least one --trace");
  const std::vector<FreeParameter> free = ResolveFree(model, options);
  std::vector<int> slots;
  for (const FreeParameter& f : free) slots.push_back(f.info.slot);
  const size_t P = free.size();
  RingIdentifyResult result;
  FitReport& report = result.report;
  for (const RingTraceData& trace : traces) {
    if (!trace.v && !trace.V_rms)
      throw InputError(trace.file + ": the trace has no supply column 'v'; give its V_rms "
                       "(--V-rms-per-trace)");
    report.notes.insert(report.notes.end(), trace.notes.begin(), trace.notes.end());
  }
  AssignNoise(traces, options, &report.notes);
  size_t residuals = 0;
  for (const RingTraceData& trace : traces)
    for (const MeasuredChannel& ch : trace.channels) residuals += ch.values.size();
  if (residuals <= P)
    throw InputError("the traces hold " + std::to_string(residuals) + " samples, too few for " +
                     std::to_string(P) + " free parameters");

  SmoothSupply(traces, model.supply.f, options.v_cutoff_harmonic, &report.notes);

  // Absolute tolerances: rtol × each state's peak in a forward run at the start.
  RingIdentifyOptions tuned = options;
  {
    double peak[kRingStates] = {0.0, 0.0, 0.0, 0.0};
    RingSensitivityOptions forward;
    forward.ode = options.ode;
    forward.ode.atol = {options.ode.rtol * 1e-3};
    forward.sensitivities = false;
    std::vector<double> p0;
    for (const FreeParameter& f : free) p0.push_back(f.start);
    for (const RingTraceData& trace : traces) {
      RingSensitivityResult sim;
      try {
        sim = SimulateRingSensitivities(TraceModel(model, trace, slots, p0.data()), slots, trace.t, forward);
      } catch (const SolverError& e) {
        throw SolverError("the model cannot be simulated at its starting values (" + model.file +
                          ") for " + trace.file + ": " + e.what());
      }
      for (size_t k = 0; k < sim.states.size(); ++k)
        peak[k % kRingStates] = std::max(peak[k % kRingStates], std::fabs(sim.states[k]));
    }
    const double floors[kRingStates] = {1e-3, 1e-3, 1e-4, 1e-3};  // A, A, m, m/s
    tuned.ode.atol.clear();
    for (int i = 0; i < kRingStates; ++i) tuned.ode.atol.push_back(options.ode.rtol * std::max(peak[i], floors[i]));
  }

  const RobustResidual robust(options.loss, options.loss_scale);
  const Setup setup{model, traces, slots, free, robust, tuned.ode};
  std::vector<LogBox> boxes;
  for (const FreeParameter& f : free) boxes.push_back({f.start, f.lower, f.upper});
  MultiStartResult search = SolveFromStarts(
      [&setup](double* theta) { return setup.Build(theta); }, boxes, options,
      std::min(options.threads, static_cast<int>(traces.size())),
      "the model cannot be simulated at its starting values (" + model.file + "): " +
          CheckRingModel(model),
      &report, progress);
  report.starts = search.starts;
  const StartOutcome& won = report.starts[search.best];
  result.fitted = model;
  for (size_t j = 0; j < P; ++j) {
    result.fitted.parameters[static_cast<size_t>(slots[j])] = won.final[j];
    report.parameters.push_back({free[j].info.name, free[j].info.unit, won.final[j], free[j].start,
                                 std::nullopt, false, true});
  }
  for (const ParameterInfo& info : RingParameterInfo(model.mutual_inductance.kind)) {
    if (std::find(slots.begin(), slots.end(), info.slot) != slots.end()) continue;
    const double v = model.parameters[static_cast<size_t>(info.slot)];
    report.parameters.push_back({info.name, info.unit, v, v, std::nullopt, true, true});
  }

  // The fitted model at every row of every trace, with sensitivities for the unmeasured
  // channels' identifiability check; per-channel statistics.
  MissingChannelCheck check(P, UnmeasuredChannels(traces, RingChannels()));
  RingSensitivityOptions so;
  so.ode = tuned.ode;
  so.sensitivities = check.Needed();
  std::vector<RingSensitivityResult> finals(traces.size());
  {
    std::atomic<size_t> next_trace{0};
    auto simulate = [&] {
      for (size_t k = next_trace++; k < traces.size(); k = next_trace++)
        finals[k] = SimulateRingSensitivities(TraceModel(model, traces[k], slots, won.final.data()),
                                              slots, traces[k].t, so);
    };
    std::vector<std::thread> helpers;
    for (int w = 1; w < std::min(options.threads, static_cast<int>(traces.size())); ++w) helpers.emplace_back(simulate);
    simulate();
    for (std::thread& th : helpers) th.join();
  }
  for (size_t tk = 0; tk < traces.size(); ++tk) {
    const RingTraceData& trace = traces[tk];
    const RingModel m = TraceModel(model, trace, slots, won.final.data());
    const RingSensitivityResult& sim = finals[tk];
    RingTrace fitted;
    fitted.t = trace.t;
    for (size_t r = 0; r < trace.t.size(); ++r) {
      const double* x = &sim.states[kRingStates * r];
      fitted.v.push_back(m.supply.Voltage(trace.t[r]));
      fitted.i1.push_back(x[kI1]);
      fitted.i2.push_back(x[kI2]);
      fitted.z.push_back(x[kZ]);
      fitted.zdot.push_back(x[kZdot]);
    }
    for (const MeasuredChannel& ch : trace.channels) {
      auto at = [&](size_t k) { return kRingStates * ch.rows[k] + static_cast<size_t>(ch.info.state); };
      report.channels.push_back(
          ChannelFitStatistics(trace.file, ch, [&](size_t k) { return sim.states[at(k)]; }));
      check.AddMeasured(ch.values.size(), ch.sigma,
                        [&](size_t k) { return &sim.sensitivities[at(k) * P]; });
    }
    for (size_t c = 0; c < check.missing().size(); ++c) {
      const size_t state = static_cast<size_t>(check.missing()[c].state);
      auto at = [&](size_t r) { return kRingStates * r + state; };
      check.AddMissing(c, trace.t.size(), [&](size_t r) { return sim.states[at(r)]; },
                       [&](size_t r) { return &sim.sensitivities[at(r) * P]; });
    }
    result.fitted_traces.push_back(std::move(fitted));
  }

  // Which unmeasured channel would resolve the null directions (a simulated check).
  const UncertaintyOptions uopt;
  const std::vector<std::string> resolving = check.Resolving(uopt.rank_tolerance);
  const RemedyFn remedy = [&](const std::vector<int>& involved) {
    std::string text = FixAtMeasuredValue(report, involved) + check.Remedy(resolving);
    if (traces.size() < 2) text += "; or add a trace at another supply voltage";
    return text;
  };
  ComputeUncertainty(search.problem.get(), search.theta.data(), std::vector<bool>(P, true), remedy,
                     uopt, &report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return result;
}

}  // namespace maglev::identify
