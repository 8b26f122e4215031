// The engine's Ceres problem: one residual block per trace, whose cost function runs the
// rig's sensitivity-augmented simulation.
#include "identify/trace_identification.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <Eigen/Dense>

#include "common/errors.h"
#include "common/join.h"
#include "identify/goodness_of_fit.h"
#include "identify/missing_channels.h"
#include "identify/uncertainty.h"
#include "signal/noise_estimate.h"

namespace maglev::identify {
namespace {

// Output times of a trace for samples requested at `sample_times[c][k]` (channel c's k-th
// sample, after its delay): the trace's first row (where the model starts), then every
// distinct requested time in order, each clamped to the trace's span (the model is not run
// before its start or past the last row; a sample clamped there reads the end value, and its
// delay derivative is 0), and per channel the index of each sample among those times (32
// bits: a trace holds far fewer than 2³² samples).
struct TraceSchedule {
  std::vector<double> times;
  std::vector<std::vector<uint32_t>> index;  // index[c][k]
  std::vector<std::vector<bool>> clamped;    // clamped[c][k]
  size_t residuals = 0;
};

TraceSchedule MakeSchedule(const std::vector<double>& t, const std::vector<std::vector<double>>& sample_times) {
  const double first = t.front(), last = t.back();
  struct Request {
    double time;
    size_t c, k;
  };
  std::vector<Request> requests;
  TraceSchedule s;
  for (size_t c = 0; c < sample_times.size(); ++c) {
    s.index.emplace_back(sample_times[c].size());
    s.clamped.emplace_back(sample_times[c].size());
    for (size_t k = 0; k < sample_times[c].size(); ++k) {
      const double tau = sample_times[c][k];
      s.clamped[c][k] = tau < first || tau > last;
      requests.push_back({std::clamp(tau, first, last), c, k});
    }
    s.residuals += sample_times[c].size();
  }
  if (requests.size() >= std::numeric_limits<uint32_t>::max())
    throw std::length_error("MakeSchedule: more than 2^32 samples in one trace");
  std::stable_sort(requests.begin(), requests.end(),
                   [](const Request& a, const Request& b) { return a.time < b.time; });
  s.times.push_back(first);
  for (const Request& r : requests) {
    if (r.time != s.times.back()) s.times.push_back(r.time);
    s.index[r.c][r.k] = static_cast<uint32_t>(s.times.size() - 1);
  }
  return s;
}

// A sensor parameter of a measured channel, y_measured(t) = gain · y_model(t − delay) + offset
// (the same for every trace): the gain fitted as log g, the offset and the delay as themselves.
enum class SensorKind { kGain, kOffset, kDelay };

struct SensorParameter {
  std::string name;   // "z.offset", "i1.gain", "z.delay"; "camera.clock" (a file's clock, a delay)
  size_t output = 0;  // the rig output it applies to
  SensorKind kind = SensorKind::kOffset;
  std::string unit;   // the channel's (offset), "1" (gain) or "s" (delay)
  // A file's clock offset (TraceData::clocks): the delay of every channel that file gave, one
  // parameter; `also` the outputs beside `output`.
  bool clock = false;
  std::vector<size_t> also;
  std::vector<size_t> Outputs() const {
    std::vector<size_t> all = {output};
    all.insert(all.end(), also.begin(), also.end());
    return all;
  }
};

// Each output's sensor at one point: its gain, offset and delay and where they sit in θ
// (-1: fixed).
struct Sensor {
  double gain = 1.0, offset = 0.0, delay = 0.0;
  int gain_index = -1, offset_index = -1, delay_index = -1;
};

// Every output's sensor with the given sensor parameters at their values, the others at their
// defaults (gain 1, offset 0, delay 0).
std::vector<Sensor> SensorsAt(const std::vector<std::pair<SensorParameter, double>>& values, size_t num_outputs) {
  std::vector<Sensor> out(num_outputs);
  for (const auto& [sp, value] : values)
    for (size_t output : sp.Outputs()) {
      Sensor& s = out[output];
      (sp.kind == SensorKind::kGain ? s.gain : sp.kind == SensorKind::kOffset ? s.offset : s.delay) = value;
    }
  return out;
}

// A state's initial value in one trace, fitted (--initial-state fit).
struct InitialParameter {
  std::string name;  // "x0.z[2]": state z of the second trace
  std::string unit;
  size_t trace = 0, state = 0;
};

// Where the sensitivity columns of one trace's OutputRun sit in θ: the rig's parameters at
// θ_0…, then that trace's initial states from θ_first_initial on.
struct RunColumns {
  size_t parameters = 0, initial = 0, first_initial = 0;
  // row[θ index] += gain · s[column] for every column of s (one output at one time).
  void Scatter(const double* s, double gain, double* row) const {
    if (s == nullptr) return;  // the run has no columns (no rig parameter or state is free)
    for (size_t j = 0; j < parameters; ++j) row[j] = gain * s[j];
    for (size_t q = 0; q < initial; ++q) row[first_initial + q] = gain * s[parameters + q];
  }
};

// The free parameters named by options.free: the rig's, then the sensors', then each trace's
// initial states, with their boxes in that order (θ is one block).
struct FreeSet {
  std::vector<ParameterSlot> slots;
  std::vector<SensorParameter> sensors;
  std::vector<InitialParameter> initial;  // trace by trace, the same states in each
  size_t initial_per_trace = 0;
  std::vector<FitBox> boxes;
  std::vector<std::pair<SensorParameter, double>> fixed_sensors;  // --sensors not in --free
  size_t size() const { return boxes.size(); }
  size_t FirstInitial(size_t trace) const { return slots.size() + sensors.size() + trace * initial_per_trace; }
  RunColumns Columns(size_t trace) const { return {slots.size(), initial_per_trace, FirstInitial(trace)}; }
  // The rig's free parameters and trace `trace`'s initial states at physical values `p`.
  FreeParameters ForTrace(const std::vector<double>& p, size_t trace) const {
    FreeParameters f = At(p);
    for (size_t q = 0; q < initial_per_trace; ++q)
      f.initial.emplace_back(initial[trace * initial_per_trace + q].state, p[FirstInitial(trace) + q]);
    return f;
  }
  bool HasDelay() const {  // a free delay: the model's sample times move with θ
    return std::any_of(sensors.begin(), sensors.end(), [](const SensorParameter& s) { return s.kind == SensorKind::kDelay; });
  }
  // The rig's free parameters at physical values `p` (all of θ's parameters, in order).
  FreeParameters At(const std::vector<double>& p) const {
    return {slots, std::vector<double>(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(slots.size())), {}};
  }
  std::vector<double> Physical(const double* theta) const {
    std::vector<double> p(boxes.size());
    for (size_t j = 0; j < p.size(); ++j) p[j] = boxes[j].FromTheta(theta[j]);
    return p;
  }
  // Every output's sensor at physical values `p` (the fixed ones at their values).
  std::vector<Sensor> Sensors(const std::vector<double>& p, size_t num_outputs) const {
    std::vector<Sensor> out = FixedOnly(num_outputs);
    for (size_t k = 0; k < sensors.size(); ++k) {
      const size_t j = slots.size() + k;
      const int index = static_cast<int>(j);
      for (size_t output : sensors[k].Outputs()) {
        Sensor& s = out[output];
        switch (sensors[k].kind) {
          case SensorKind::kGain: s.gain = p[j], s.gain_index = index; break;
          case SensorKind::kOffset: s.offset = p[j], s.offset_index = index; break;
          case SensorKind::kDelay: s.delay = p[j], s.delay_index = index; break;
        }
      }
    }
    return out;
  }
  std::vector<Sensor> FixedOnly(size_t num_outputs) const { return SensorsAt(fixed_sensors, num_outputs); }
};

// The model's times of every measured sample of `trace` under `sensors` (t − delay).
TraceSchedule MeasuredSchedule(const TraceData& trace, const std::vector<Sensor>& sensors) {
  std::vector<std::vector<double>> times;
  for (const MeasuredChannel& ch : trace.channels) {
    std::vector<double>& tc = times.emplace_back();
    for (size_t r : ch.rows) tc.push_back(trace.t[r] - sensors[ch.output].delay);
  }
  return MakeSchedule(trace.t, times);
}

// The model's times of every output at every row of `trace` (the fitted traces).
TraceSchedule RowSchedule(const TraceData& trace, const std::vector<Sensor>& sensors) {
  std::vector<std::vector<double>> times;
  for (const Sensor& sensor : sensors) {
    std::vector<double>& tc = times.emplace_back();
    for (double t : trace.t) tc.push_back(t - sensor.delay);
  }
  return MakeSchedule(trace.t, times);
}

// The measured prediction of a sample of channel `ch` at time index `at` of `run` (`clamped`:
// its delayed time lies outside the trace), and its derivatives by θ into `row` (P = free.size()
// values, the run's columns placed by `columns`).
double Predict(const OutputRun& run, size_t at, bool clamped, const MeasuredChannel& ch,
               const Sensor& sensor, const RunColumns& columns, double* row) {
  const double y = run.Value(at, ch.output);
  if (row != nullptr) {
    columns.Scatter(run.Sensitivity(at, ch.output), sensor.gain, row);
    if (sensor.gain_index >= 0) row[sensor.gain_index] = sensor.gain * y;  // ∂/∂ log g
    if (sensor.offset_index >= 0) row[sensor.offset_index] = 1.0;
    if (sensor.delay_index >= 0) row[sensor.delay_index] = clamped ? 0.0 : -sensor.gain * run.Rate(at, ch.output);
  }
  return sensor.gain * y + sensor.offset;
}

// The model at every row of a trace, each output at its delayed times (RowSchedule).
struct RowRun {
  OutputRun run;
  TraceSchedule at;
  // Predict for the k-th sample of `ch`.
  double Measured(const MeasuredChannel& ch, size_t k, const Sensor& sensor, const RunColumns& columns,
                  double* row) const {
    const size_t r = ch.rows[k];
    return Predict(run, at.index[ch.output][r], at.clamped[ch.output][r], ch, sensor, columns, row);
  }
  double Value(size_t r, size_t output) const { return run.Value(at.index[output][r], output); }
};

RowRun SimulateRows(const Rig& rig, const TraceData& trace, const FreeParameters& p,
                    const std::vector<Sensor>& sensors, bool sensitivities) {
  RowRun r;
  r.at = RowSchedule(trace, sensors);
  r.run = rig.Simulate(trace, p, r.at.times, sensitivities);
  return r;
}

// "R1, l1, z.delay, x0.z[1]": the free parameters' names, in θ order.
std::vector<std::string> FreeNames(const FreeSet& free);

// "R1 = 10.6, l1 = 0.0035, ...": parameter values with their names, for messages (6 digits).
std::string NamedValues(const std::vector<std::string>& names, const std::vector<double>& values) {
  std::ostringstream os;
  os.precision(6);
  for (size_t j = 0; j < values.size(); ++j) os << (j ? ", " : "") << names[j] << " = " << values[j];
  return os.str();
}

// The trial points of a search at which the model could not be simulated (an integrator
// failure): the cost function says so to Ceres, which rejects the step and shrinks it, so the
// fit goes on. Kept for the report: how many, and the last one's trace, values and reason.
class IntegratorFailures {
 public:
  void Record(const std::string& trace, const std::vector<std::string>& names, const std::vector<double>& values,
              const std::string& reason) {
    std::string described = trace + " at " + NamedValues(names, values) + ": " + reason;
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    last_ = std::move(described);
  }
  size_t Count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  // "the integrator failed at 3 trial points (rejected as steps); the last: trace.csv at R1 = …: reason".
  std::string Describe() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return "the integrator failed at " + std::to_string(count_) + " trial point" + (count_ == 1 ? "" : "s") +
           " of the search (rejected as steps); the last: " + last_;
  }

