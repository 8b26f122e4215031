// The tuned-LC trace identification's Ceres problem: one residual block per trace, whose cost
// function runs the sensitivity-augmented simulation of lc_sensitivity.h.
#include "identify/lc_identification.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "identify/lc_sensitivity.h"
#include "identify/missing_channels.h"
#include "identify/parameter_bounds.h"
#include "identify/trace_least_squares.h"
#include "identify/uncertainty.h"
#include "io/csv.h"
#include "tuned_lc/dynamics.h"

namespace maglev::identify {

namespace {

const std::vector<RingChannelInfo>& LcChannels() {
  static const std::vector<RingChannelInfo> channels = {{"i", "A", kLcOutI}, {"x", "m", kLcOutX}};
  return channels;
}

TunedLcParameters WithFree(const TunedLcParameters& base, const std::vector<int>& slots,
                           const double* values) {
  TunedLcParameters p = base;
  for (size_t j = 0; j < slots.size(); ++j) TunedLcSlotValue(p, slots[j]) = values[j];
  return p;
}


// One trace's weighted residuals (y_c(t_k) − y_k)/σ_c and their Jacobian from the
// sensitivities, cached per θ (Ceres evaluates an accepted point again with the Jacobian, as
// do Problem::Evaluate and ceres::Covariance at the optimum).
class LcTraceCost final : public ceres::CostFunction {
 public:
  LcTraceCost(const TunedLcParameters& base, const LcTraceData& trace,
              const std::vector<int>& slots, const RobustResidual& robust,
              const LcIdentifyOptions& options)
      : base_(base), trace_(trace), slots_(slots), robust_(robust), options_(options),
        schedule_(MakeSchedule(trace.t, trace.channels)) {
    ode_.rtol = options.rtol;
    set_num_residuals(static_cast<int>(schedule_.residuals));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(slots.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const size_t P = slots_.size();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!valid_ || !std::equal(theta_.begin(), theta_.end(), parameters[0])) {
      theta_.assign(parameters[0], parameters[0] + P);
      valid_ = Compute(parameters[0]);
    }
    if (!valid_) return false;
    std::copy(residuals_.begin(), residuals_.end(), residuals);
    if (jacobians != nullptr && jacobians[0] != nullptr)
      std::copy(jacobian_.begin(), jacobian_.end(), jacobians[0]);
    return true;
  }

 private:
  bool Compute(const double* theta) const {
    const size_t P = slots_.size();
    std::vector<double> p(P);
    for (size_t j = 0; j < P; ++j) p[j] = std::exp(theta[j]);
    const TunedLcParameters model = WithFree(base_, slots_, p.data());
    if (!model.Check().empty()) return false;  // outside the physical region
    LcSensitivityResult sim;
    const Waveform& e = *trace_.e;
    try {
      sim = SimulateLcSensitivities(model, slots_, [&e](double t) { return e.Evaluate(t); },
                                    options_.initial_gap_offset, schedule_.times, ode_);
    } catch (const SolverError&) {
      return false;  // Ceres shrinks the step
    }
    residuals_.resize(schedule_.residuals);
    jacobian_.resize(schedule_.residuals * P);
    size_t row = 0;
    for (size_t c = 0; c < trace_.channels.size(); ++c) {
      const MeasuredChannel& ch = trace_.channels[c];
      const size_t out = static_cast<size_t>(ch.info.state);
      for (size_t k = 0; k < ch.values.size(); ++k, ++row) {
        const size_t at = kNumLcOutputs * schedule_.index[c][k] + out;
        double slope = 1.0;
        residuals_[row] = robust_.Apply((sim.outputs[at] - ch.values[k]) / ch.sigma, &slope);
        for (size_t j = 0; j < P; ++j)
          jacobian_[row * P + j] = slope * sim.sensitivities[at * P + j] / ch.sigma;
      }
    }
    return true;
  }