 private:
  mutable std::mutex mutex_;
  size_t count_ = 0;
  std::string last_;
};

// One trace's residuals (y_c(t_k) − y_k)/σ_c, robustified, and their Jacobian from the
// sensitivities, cached: Ceres evaluates a trial point without the Jacobian and, once the step
// is accepted, asks for it at the same point, as do Problem::Evaluate and the covariance at the
// optimum, which is the last point with a Jacobian (a search that ends on a rejected or too
// small step keeps the point before it). So the cache keeps two points: the last with the
// Jacobian and the last trial point without it. A trial point integrates the sensitivities
// too, which saves the second run of an accepted step, unless `cheap_trials`: then it costs
// the forward run alone (for a rig whose forward run is exact,
// RigDescription::forward_run_is_exact) and the Jacobian a second run with the sensitivities,
// cheaper where most trial steps are rejected or end the search, as in a profile point's solve.
class TraceCost final : public ceres::CostFunction {
 public:
  // `schedule`: MeasuredSchedule of the trace under the fixed sensors (SharedSchedule), one
  // for every problem built over the trace. `failures` (may be null) records the trial points
  // the model cannot be simulated at.
  TraceCost(const Rig& rig, const TraceData& trace, size_t trace_index, const FreeSet& free,
            const RobustResidual& robust, std::shared_ptr<const TraceSchedule> schedule,
            IntegratorFailures* failures = nullptr, bool cheap_trials = false)
      : rig_(rig), trace_(trace), trace_index_(trace_index), free_(free), robust_(robust), failures_(failures),
        shared_(std::move(schedule)), schedule_(*shared_), cheap_trials_(cheap_trials) {
    set_num_residuals(static_cast<int>(schedule_.residuals));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(free.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    std::lock_guard<std::mutex> lock(mutex_);
    const Slot* hit = full_.Holds(parameters[0]) ? &full_ : !want_jacobian && trial_.Holds(parameters[0]) ? &trial_ : nullptr;
    if (hit == nullptr) {
      Slot& slot = want_jacobian || !cheap_trials_ ? full_ : trial_;
      slot.theta.assign(parameters[0], parameters[0] + free_.size());
      slot.valid = Compute(parameters[0], &slot, &slot == &full_);
      hit = &slot;
    }
    if (!hit->valid) return false;
    std::copy(hit->residuals.begin(), hit->residuals.end(), residuals);
    if (want_jacobian) std::copy(full_.jacobian.begin(), full_.jacobian.end(), jacobians[0]);
    return true;
  }

 private:
  // A cached point: θ, whether the model could be simulated there, its residuals (and in full_
  // its Jacobian).
  struct Slot {
    std::vector<double> theta, residuals, jacobian;
    bool valid = false;
    bool Holds(const double* at) const {
      return !theta.empty() && std::equal(theta.begin(), theta.end(), at);
    }
  };

  // The residuals at θ into *out, and their Jacobian if `with_jacobian`. False where the model
  // cannot be simulated or is unphysical.
  bool Compute(const double* theta, Slot* out, bool with_jacobian) const {
    const size_t P = free_.size();
    const std::vector<double> values = free_.Physical(theta);
    const FreeParameters p = free_.ForTrace(values, trace_index_);
    if (!rig_.CheckValues(p).empty()) return false;  // outside the physical region
    const std::vector<Sensor> sensors = free_.Sensors(values, rig_.Description().outputs.size());
    // A free delay moves the model's sample times; otherwise they are those of schedule_.
    const TraceSchedule moved = moving_times_ ? MeasuredSchedule(trace_, sensors) : TraceSchedule{};
    const TraceSchedule& schedule = moving_times_ ? moved : schedule_;
    OutputRun run;
    try {
      run = rig_.Simulate(trace_, p, schedule.times, with_jacobian);
    } catch (const SolverError& e) {
      if (failures_) failures_->Record(trace_.file, FreeNames(free_), values, e.what());
      return false;  // Ceres rejects the step and shrinks it
    }
    out->residuals.resize(schedule_.residuals);
    if (with_jacobian) out->jacobian.assign(schedule_.residuals * P, 0.0);
    size_t row = 0;
    for (size_t c = 0; c < trace_.channels.size(); ++c) {
      const MeasuredChannel& ch = trace_.channels[c];
      for (size_t k = 0; k < ch.values.size(); ++k, ++row) {
        double* jac = with_jacobian ? &out->jacobian[row * P] : nullptr;
        const double y = Predict(run, schedule.index[c][k], schedule.clamped[c][k], ch, sensors[ch.output],
                                 columns_, jac);
        double slope = 1.0;
        out->residuals[row] = robust_.Apply((y - ch.values[k]) / ch.sigma, &slope);
        if (with_jacobian)
          for (size_t j = 0; j < P; ++j) jac[j] = slope * jac[j] / ch.sigma;
      }
    }
    return true;
  }

  const Rig& rig_;
  const TraceData& trace_;
  const size_t trace_index_;
  const FreeSet& free_;
  const RobustResidual& robust_;
  IntegratorFailures* const failures_;
  const RunColumns columns_ = free_.Columns(trace_index_);
  const std::shared_ptr<const TraceSchedule> shared_;
  const TraceSchedule& schedule_;
  const bool moving_times_ = free_.HasDelay();
  const bool cheap_trials_;
  mutable std::mutex mutex_;
  mutable Slot full_, trial_;  // the last point with the Jacobian; the last trial point without
};

// The schedule of trace `trace` that every TraceCost over it shares: its measured samples'
// times under the fixed sensors.
std::shared_ptr<const TraceSchedule> SharedSchedule(const Rig& rig, const TraceData& trace, const FreeSet& free) {
  return std::make_shared<const TraceSchedule>(MeasuredSchedule(trace, free.FixedOnly(rig.Description().outputs.size())));
}

// "z.offset" / "i1.gain" / "z.delay": a sensor parameter of a measured channel of `rig`.
std::optional<SensorParameter> ParseSensor(const Rig& rig, const std::string& name) {
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos) return std::nullopt;
  const std::string channel = name.substr(0, dot), suffix = name.substr(dot + 1);
  const std::vector<OutputInfo>& outputs = rig.Description().outputs;
  const auto it = std::find_if(outputs.begin(), outputs.end(),
                               [&](const OutputInfo& o) { return o.measurable && o.name == channel; });
  if (it == outputs.end() || (suffix != "gain" && suffix != "offset" && suffix != "delay")) return std::nullopt;
  const SensorKind kind = suffix == "gain" ? SensorKind::kGain : suffix == "offset" ? SensorKind::kOffset : SensorKind::kDelay;
  return SensorParameter{name, static_cast<size_t>(it - outputs.begin()), kind,
                         kind == SensorKind::kGain ? "1" : kind == SensorKind::kDelay ? "s" : it->unit, false, {}};
}

// "camera.clock": the clock offset of file `camera` of the traces read from several files
// (TraceData::clocks): y_file(t) = y_model(t − offset) for every channel the file gave, so the
// delay of each, one parameter (exact derivative −ẏ, as a delay's). Its channels must come from
// that clock in every trace that measures them (the engine's sensors are shared by the traces).
std::optional<SensorParameter> ParseClock(const Rig& rig, const std::string& name, const std::vector<TraceData>& traces) {
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos || name.substr(dot + 1) != "clock") return std::nullopt;
  const std::string file = name.substr(0, dot);
  std::set<std::string> channels;
  for (const TraceData& t : traces)
    if (const auto it = t.clocks.find(file); it != t.clocks.end()) channels.insert(it->second.begin(), it->second.end());
  if (channels.empty()) return std::nullopt;
  for (const TraceData& t : traces)
    for (const MeasuredChannel& ch : t.channels) {
      const auto it = t.clocks.find(file);
      const bool on_clock = it != t.clocks.end() && std::count(it->second.begin(), it->second.end(), ch.name);
      if (channels.count(ch.name) && !on_clock)
        throw InputError(name + ": " + t.file + " measures " + ch.name + " on another clock than " + file +
                         "'s; a clock moves a channel in every trace: fit such traces separately");
    }
  const std::vector<OutputInfo>& outputs = rig.Description().outputs;
  SensorParameter sp{name, 0, SensorKind::kDelay, "s", true, {}};
  bool first = true;
  for (size_t c = 0; c < outputs.size(); ++c)
    if (channels.count(outputs[c].name)) {
      if (first) sp.output = c, first = false;
      else sp.also.push_back(c);
    }
  return sp;
}

// A sensor parameter of `rig` (ParseSensor) or a file's clock of `traces` (ParseClock).
std::optional<SensorParameter> ParseSensorOrClock(const Rig& rig, const std::string& name,
                                                  const std::vector<TraceData>& traces) {
  if (auto sp = ParseSensor(rig, name)) return sp;
  return ParseClock(rig, name, traces);
}

// "i1.gain, i1.offset, i1.delay, z.gain, ...": the sensor parameters of `rig`, for messages.
std::string SensorNames(const Rig& rig) {
  std::string names;
  for (const OutputInfo& out : rig.Description().outputs)
    if (out.measurable)
      names += (names.empty() ? "" : ", ") + out.name + ".gain, " + out.name + ".offset, " + out.name + ".delay";
  return names;
}

// The fixed sensor values of options.sensors (InputError naming --sensors for an unknown name
// or a gain that is not > 0), each checked to be finite.
std::vector<std::pair<SensorParameter, double>> FixedSensors(const Rig& rig, const std::map<std::string, double>& given,
                                                             const std::vector<TraceData>& traces) {
  std::vector<std::pair<SensorParameter, double>> out;
  for (const auto& [name, value] : given) {
    const std::optional<SensorParameter> sp = ParseSensorOrClock(rig, name, traces);
    if (!sp) throw InputError("--sensors: '" + name + "' is no sensor parameter of the " + rig.Description().system +
                              " model (its sensors: " + SensorNames(rig) + ")");
    if (!std::isfinite(value) || (sp->kind == SensorKind::kGain && !(value > 0.0)))
      throw InputError("--sensors " + name + ": " + (sp->kind == SensorKind::kGain ? "a gain must be > 0" : "must be finite"));
    out.emplace_back(*sp, value);
  }
  return out;
}

// The search box of a free sensor parameter, by default: the gain within [1/2, 2]; the offset
// within ± the largest |value| of the channel in the traces; the delay within ± min(0.1 s, a
// tenth of the shortest trace). `start`: the --sensors value, else 1 (gain) or 0.
FitBox SensorBox(const SensorParameter& sp, std::optional<double> given, const std::vector<TraceData>& traces,
                 const BoundsMap& bounds) {
  double largest = 0.0, shortest = 1e300;
  for (const TraceData& t : traces) {
    shortest = std::min(shortest, t.t.back() - t.t.front());
    for (const MeasuredChannel& ch : t.channels)
      if (ch.output == sp.output)
        for (double v : ch.values) largest = std::max(largest, std::fabs(v));
  }
  if (largest == 0.0)
    throw InputError("--free " + sp.name + ": no trace measures its channel, so its sensor cannot be fitted");
  // A file's clock may be off by far more than a sensor's delay: half the shortest trace.
  const double reach = sp.clock ? 0.5 * shortest : std::min(0.1, 0.1 * shortest);
  const SensorKind kind = sp.kind;
  const double start = given.value_or(kind == SensorKind::kGain ? 1.0 : 0.0);
  const double centre = sp.clock ? start : 0.0;  // a clock's box is about its start
  const ParameterSlot as_slot(-1, sp.name, sp.unit, kind == SensorKind::kGain ? FitCoordinate::kLog : FitCoordinate::kLinear,
                              kind == SensorKind::kGain    ? std::pair(0.5, 2.0)
                              : kind == SensorKind::kDelay ? std::pair(centre - reach, centre + reach)
                                                           : std::pair(-largest, largest));
  const ParameterBox box = FreeParameterBox(as_slot, start, bounds, "--free " + sp.name);
  return FitBox{start, box.lower, box.upper, as_slot.coordinate};
}