  const TunedLcParameters& base_;
  const LcTraceData& trace_;
  const std::vector<int>& slots_;
  const RobustResidual& robust_;
  const LcIdentifyOptions& options_;
  TraceSchedule schedule_;
  OdeOptions ode_;
  mutable std::mutex mutex_;
  mutable bool valid_ = false;
  mutable std::vector<double> theta_, residuals_, jacobian_;
};

struct FreeParameter {
  LcParameterInfo info;
  double start = 0.0, lower = 0.0, upper = 0.0;
};

std::vector<FreeParameter> ResolveFree(const TunedLcModel& model, const LcIdentifyOptions& o) {
  const bool spring = model.nominal.restoring == TunedLcRestoring::kSpring;
  std::string known;
  for (const LcParameterInfo& i : kTunedLcSlots)
    if (spring || i.slot != kLcKs) known += (known.empty() ? "" : ", ") + std::string(i.name);
  if (o.free.empty()) throw InputError("--free: name at least one parameter to fit (" + known + ")");
  std::vector<FreeParameter> out;
  std::set<std::string> seen;
  for (const std::string& name : o.free) {
    const auto it = std::find_if(kTunedLcSlots.begin(), kTunedLcSlots.end(),
                                 [&](const LcParameterInfo& i) { return name == i.name; });
    if (it == kTunedLcSlots.end() || (!spring && it->slot == kLcKs))
      throw InputError("--free: unknown parameter '" + name + "' for this tuned_lc model; known: " +
                       known);
    if (!seen.insert(name).second) throw InputError("--free: '" + name + "' is given twice");
    const double value = TunedLcSlotValue(model.nominal, it->slot);
    const ParameterBox box = FreeParameterBox(name, value, o.bounds, model.file);
    out.push_back(FreeParameter{*it, value, box.lower, box.upper});
  }
  RequireBoundsOnFreeParameters(o.bounds, seen);
  return out;
}

void AssignNoise(std::vector<LcTraceData>& traces, const LcIdentifyOptions& o,
                 std::vector<std::string>* notes) {
  for (const auto& [name, sd] : o.noise) {
    if (name != "i" && name != "x")
      throw InputError("--noise: the tuned_lc model has no channel '" + name + "' (its channels: i, x)");
    if (!(sd > 0.0)) throw InputError("--noise " + name + ": the standard deviation must be > 0");
  }
  const std::string caveat =
      " (includes the carrier's own 4th differences, ~(w dt)^4/sqrt(70) of its amplitude;"
      " give --noise when the carrier is not finely sampled)";
  for (LcTraceData& trace : traces)
    for (MeasuredChannel& ch : trace.channels)
      if (auto note = AssignChannelNoise(ch, o.noise, trace.file, caveat)) notes->push_back(*note);
}

}  // namespace

LcTraceData LoadLcTrace(const std::string& path) {
  TraceColumns columns = ReadTraceColumns(
      path, {"tuned_lc", "e", LcChannels(), "thomson_ring", {"v", "i1", "i2", "z"}});
  if (!columns.supply)
    throw InputError(path + ": no column 'e': the tuned_lc identification is driven by the "
                     "measured supply voltage e = E(t) sin(wt)");
  LcTraceData trace;
  trace.file = path;
  trace.t = std::move(columns.t);
  trace.channels = std::move(columns.channels);
  trace.e = std::move(columns.supply);
  trace.notes = std::move(columns.notes);
  return trace;
}

std::string LcIdentifyOptions::Validate() const {
  if (std::string why = LeastSquaresOptions::Validate(); !why.empty()) return why;
  if (!std::isfinite(initial_gap_offset)) return "the initial gap offset must be finite";
  if (!(rtol > 0.0 && rtol < 1e-3)) return "rtol must be in (0, 1e-3)";
  return "";
}

LcIdentifyResult IdentifyTunedLc(const TunedLcModel& model, std::vector<LcTraceData> traces,
                                 const LcIdentifyOptions& options,
                                 Progress* progress) {
  const auto t_begin = std::chrono::steady_clock::now();
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  if (traces.empty()) throw InputError("give at least one --trace");
  const std::vector<FreeParameter> free = ResolveFree(model, options);
  std::vector<int> slots;
  for (const FreeParameter& f : free) slots.push_back(f.info.slot);
  const size_t P = free.size();
  LcIdentifyResult result;
  FitReport& report = result.report;
  const double period = 1.0 / model.nominal.f;
  for (const LcTraceData& trace : traces) {
    double widest = 0.0;
    for (size_t k = 1; k < trace.e->t.size(); ++k)
      widest = std::max(widest, trace.e->t[k] - trace.e->t[k - 1]);
    if (widest > period / 10.0 * (1.0 + 1e-9)) {
      std::ostringstream os;
      os << trace.file << ": the supply e has a gap of " << widest << " s between samples; it "
         << "must resolve the " << model.nominal.f << " Hz carrier with at least 10 samples per "
         << "period (spacing <= " << period / 10.0 << " s)";
      throw InputError(os.str());
    }
    if (widest > period / 40.0 * (1.0 + 1e-9)) {
      const double wh = 2.0 * M_PI * model.nominal.f * widest;
      std::ostringstream os;
      os.precision(3);
      os << trace.file << ": the supply e has only " << period / widest << " samples per period; "
         << "its cubic spline errs by up to (5/384)(w h)^4 = " << 5.0 / 384.0 * std::pow(wh, 4)
         << " of the carrier, which shifts the mean force and biases the gap x (sample e at >= "
         << 40.0 * model.nominal.f << " Hz)";
      report.notes.push_back(os.str());
    }
    report.notes.insert(report.notes.end(), trace.notes.begin(), trace.notes.end());
  }
  AssignNoise(traces, options, &report.notes);
  size_t residuals = 0;
  for (const LcTraceData& trace : traces)
    for (const MeasuredChannel& ch : trace.channels) residuals += ch.values.size();
  if (residuals <= P)
    throw InputError("the traces hold " + std::to_string(residuals) + " samples, too few for " +
                     std::to_string(P) + " free parameters");

  const RobustResidual robust(options.loss, options.loss_scale);
  auto build = [&](double* theta) {
    auto problem = std::make_unique<ceres::Problem>();
    for (const LcTraceData& trace : traces)
      problem->AddResidualBlock(new LcTraceCost(model.nominal, trace, slots, robust, options),
                                nullptr, theta);
    for (size_t j = 0; j < P; ++j) {
      problem->SetParameterLowerBound(theta, static_cast<int>(j), std::log(free[j].lower));
      problem->SetParameterUpperBound(theta, static_cast<int>(j), std::log(free[j].upper));
    }
    return problem;
  };
  std::vector<LogBox> boxes;
  for (const FreeParameter& f : free) boxes.push_back({f.start, f.lower, f.upper});
  MultiStartResult search = SolveFromStarts(
      build, boxes, options, std::min(options.threads, static_cast<int>(traces.size())),
      "the model cannot be simulated at its starting values (" + model.file + ")", &report,
      progress);
  report.starts = search.starts;
  const std::vector<double>& fitted = report.starts[search.best].final;
  result.fitted = model;
  result.fitted.nominal = WithFree(model.nominal, slots, fitted.data());
  // A robust set overrides some keys of the nominal parameters (k1 and L_inf as scale factors,
  // docs/tuned_lc.md §8); everywhere else it follows the fitted values.
  for (TunedLcRobustSet& set : result.fitted.robust_sets) {
    for (size_t j = 0; j < P; ++j) {
      double& v = TunedLcSlotValue(set.parameters, slots[j]);
      const double before = TunedLcSlotValue(model.nominal, slots[j]);
      if (slots[j] == kLcK1 || slots[j] == kLcLinf)
        v = before != 0.0 ? v / before * fitted[j] : fitted[j];
      else if (v == before)
        v = fitted[j];
    }
  }
  for (size_t j = 0; j < P; ++j)
    report.parameters.push_back({free[j].info.name, free[j].info.unit, fitted[j], free[j].start,
                                 std::nullopt, false, true});
  for (const LcParameterInfo& info : kTunedLcSlots) {
    if (std::find(slots.begin(), slots.end(), info.slot) != slots.end()) continue;
    if (info.slot == kLcKs && model.nominal.restoring != TunedLcRestoring::kSpring) continue;
    const double v = TunedLcSlotValue(model.nominal, info.slot);
    report.parameters.push_back({info.name, info.unit, v, v, std::nullopt, true, true});
  }

  // The fitted model at every row, per-channel statistics, and (if a channel is unmeasured)
  // the sensitivities for the identifiability check, at the optimum.
  MissingChannelCheck check(P, UnmeasuredChannels(traces, LcChannels()));
  for (const LcTraceData& trace : traces) {
    const Waveform& e = *trace.e;
    OdeOptions ode;
    ode.rtol = options.rtol;
    const LcSensitivityResult sim =
        SimulateLcSensitivities(result.fitted.nominal, slots, [&e](double t) { return e.Evaluate(t); },
                                options.initial_gap_offset, trace.t, ode, check.Needed());
    auto at = [](size_t row, int output) { return kNumLcOutputs * row + static_cast<size_t>(output); };
    for (const MeasuredChannel& ch : trace.channels) {
      report.channels.push_back(ChannelFitStatistics(
          trace.file, ch, [&](size_t k) { return sim.outputs[at(ch.rows[k], ch.info.state)]; }));
      check.AddMeasured(ch.values.size(), ch.sigma,
                        [&](size_t k) { return &sim.sensitivities[at(ch.rows[k], ch.info.state) * P]; });
    }
    for (size_t c = 0; c < check.missing().size(); ++c) {
      const int output = check.missing()[c].state;
      check.AddMissing(c, trace.t.size(), [&](size_t r) { return sim.outputs[at(r, output)]; },
                       [&](size_t r) { return &sim.sensitivities[at(r, output) * P]; });
    }
    LcIdentifyResult::Trace& fitted_trace = result.fitted_traces.emplace_back();
    fitted_trace.t = trace.t;
    for (size_t r = 0; r < trace.t.size(); ++r) {
      fitted_trace.e.push_back(e.Evaluate(trace.t[r]));
      fitted_trace.i.push_back(sim.outputs[at(r, kLcOutI)]);
      fitted_trace.x.push_back(sim.outputs[at(r, kLcOutX)]);
    }
  }

  const UncertaintyOptions uopt;
  const std::vector<std::string> resolving = check.Resolving(uopt.rank_tolerance);
  const RemedyFn remedy = [&](const std::vector<int>& involved) {
    return FixAtMeasuredValue(report, involved) + check.Remedy(resolving) +
           "; or record a longer trace with a larger gap excursion (--gap-offset) so that the "
           "body's motion carries more information";
  };
  ComputeUncertainty(search.problem.get(), search.theta.data(), std::vector<bool>(P, true), remedy,
                     uopt, &report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return result;
}

}  // namespace maglev::identify