FreeSet ResolveFree(const Rig& rig, const TraceIdentifyOptions& o, const std::vector<TraceData>& traces) {
  const std::vector<ParameterSlot> all = rig.Parameters();
  std::vector<std::string> names;
  for (const ParameterSlot& s : all) names.push_back(s.name);
  if (o.free.empty())
    throw InputError("--free: name at least one parameter to fit (" + Join(names) + "; sensors: " + SensorNames(rig) + ")");
  FreeSet out;
  std::vector<std::pair<SensorParameter, FitBox>> sensor_parameters;
  std::set<std::string> seen;
  for (const std::string& name : o.free) {
    if (!seen.insert(name).second) throw InputError("--free: '" + name + "' is given twice");
    if (const std::optional<SensorParameter> sensor = ParseSensorOrClock(rig, name, traces)) {
      const auto given = o.sensors.find(name);
      sensor_parameters.emplace_back(*sensor, SensorBox(*sensor, given == o.sensors.end() ? std::nullopt
                                                                                          : std::optional(given->second),
                                                        traces, o.bounds));
      continue;
    }
    const auto it = std::find_if(all.begin(), all.end(), [&](const ParameterSlot& s) { return s.name == name; });
    if (it == all.end()) {
      const std::string variant = rig.Variant();
      throw InputError("--free: unknown parameter '" + name + "' for this " +
                       rig.Description().system + " model" +
                       (variant.empty() ? "" : " (" + variant + ")") + "; known: " + Join(names) +
                       "; sensors: " + SensorNames(rig));
    }
    const double start = rig.Value(it->slot);
    const ParameterBox box = FreeParameterBox(*it, start, o.bounds, rig.ModelFile());
    out.slots.push_back(*it);
    out.boxes.push_back({start, box.lower, box.upper, it->coordinate});
  }
  for (const auto& [sensor, box] : sensor_parameters) {
    out.sensors.push_back(sensor);
    out.boxes.push_back(box);
  }
  for (const auto& fixed : FixedSensors(rig, o.sensors, traces))
    if (!seen.count(fixed.first.name)) out.fixed_sensors.push_back(fixed);
  // One delay per channel: a file's clock and the delay of one of its channels cannot both be set.
  std::map<size_t, std::string> delayed;
  auto claim = [&](const SensorParameter& sp) {
    if (sp.kind != SensorKind::kDelay) return;
    for (size_t output : sp.Outputs())
      if (const auto [it, fresh] = delayed.emplace(output, sp.name); !fresh)
        throw InputError(sp.name + " and " + it->second + " both delay " + rig.Description().outputs[output].name +
                         ": give one of them");
  };
  for (const SensorParameter& sp : out.sensors) claim(sp);
  for (const auto& fixed : out.fixed_sensors) claim(fixed.first);
  for (const auto& [name, range] : o.bounds)  // the initial states' come later (AddInitialStates)
    if (name.rfind("x0.", 0) == 0 && !o.initial_state.empty()) seen.insert(name);
  RequireBoundsOnFreeParameters(o.bounds, seen);
  return out;
}

// The value and slope at t0 of a straight line fitted to the first samples of `ch` (at most 8,
// within the first 5 % of the trace), as its sensor reads back: (y − offset) / gain.
std::pair<double, double> EarlyLine(const TraceData& trace, const MeasuredChannel& ch, const Sensor& sensor) {
  const double t0 = trace.t.front(), window = 0.05 * (trace.t.back() - t0);
  double n = 0.0, st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0;
  for (size_t k = 0; k < ch.rows.size() && k < 8; ++k) {
    const double t = trace.t[ch.rows[k]] - t0, y = (ch.values[k] - sensor.offset) / sensor.gain;
    if (k > 1 && t > window) break;
    n += 1.0, st += t, sy += y, stt += t * t, sty += t * y;
  }
  const double det = n * stt - st * st;
  if (!(det > 0.0)) return {sy / n, 0.0};
  const double slope = (n * sty - st * sy) / det;
  return {(sy - slope * st) / n, slope};
}

// Adds each trace's initial states named by o.initial_state to θ (after Prepare): each starts
// at the rig's own start, or where a channel reads it (or its rate) at the first samples, within
// the rig's range of the state (or --bounds).
void AddInitialStates(const Rig& rig, const TraceIdentifyOptions& o, const std::vector<TraceData>& traces,
                      FreeSet* free) {
  if (o.initial_state.empty()) return;
  const std::vector<StateInfo>& states = rig.Description().states;
  if (states.empty())
    throw InputError("--initial-state fit: the " + rig.Description().system +
                     " model does not support fitted initial states");
  std::vector<size_t> chosen;
  for (const std::string& name : o.initial_state) {
    const auto it = std::find_if(states.begin(), states.end(), [&](const StateInfo& st) { return st.name == name; });
    if (it == states.end()) {
      std::vector<std::string> known;
      for (const StateInfo& st : states) known.push_back(st.name);
      throw InputError("--initial-state: the " + rig.Description().system + " model has no state '" + name +
                       "' (its states: " + Join(known) + ")");
    }
    const auto index = static_cast<size_t>(it - states.begin());
    if (std::find(chosen.begin(), chosen.end(), index) != chosen.end())
      throw InputError("--initial-state: '" + name + "' is given twice");
    chosen.push_back(index);
  }
  std::vector<double> starts;
  for (const FitBox& box : free->boxes) starts.push_back(box.start);
  const std::vector<Sensor> sensors = free->Sensors(starts, rig.Description().outputs.size());
  free->initial_per_trace = chosen.size();
  for (size_t k = 0; k < traces.size(); ++k) {
    const TraceData& trace = traces[k];
    const std::vector<double> own = rig.InitialState(trace);
    const std::vector<std::pair<double, double>> ranges = rig.StateRanges(trace);
    if (own.size() != states.size() || ranges.size() != states.size())
      throw std::logic_error("Rig::InitialState/StateRanges: one value per state");
    for (size_t q : chosen) {
      const StateInfo& info = states[q];
      double start = own[q];
      for (const MeasuredChannel& ch : trace.channels) {
        if (static_cast<int>(ch.output) == info.measured_by) start = EarlyLine(trace, ch, sensors[ch.output]).first;
        if (static_cast<int>(ch.output) == info.rate_of) start = EarlyLine(trace, ch, sensors[ch.output]).second;
      }
      const InitialParameter ip{"x0." + info.name + "[" + std::to_string(k + 1) + "]", info.unit, k, q};
      const auto given = o.bounds.find(ip.name);
      const std::pair<double, double> range = given != o.bounds.end() ? given->second : ranges[q];
      if (range.second > range.first) start = std::clamp(start, range.first, range.second);
      const ParameterSlot as_slot(-1, ip.name, ip.unit, FitCoordinate::kLinear, ranges[q]);
      const ParameterBox box = FreeParameterBox(as_slot, start, o.bounds, "--initial-state " + info.name);
      free->initial.push_back(ip);
      free->boxes.push_back({start, box.lower, box.upper, FitCoordinate::kLinear});
    }
  }
  for (const auto& [name, range] : o.bounds)
    if (name.rfind("x0.", 0) == 0 &&
        std::none_of(free->initial.begin(), free->initial.end(), [&](const InitialParameter& ip) { return ip.name == name; }))
      throw InputError("--bounds: '" + name + "' is not a fitted initial state (" + Join(FreeNames(*free)) + ")");
}

// The free parameters' names, in θ order.
std::vector<std::string> FreeNames(const FreeSet& free) {
  std::vector<std::string> names;
  for (const ParameterSlot& s : free.slots) names.push_back(s.name);
  for (const SensorParameter& s : free.sensors) names.push_back(s.name);
  for (const InitialParameter& s : free.initial) names.push_back(s.name);
  return names;
}

// The rig's parameters and the measurable channels' sensors that are not free.
std::vector<std::string> FixedNames(const Rig& rig, const FreeSet& free) {
  std::vector<std::string> names;
  for (const ParameterSlot& s : rig.Parameters())
    if (std::none_of(free.slots.begin(), free.slots.end(), [&](const ParameterSlot& f) { return f.slot == s.slot; }))
      names.push_back(s.name);
  for (const OutputInfo& out : rig.Description().outputs)
    for (const char* kind : {".gain", ".offset"})
      if (out.measurable && std::none_of(free.sensors.begin(), free.sensors.end(),
                                         [&](const SensorParameter& s) { return s.name == out.name + kind; }))
        names.push_back(out.name + kind);
  return names;
}

// Sets ch.sigma to the user's --noise value for its channel, or else estimates it from the
// data (EstimateNoise, floored at 1e-6 of the channel's rms for noise-free data) and returns a
// note saying so, with `caveat` appended.
std::optional<std::string> AssignChannelNoise(MeasuredChannel& ch,
                                              const std::map<std::string, double>& given,
                                              const std::string& file, const std::string& caveat) {
  if (const auto it = given.find(ch.name); it != given.end()) {
    ch.sigma = it->second;
    ch.sigma_estimated = false;
    return std::nullopt;
  }
  ch.sigma = EstimateNoise(ch.values);
  ch.sigma_estimated = true;
  double rms = 0.0;
  for (double v : ch.values) rms += v * v;
  rms = std::sqrt(rms / static_cast<double>(ch.values.size()));
  std::ostringstream os;
  os.precision(4);
  os << file << ": noise of " << ch.name << " estimated from 4th differences as " << ch.sigma
     << " " << ch.unit << caveat;
  const double floor = 1e-6 * rms;
  if (!(ch.sigma > floor)) {
    ch.sigma = floor > 0.0 ? floor : 1e-12;
    os << "; the data look noise-free, so sigma = 1e-6 rms = " << ch.sigma << " is used";
  }
  return os.str();
}

void AssignNoise(const Rig& rig, std::vector<TraceData>& traces,
                 const std::map<std::string, double>& noise, std::vector<std::string>* notes) {
  const RigDescription& d = rig.Description();
  std::vector<std::string> channels;
  for (const OutputInfo& out : d.outputs)
    if (out.measurable) channels.push_back(out.name);
  for (const auto& [name, sd] : noise) {
    if (std::find(channels.begin(), channels.end(), name) == channels.end())
      throw InputError("--noise: the " + d.system + " model has no channel '" + name +
                       "' (its channels: " + Join(channels) + ")");
    if (!(sd > 0.0)) throw InputError("--noise " + name + ": the standard deviation must be > 0");
  }
  for (TraceData& trace : traces)
    for (MeasuredChannel& ch : trace.channels)
      if (auto note = AssignChannelNoise(ch, noise, trace.file, rig.NoiseCaveat()))
        notes->push_back(*note);
}

// Fit statistics of channel `ch` of trace `file`: predicted(k) is the model at its k-th sample.
ChannelStatistics ChannelFitStatistics(const std::string& file, const MeasuredChannel& ch,
                                       const std::function<double(size_t k)>& predicted) {
  ChannelStatistics st;
  st.source = file;
  st.channel = ch.name;
  st.unit = ch.unit;
  st.samples = ch.values.size();
  st.sigma = ch.sigma;
  st.sigma_estimated = ch.sigma_estimated;
  double sse = 0.0, sy = 0.0, mean = 0.0;
  for (double y : ch.values) mean += y;
  mean /= static_cast<double>(ch.values.size());
  double spread = 0.0;
  for (size_t k = 0; k < ch.values.size(); ++k) {
    const double d = predicted(k) - ch.values[k];
    sse += d * d;
    sy += ch.values[k] * ch.values[k];
    spread += (ch.values[k] - mean) * (ch.values[k] - mean);
  }
  const auto n = static_cast<double>(st.samples);
  if (spread > 0.0) st.fit_percent = 100.0 * (1.0 - std::sqrt(sse / spread));
  st.rms_residual = std::sqrt(sse / n);
  st.chi2_per_sample = sse / (ch.sigma * ch.sigma * n);
  st.relative_l2 = sy > 0.0 ? std::sqrt(sse / sy) : NAN;
  return st;
}

// The rig's measurable outputs that no trace measures, in output order.
std::vector<UnmeasuredChannel> Unmeasured(const Rig& rig, const std::vector<TraceData>& traces) {
  std::vector<UnmeasuredChannel> missing;
  const std::vector<OutputInfo>& outputs = rig.Description().outputs;
  for (size_t c = 0; c < outputs.size(); ++c) {
    if (!outputs[c].measurable) continue;
    bool measured = false;
    for (const TraceData& trace : traces)
      for (const MeasuredChannel& ch : trace.channels) measured |= ch.output == c;
    if (!measured) missing.push_back({outputs[c].name, c});
  }
  return missing;
}

// The goodness of fit of channel `ch` of `trace` at the optimum: predicted(k) at its k-th sample.
ChannelGoodness Goodness(const TraceData& trace, const MeasuredChannel& ch,
                         const std::function<double(size_t k)>& predicted, double parameter_share) {
  std::vector<double> residuals(ch.values.size()), input;
  for (size_t k = 0; k < ch.values.size(); ++k) residuals[k] = (predicted(k) - ch.values[k]) / ch.sigma;
  if (trace.input)
    for (size_t r : ch.rows) input.push_back(trace.input->Evaluate(trace.t[r]));
  return AssessChannelFit(residuals, input, parameter_share, ch.sigma_estimated);
}

// Marks the free parameters that ended on a bound (to 1e-6 relative) and warns of them.
void FlagBounds(const FreeSet& free, FitReport* report) {
  for (size_t j = 0; j < free.boxes.size(); ++j) {
    FitParameter& p = report->parameters[j];
    const FitBox& box = free.boxes[j];
    auto on = [&](double bound) { return std::fabs(p.value - bound) <= 1e-6 * std::max(std::fabs(bound), 1e-300); };
    p.at_bound = on(box.lower) ? "lower" : on(box.upper) ? "upper" : "";
    if (p.at_bound.empty()) continue;
    std::ostringstream os;
    os << p.name << " ended on its " << p.at_bound << " bound " << p.value << " " << p.unit
       << ": the optimum may lie beyond it, and its standard error is no two-sided interval";
    report->identifiability.push_back(
        {"at_bound", {p.name}, os.str(),
         "widen its bounds (--bounds " + p.name + "=lower:upper) if the physics allows, or fix it at "
         "an independently measured value"});
  }
}

// Warns of every channel whose goodness of fit rejects the model: after a fit (`fitted`) its
// standard errors then understate the error; in a validation the model fails to predict it.
void FlagMisfit(bool fitted, FitReport* report) {
  for (const ChannelStatistics& c : report->channels) {
    if (!c.goodness || !c.goodness->misfit) continue;
    report->identifiability.push_back(
        {"misfit", {}, c.source + " " + c.channel + ": the model does not explain the data to the noise level (" +
                           c.goodness->reason + ")" +
                           (fitted ? ", so the standard errors understate the error"
                                   : ": it does not predict these data within their noise"),
         "check the channel's unit and sensor (offset, gain, delay), the fixed parameters and the model; "
         "give the true noise with --noise if it is known"});
  }
}

// The model's trace at every row of `trace` as each output's sensor would read it.
FittedTrace ToFittedTrace(const Rig& rig, const TraceData& trace, const RowRun& run, const std::vector<Sensor>& sensors) {
  FittedTrace f;
  f.file = trace.file;
  f.names.push_back("t");
  f.columns.push_back(trace.t);
  const std::vector<OutputInfo>& outputs = rig.Description().outputs;
  for (size_t c = 0; c < outputs.size(); ++c) {
    f.names.push_back(outputs[c].name);
    std::vector<double>& column = f.columns.emplace_back(trace.t.size());
    for (size_t r = 0; r < trace.t.size(); ++r) column[r] = sensors[c].gain * run.Value(r, c) + sensors[c].offset;
  }
  return f;
}

// The fit's integration error: how far the optimum of the cost integrated at rtol / 100 lies
// from θ̂, in standard errors. With the weighted residuals r and their Jacobian J at θ̂ (the
// fitted problem's, from its cache) and r_f at rtol / 100, one Gauss–Newton step from θ̂ to that
// optimum is δθ = (JᵀJ)⁺ Jᵀ(r − r_f) (θ̂ is stationary for r), and its length in standard errors
// d = √(δθᵀ JᵀJ δθ) / s, s² the residual variance where a σ is estimated (else s = 1); null
// directions (not identifiable) do not count. The run at rtol / 100 is a forward run where the
// rig's forward run is exact (*cheap_trials, read by `build`). Empty if it cannot be computed.
std::optional<double> IntegrationShift(Rig& rig, const ProblemBuilder& build, const ceres::Problem& fitted,
                                       std::vector<double> theta, double rtol, double s, bool* cheap_trials) {
  const int P = static_cast<int>(theta.size());
  std::vector<std::vector<double>> fine;
  rig.SetRtol(rtol / 100.0);
  *cheap_trials = rig.Description().forward_run_is_exact;
  bool ok = false;
  try {
    const std::unique_ptr<ceres::Problem> problem = build(theta.data());
    ok = VisitResidualBlocks(*problem, theta.data(), P, false,
                             [&](size_t, const std::vector<double>& r, const double*) { fine.push_back(r); });
  } catch (const SolverError&) {
    ok = false;
  }
  rig.SetRtol(rtol);
  *cheap_trials = false;
  if (!ok) return std::nullopt;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(P, P);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(P);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  ok = VisitResidualBlocks(fitted, theta.data(), P, true, [&](size_t k, const std::vector<double>& r, const double* jac) {
    const Eigen::Map<const RowMajor> J(jac, static_cast<Eigen::Index>(r.size()), P);
    const Eigen::Map<const Eigen::VectorXd> coarse(r.data(), static_cast<Eigen::Index>(r.size()));
    const Eigen::Map<const Eigen::VectorXd> accurate(fine[k].data(), static_cast<Eigen::Index>(r.size()));
    H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    b.noalias() += J.transpose() * (coarse - accurate);
  });
  if (!ok) return std::nullopt;
  H = H.selfadjointView<Eigen::Lower>();
  // d² = bᵀ H⁺ b on the columns scaled to unit diagonal, directions with λ < 1e-12 λ_max dropped.
  const Eigen::VectorXd scale = H.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scale.asDiagonal() * H * scale.asDiagonal());
  const Eigen::VectorXd projected = eigen.eigenvectors().transpose() * scale.asDiagonal() * b;
  const double largest = eigen.eigenvalues().maxCoeff();
  double d2 = 0.0;
  for (int i = 0; i < P; ++i)
    if (eigen.eigenvalues()[i] > 1e-12 * largest) d2 += projected[i] * projected[i] / eigen.eigenvalues()[i];
  const double d = std::sqrt(d2) / s;
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

// A note of the integration check's result (`shift`: IntegrationShift), and the warning
// integration_error where the optimum moves by more than 0.1 standard errors.
void CheckIntegration(std::optional<double> shift, double rtol, FitReport* report) {
  std::ostringstream r, d;
  r << rtol << " against " << rtol / 100.0;
  if (!shift) {
    report->notes.push_back("integration check (rtol " + r.str() + "): not computed (the model could not be simulated "
                            "at the tighter tolerance there)");
    return;
  }
  report->integration_shift = shift;
  d.precision(2);
  d << *shift;
  report->notes.push_back("integration check (rtol " + r.str() + "): the optimum of the more accurately integrated "
                          "cost lies " + d.str() + " standard errors from the fitted one");
  if (*shift <= 0.1) return;
  std::ostringstream tighter;
  tighter << rtol / 100.0;
  report->identifiability.push_back(
      {"integration_error", {},
       "the fitted values are limited by the integration tolerance: integrated 100x more accurately (rtol " + r.str() +
           "), the cost's optimum lies " + d.str() + " standard errors from the fitted one; integration error "
           "accumulates over long traces, and where the shift stays as the tolerance tightens the cost itself is "
           "rough at this scale (e.g. quantised signals), so the standard errors understate the uncertainty",
       "fit again with --rtol " + tighter.str() + " (or tighter, until this check reports under 0.1); if the shift "
       "stays, treat the fitted values as uncertain by about that many standard errors"});
}

}  // namespace

std::string TraceModelOptions::Validate() const {
  return rtol > 0.0 && rtol <= 1e-3 ? "" : "rtol must be in (0, 1e-3]";
}

std::string TraceIdentifyOptions::Validate() const {
  if (std::string why = LeastSquaresOptions::Validate(); !why.empty()) return why;
  return TraceModelOptions::Validate();
}

TraceIdentifyOptions DefaultIdentifyOptions(const RigDescription& rig) {
  TraceIdentifyOptions o;
  o.rtol = rig.rtol;
  o.function_tolerance = rig.function_tolerance;
  o.parameter_tolerance = getenv("PTOL") ? atof(getenv("PTOL")) : rig.parameter_tolerance;
  o.gradient_tolerance = rig.gradient_tolerance;
  return o;
}

FittedTrace SimulateTrace(const Rig& rig, const TraceData& trace, const FreeParameters& p) {
  const std::vector<Sensor> none(rig.Description().outputs.size());
  return ToFittedTrace(rig, trace, SimulateRows(rig, trace, p, none, false), none);
}

TraceIdentifyResult IdentifyTraces(Rig& rig, std::vector<TraceData> traces,
                                   const TraceIdentifyOptions& options, Progress* progress) {
  const auto t_begin = std::chrono::steady_clock::now();
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  if (traces.empty()) throw InputError("give at least one --trace");
  FreeSet free = ResolveFree(rig, options, traces);
  TraceIdentifyResult result;
  FitReport& report = result.report;
  for (const TraceData& trace : traces)
    report.notes.insert(report.notes.end(), trace.notes.begin(), trace.notes.end());
  AssignNoise(rig, traces, options.noise, &report.notes);
  rig.Prepare(traces, options.rtol, &report.notes);
  AddInitialStates(rig, options, traces, &free);
  const size_t P = free.size();
  const std::vector<std::string> free_names = FreeNames(free);
  const std::vector<size_t> profiled = ResolveProfiled(options.profile, free_names, FixedNames(rig, free));
  size_t residuals = 0;
  for (const TraceData& trace : traces)
    for (const MeasuredChannel& ch : trace.channels) residuals += ch.values.size();
  if (residuals <= P)
    throw InputError("the traces hold " + std::to_string(residuals) + " samples, too few for " +
                     std::to_string(P) + " free parameters");
  if (!free.initial.empty())
    report.notes.push_back("the initial state of every trace is fitted (" + Join(options.initial_state) +
                           " as x0.<state>[<trace>]); --out-model and --validate-on use the rig's parameters only");

  const RobustResidual robust(options.loss, options.loss_scale);
  IntegratorFailures failures;
  std::vector<std::shared_ptr<const TraceSchedule>> schedules;
  for (const TraceData& trace : traces) schedules.push_back(SharedSchedule(rig, trace, free));
  bool cheap_trials = false;  // for the profiles' problems (below)
  auto build = [&](double* theta) {
    auto problem = std::make_unique<ceres::Problem>();
    for (size_t k = 0; k < traces.size(); ++k)
      problem->AddResidualBlock(
          new TraceCost(rig, traces[k], k, free, robust, schedules[k], &failures, cheap_trials), nullptr, theta);
    for (size_t j = 0; j < P; ++j) {
      const FitBox& box = free.boxes[j];
      problem->SetParameterLowerBound(theta, static_cast<int>(j), box.ToTheta(box.lower));
      problem->SetParameterUpperBound(theta, static_cast<int>(j), box.ToTheta(box.upper));
    }
    return problem;
  };
  std::vector<double> start;
  for (const FitBox& box : free.boxes) start.push_back(box.start);
  const std::string why_not = rig.CheckValues(free.At(start));
  const int threads = std::min(options.threads, static_cast<int>(traces.size()));
  MultiStartResult search;
  try {
    search = SolveFromStarts(
        build, free.boxes, options, threads,
        "the model cannot be simulated at its starting values (" + rig.ModelFile() + ": " + NamedValues(free_names, start) + ")" +
            (why_not.empty() ? "" : ": " + why_not),
        &report, progress);
  } catch (const SolverError& e) {
    if (failures.Count() == 0) throw;
    throw SolverError(std::string(e.what()) + "\n" + failures.Describe());
  }
  if (failures.Count() > 0)
    report.notes.push_back(failures.Describe() + "; if the fit ended near such points, check the model's "
                           "validity there or narrow the bounds (--bounds)");
  report.starts = search.starts;
  const std::vector<double>& fitted = report.starts[search.best].final;
  result.fitted = free.At(fitted);
  for (const auto& [sp, value] : free.fixed_sensors) result.sensors[sp.name] = value;
  for (size_t k = 0; k < free.sensors.size(); ++k) result.sensors[free.sensors[k].name] = fitted[free.slots.size() + k];
  for (size_t j = 0; j < P; ++j) {
    const size_t s = free.slots.size(), n = s + free.sensors.size();
    const std::string& unit = j < s ? free.slots[j].unit : j < n ? free.sensors[j - s].unit : free.initial[j - n].unit;
    report.parameters.push_back({free_names[j], unit, fitted[j], free.boxes[j].start, std::nullopt, false, true, ""});
  }
  if (!free.initial.empty())
    for (size_t k = 0; k < traces.size(); ++k) result.initial.push_back(free.ForTrace(fitted, k));
  for (const ParameterSlot& s : rig.Parameters()) {
    if (std::any_of(free.slots.begin(), free.slots.end(), [&](const ParameterSlot& f) { return f.slot == s.slot; }))
      continue;
    const double v = rig.Value(s.slot);
    report.parameters.push_back({s.name, s.unit, v, v, std::nullopt, true, true, ""});
  }
  for (const auto& [sp, value] : free.fixed_sensors)
    report.parameters.push_back({sp.name, sp.unit, value, value, std::nullopt, true, true, ""});

  // The fitted model at every row of every trace (each output at its delayed times), with
  // sensitivities for the unmeasured channels' identifiability check; per-channel statistics.
  MissingChannelCheck check(P, Unmeasured(rig, traces));
  const std::vector<Sensor> sensors = free.Sensors(fitted, rig.Description().outputs.size());
  // `threads` traces at a time are simulated side by side, then used in trace order and released:
  // a run with sensitivities holds every row's (tens of MB for a 10 s trace at 5 kHz), so the
  // memory is that of `threads` runs, not of all, and the results are those of any thread count.
  std::vector<double> row(P, 0.0);
  for (size_t first = 0; first < traces.size(); first += static_cast<size_t>(threads)) {
    const size_t last = std::min(traces.size(), first + static_cast<size_t>(threads));
    std::vector<RowRun> finals(last - first);
    std::vector<std::string> final_failures(last - first);  // a trace's integrator failure, said after the join
    std::atomic<size_t> next_trace{first};
    auto simulate = [&] {
      for (size_t k = next_trace++; k < last; k = next_trace++) {
        try {
          finals[k - first] =
              SimulateRows(rig, traces[k], free.ForTrace(fitted, k), sensors, check.Needed() || free.HasDelay());
        } catch (const SolverError& e) {
          final_failures[k - first] = e.what();
        }
      }
    };
    std::vector<std::thread> helpers;
    for (size_t w = first + 1; w < last; ++w) helpers.emplace_back(simulate);
    simulate();
    for (std::thread& th : helpers) th.join();
    for (size_t k = first; k < last; ++k) {
      if (final_failures[k - first].empty()) continue;
      throw SolverError("the fitted model (" + rig.ModelFile() + ") cannot be simulated over every row of " +
                        traces[k].file + " at " + NamedValues(free_names, fitted) + ": " + final_failures[k - first]);
    }
    for (size_t tk = first; tk < last; ++tk) {
      const TraceData& trace = traces[tk];
      const RowRun& run = finals[tk - first];
      const RunColumns columns = free.Columns(tk);
      for (const MeasuredChannel& ch : trace.channels) {
        const Sensor& sensor = sensors[ch.output];
        auto predicted = [&](size_t k) { return run.Measured(ch, k, sensor, columns, nullptr); };
        report.channels.push_back(ChannelFitStatistics(trace.file, ch, predicted));
        report.channels.back().goodness =
            Goodness(trace, ch, predicted,
                     static_cast<double>(P) * static_cast<double>(ch.values.size()) / static_cast<double>(residuals));
        check.AddMeasured(ch.values.size(), ch.sigma, [&](size_t k) {
          std::fill(row.begin(), row.end(), 0.0);
          run.Measured(ch, k, sensor, columns, row.data());
          return row.data();
        });
      }
      for (size_t c = 0; c < check.missing().size(); ++c) {
        const size_t output = check.missing()[c].output;
        check.AddMissing(c, trace.t.size(), [&](size_t r) { return run.Value(r, output); }, [&](size_t r) {
          std::fill(row.begin(), row.end(), 0.0);  // no sensor parameter moves an unmeasured output
          columns.Scatter(run.run.Sensitivity(run.at.index[output][r], output), 1.0, row.data());
          return row.data();
        });
      }
      result.fitted_traces.push_back(ToFittedTrace(rig, trace, run, sensors));
    }
  }
  if (!free.sensors.empty() || !free.fixed_sensors.empty())
    report.notes.push_back("the fitted traces and channel statistics include the fitted sensor gains, "
                           "offsets, delays and clock offsets; --out-model writes them in its [sensors] table");

  // Which unmeasured channel would resolve the null directions (a simulated check).
  const UncertaintyOptions uopt;
  const std::vector<std::string> resolving = check.Resolving(uopt.rank_tolerance);
  const RemedyFn remedy = [&](const std::vector<int>& involved) {
    return FixAtMeasuredValue(report, involved) + check.Remedy(resolving) +
           rig.ExtraRemedy(traces.size());
  };
  std::vector<bool> log_coordinate;
  std::vector<double> linear_scale;  // a linear coordinate's directions are in units of half its box
  for (const FitBox& box : free.boxes) {
    log_coordinate.push_back(box.coordinate == FitCoordinate::kLog);
    linear_scale.push_back(0.5 * (box.upper - box.lower));
  }
  ComputeUncertainty(search.problem.get(), search.theta.data(), log_coordinate, remedy, uopt, &report,
                     linear_scale);
  FlagBounds(free, &report);
  FlagMisfit(true, &report);
  WarnOnDisagreeingStarts(search.best, &report);
  bool estimated = false;
  for (const ChannelStatistics& c : report.channels) estimated |= c.sigma_estimated;
  CheckIntegration(IntegrationShift(rig, build, *search.problem, search.theta, options.rtol,
                                    estimated ? std::sqrt(report.residual_variance) : 1.0, &cheap_trials),
                   options.rtol, &report);
  if (!profiled.empty()) {
    ProfileStart at{&free.boxes, search.theta, report.final_cost, &report, 0.0, ""};
    at.threshold = ProfileThreshold(options.profile.level, estimated, report.final_cost, residuals, P, &at.rule);
    // A profile point's solve starts close to its optimum: most of its trial steps end it (the
    // function tolerance) or are rejected. Where the rig's forward run is exact they cost that
    // run alone, without Ceres' line search, which would ask for the Jacobian at each of them.
    LeastSquaresOptions profile_solver = options;
    cheap_trials = rig.Description().forward_run_is_exact;
    if (cheap_trials) profile_solver.line_search = false;
    report.profiles = ProfileLikelihoods(build, at, profiled, options.profile, profile_solver, options.threads,
                                         &report.identifiability, &report.notes, progress);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return result;
}

PredictedPrecision PredictPrecision(Rig& rig, std::vector<TraceData> traces, const TraceIdentifyOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  if (traces.empty()) throw InputError("give at least one experiment trace");
  if (!options.initial_state.empty()) throw InputError("--initial-state: a planned experiment starts at the rig's start");
  FreeSet free = ResolveFree(rig, options, traces);
  std::vector<std::string> notes;
  AssignNoise(rig, traces, options.noise, &notes);
  for (const TraceData& trace : traces)
    for (const MeasuredChannel& ch : trace.channels)
      if (ch.sigma_estimated) throw InputError("give the noise of channel " + ch.name + " (it cannot be estimated from a plan)");
  rig.Prepare(traces, options.rtol, &notes);
  const size_t P = free.size();
  std::vector<double> theta;
  for (const FitBox& box : free.boxes) theta.push_back(box.ToTheta(box.start));
  const RobustResidual plain("none", 1.0);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(P), static_cast<Eigen::Index>(P));
  for (size_t k = 0; k < traces.size(); ++k) {
    TraceCost cost(rig, traces[k], k, free, plain, SharedSchedule(rig, traces[k], free));
    const size_t n = static_cast<size_t>(cost.num_residuals());
    std::vector<double> r(n), jac(n * P);
    const double* params[] = {theta.data()};
    double* jacobians[] = {jac.data()};
    if (!cost.Evaluate(params, r.data(), jacobians))
      throw SolverError("the model (" + rig.ModelFile() + ") cannot be simulated for the planned " + traces[k].file);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        jac.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(P));
    F += J.transpose() * J;
  }
  // In the directions' units: φ = θ for a log coordinate, θ / (half the box) for a linear one.
  Eigen::VectorXd d(static_cast<Eigen::Index>(P));
  for (size_t j = 0; j < P; ++j) {
    const FitBox& box = free.boxes[j];
    d[static_cast<Eigen::Index>(j)] = box.coordinate == FitCoordinate::kLog ? 1.0 : 0.5 * (box.upper - box.lower);
  }
  const Eigen::MatrixXd Fphi = d.asDiagonal() * F * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Fphi);
  const Eigen::VectorXd lambda = eig.eigenvalues();  // ascending; λ = s² of J_φ
  const double largest = lambda.size() ? lambda.maxCoeff() : 0.0, tolerance = 1e-7;
  PredictedPrecision out;
  out.names = FreeNames(free);
  std::vector<bool> null(P, false);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(P), static_cast<Eigen::Index>(P));
  out.e_score = lambda.size() ? std::max(lambda[0], 0.0) : 0.0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const Eigen::VectorXd v = eig.eigenvectors().col(i);
    if (!(lambda[i] > tolerance * tolerance * largest)) {  // σ_v < rank_tolerance σ_max
      for (Eigen::Index j = 0; j < v.size(); ++j) null[static_cast<size_t>(j)] = null[static_cast<size_t>(j)] || std::fabs(v[j]) > 0.1 * v.cwiseAbs().maxCoeff();
      out.d_score = -HUGE_VAL;
      out.a_score = HUGE_VAL;
      continue;
    }
    cov += v * v.transpose() / lambda[i];
    if (std::isfinite(out.d_score)) out.d_score += std::log(lambda[i]);
    if (std::isfinite(out.a_score)) out.a_score += 1.0 / lambda[i];
  }
  const std::vector<double> start = [&] {
    std::vector<double> v;
    for (const FitBox& box : free.boxes) v.push_back(box.start);
    return v;
  }();
  for (size_t j = 0; j < P; ++j) {
    const size_t s = free.slots.size(), n = s + free.sensors.size();
    out.units.push_back(j < s ? free.slots[j].unit : j < n ? free.sensors[j - s].unit : free.initial[j - n].unit);
    out.values.push_back(start[j]);
    const double sd_phi = std::sqrt(cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)));
    const double sd_theta = sd_phi * d[static_cast<Eigen::Index>(j)];
    out.std_error.push_back(null[j] ? std::nullopt
                                    : std::optional(free.boxes[j].coordinate == FitCoordinate::kLog ? start[j] * sd_theta : sd_theta));
  }
  // Correlations do not depend on the coordinates' scale: F⁻¹ normalised by its diagonal.
  out.correlation.assign(P, std::vector<std::optional<double>>(P));
  for (size_t i = 0; i < P; ++i)
    for (size_t j = 0; j < P; ++j) {
      const auto I = static_cast<Eigen::Index>(i), J = static_cast<Eigen::Index>(j);
      if (!null[i] && !null[j] && cov(I, I) > 0.0 && cov(J, J) > 0.0)
        out.correlation[i][j] = cov(I, J) / std::sqrt(cov(I, I) * cov(J, J));
    }
  return out;
}

TraceIdentifyResult ValidateTraces(Rig& rig, std::vector<TraceData> traces, const TraceModelOptions& options,
                                   const FreeParameters& p) {
  const auto t_begin = std::chrono::steady_clock::now();
  if (traces.empty()) throw InputError("give at least one --trace");
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  TraceIdentifyResult result;
  FitReport& report = result.report;
  for (const TraceData& trace : traces)
    report.notes.insert(report.notes.end(), trace.notes.begin(), trace.notes.end());
  const std::vector<std::pair<SensorParameter, double>> fixed = FixedSensors(rig, options.sensors, traces);
  const std::vector<Sensor> sensors = SensorsAt(fixed, rig.Description().outputs.size());
  AssignNoise(rig, traces, options.noise, &report.notes);
  rig.Prepare(traces, options.rtol, &report.notes);
  for (const ParameterSlot& s : rig.Parameters()) {
    const auto given = std::find_if(p.slots.begin(), p.slots.end(), [&](const ParameterSlot& f) { return f.slot == s.slot; });
    const double v = given == p.slots.end() ? rig.Value(s.slot) : p.values[static_cast<size_t>(given - p.slots.begin())];
    report.parameters.push_back({s.name, s.unit, v, v, std::nullopt, true, true, ""});
  }
  for (const auto& [sp, value] : fixed)
    report.parameters.push_back({sp.name, sp.unit, value, value, std::nullopt, true, true, ""});
  for (const TraceData& trace : traces) {
    RowRun run;
    try {
      run = SimulateRows(rig, trace, p, sensors, false);
    } catch (const SolverError& e) {
      throw SolverError("the model (" + rig.ModelFile() + ") cannot be simulated for " + trace.file +
                        ": " + e.what());
    }
    for (const MeasuredChannel& ch : trace.channels) {
      auto predicted = [&](size_t k) { return run.Measured(ch, k, sensors[ch.output], {}, nullptr); };
      report.channels.push_back(ChannelFitStatistics(trace.file, ch, predicted));
      report.channels.back().goodness = Goodness(trace, ch, predicted, 0.0);
      report.residuals += ch.values.size();
    }
    result.fitted_traces.push_back(ToFittedTrace(rig, trace, run, sensors));
  }
  FlagMisfit(false, &report);
  report.converged = true;
  report.termination = "VALIDATION";
  report.message = "the model's prediction of traces it was not fitted to (no parameter fitted)";
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return result;
}

}  // namespace maglev::identify
