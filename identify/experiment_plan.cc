#include "identify/experiment_plan.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "common/progress.h"

namespace maglev::identify {

std::vector<TraceData> CandidateTraces(const Rig& rig, const CandidateExperiment& c) {
  const RigDescription& d = rig.Description();
  if (d.input_required)
    throw InputError("candidate '" + c.name + "': the " + d.system + " rig is driven by a measured " + d.input +
                     "; plans are for rigs driven by a setting (the ring's V_rms)");
  if (c.V_rms.empty()) throw InputError("candidate '" + c.name + "': give V_rms (one trace per value)");
  if (!(c.duration > 0.0) || !(c.rate > 0.0) || c.duration * c.rate > 1e7)
    throw InputError("candidate '" + c.name + "': duration and rate must be > 0 (and at most 1e7 rows)");
  if (c.noise.empty()) throw InputError("candidate '" + c.name + "': give the noise of every measured channel");
  for (const auto& [name, rate] : c.rates)
    if (!c.noise.count(name) || !(rate > 0.0) || rate > c.rate)
      throw InputError("candidate '" + c.name + "': rates." + name + " must be a measured channel's rate in (0, rate]");
  std::vector<TraceData> traces;
  const auto rows = static_cast<size_t>(std::llround(c.duration * c.rate)) + 1;
  for (int rep = 0; rep < c.repeats; ++rep)
    for (double V : c.V_rms) {
      TraceData t;
      t.file = c.name + " at " + std::to_string(V) + " V" + (c.repeats > 1 ? " #" + std::to_string(rep + 1) : "");
      for (size_t k = 0; k < rows; ++k) t.t.push_back(static_cast<double>(k) / c.rate);
      t.settings["V_rms"] = V;
      for (const auto& [name, sd] : c.noise) {
        const auto out = std::find_if(d.outputs.begin(), d.outputs.end(), [&](const OutputInfo& o) { return o.name == name; });
        if (out == d.outputs.end() || !out->measurable)
          throw InputError("candidate '" + c.name + "': the " + d.system + " rig has no measurable channel '" + name + "'");
        MeasuredChannel ch{name, out->unit, static_cast<size_t>(out - d.outputs.begin()), {}, {}, sd, false};
        const auto own = c.rates.find(name);
        double next = 0.0;
        for (size_t k = 0; k < rows; ++k)
          if (own == c.rates.end() || t.t[k] >= next - 1e-12) {
            ch.rows.push_back(k);
            ch.values.push_back(0.0);
            if (own != c.rates.end()) next += 1.0 / own->second;
          }
        t.channels.push_back(ch);
      }
      traces.push_back(std::move(t));
    }
  return traces;
}

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

// The shortest decimal form that reads back as `v` (a pasted block must be the same experiment:
// the search's choice may sit on a limit).
std::string ExactNum(double v) {
  std::string text;
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream os;
    os << std::setprecision(digits) << v;
    text = os.str();
    if (std::stod(text) == v) break;
  }
  return text;
}

// "i1=0.05,z=0.001"
std::string ChannelList(const std::map<std::string, double>& m) {
  std::string out;
  for (const auto& [name, v] : m) out += (out.empty() ? "" : ",") + name + "=" + ExactNum(v);
  return out;
}

// The candidate's traces prepared for the rig, with the model's noise-free outputs as values.
std::vector<TraceData> NoiseFreeTraces(Rig& rig, const CandidateExperiment& c, double rtol,
                                       std::vector<FittedTrace>* model) {
  std::vector<TraceData> traces = CandidateTraces(rig, c);
  std::vector<std::string> notes;
  rig.Prepare(traces, rtol, &notes);
  for (TraceData& t : traces) {
    FittedTrace m = SimulateTrace(rig, t, {});
    for (MeasuredChannel& ch : t.channels)
      for (size_t s = 0; s < ch.rows.size(); ++s) ch.values[s] = m.columns[1 + ch.output][ch.rows[s]];
    if (model) model->push_back(std::move(m));
  }
  return traces;
}

TraceIdentifyOptions PlanIdentifyOptions(const Rig& rig, const CandidateExperiment& c, const PlanOptions& options) {
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig.Description());
  o.rtol = options.rtol;
  o.free = options.free;
  o.noise = c.noise;
  o.starts = 1;
  return o;
}

}  // namespace

std::string DescribeCandidate(const CandidateExperiment& c) {
  std::ostringstream os;
  os << c.V_rms.size() << (c.V_rms.size() == 1 ? " trace" : " traces") << " at ";
  for (size_t k = 0; k < c.V_rms.size(); ++k) os << (k ? ", " : "") << Num(c.V_rms[k]);
  os << " V; " << Num(c.duration) << " s at " << Num(c.rate) << " Hz; ";
  bool first = true;
  for (const auto& [name, sd] : c.noise) {
    os << (first ? "" : ", ") << name << " (sd " << Num(sd) << ")";
    if (const auto r = c.rates.find(name); r != c.rates.end()) os << " at " << Num(r->second) << " Hz";
    first = false;
  }
  if (c.repeats > 1) os << "; repeated " << c.repeats << " times";
  return os.str();
}

std::string CandidateToml(const CandidateExperiment& c) {
  std::ostringstream os;
  os << "[[candidate]]\nname = \"" << c.name << "\"\nV_rms = [";
  for (size_t k = 0; k < c.V_rms.size(); ++k) os << (k ? ", " : "") << ExactNum(c.V_rms[k]);
  os << "]\nduration = " << ExactNum(c.duration) << "\nrate = " << ExactNum(c.rate) << "\nnoise = \"" << ChannelList(c.noise)
     << "\"\n";
  if (!c.rates.empty()) os << "rates = \"" << ChannelList(c.rates) << "\"\n";
  os << "repeats = " << c.repeats << "\n";
  return os.str();
}

std::map<std::string, double> PeakOutputs(Rig& rig, const CandidateExperiment& c, double rtol) {
  CandidateExperiment once = c;
  once.repeats = 1;  // the repeats run the same experiment again
  std::vector<FittedTrace> model;
  NoiseFreeTraces(rig, once, rtol, &model);
  const RigDescription& d = rig.Description();
  std::map<std::string, double> peak;
  for (size_t o = 0; o < d.outputs.size(); ++o) {
    double& p = peak[d.outputs[o].name];
    for (const FittedTrace& m : model)
      for (double v : m.columns[1 + o]) p = std::max(p, std::fabs(v));
  }
  return peak;
}

std::vector<ExpectedProfile> ExpectedProfiles(Rig& rig, const CandidateExperiment& c, const PlanOptions& options,
                                              const std::vector<std::string>& names) {
  if (names.empty()) return {};
  TraceIdentifyOptions o = PlanIdentifyOptions(rig, c, options);
  o.profile.parameters = names;
  o.profile.level = 0.95;
  const FitReport f = IdentifyTraces(rig, NoiseFreeTraces(rig, c, options.rtol, nullptr), o).report;
  std::vector<ExpectedProfile> out;
  for (const ParameterProfile& p : f.profiles.parameters)
    out.push_back({p.name, p.lower.end, p.upper.end, p.lower.termination, p.upper.termination});
  return out;
}

std::vector<CandidateOutcome> PlanExperiments(Rig& rig, const std::vector<CandidateExperiment>& candidates,
                                              const PlanOptions& options, Progress* progress) {
  std::vector<CandidateOutcome> out;
  size_t step = 0;
  const int verify = options.verify;
  const size_t steps = candidates.size() * static_cast<size_t>(1 + verify);
  for (const CandidateExperiment& c : candidates) {
    const TraceIdentifyOptions o = PlanIdentifyOptions(rig, c, options);
    CandidateOutcome r;
    r.name = c.name;
    r.predicted = PredictPrecision(rig, CandidateTraces(rig, c), o);
    if (progress) progress->Update(static_cast<double>(++step) / static_cast<double>(steps), c.name + ": predicted");
    if (options.profile_above) {
      std::vector<std::string> poor;
      for (size_t j = 0; j < r.predicted.names.size(); ++j) {
        const auto& sd = r.predicted.std_error[j];
        if (!sd || *sd > *options.profile_above * std::fabs(r.predicted.values[j])) poor.push_back(r.predicted.names[j]);
      }
      r.profiles = ExpectedProfiles(rig, c, options, poor);
    }
    // Replicates: the model's outputs at the planned rows plus seeded N(0, σ²) noise, fitted
    // from the model's values as an identification would be.
    std::vector<double> sum(r.predicted.names.size(), 0.0), sum2 = sum;
    std::mt19937_64 rng(options.seed);
    // The noise-free model at the planned rows, the same for every replicate.
    const std::vector<TraceData> prepared = verify > 0 ? NoiseFreeTraces(rig, c, options.rtol, nullptr)
                                                       : std::vector<TraceData>{};
    for (int k = 0; k < verify; ++k) {
      std::vector<TraceData> noisy = prepared;
      for (TraceData& t : noisy)
        for (MeasuredChannel& ch : t.channels) {
          std::normal_distribution<double> noise(0.0, ch.sigma);
          for (double& v : ch.values) v += noise(rng);
        }
      ++r.replicates;
      try {
        const FitReport f = IdentifyTraces(rig, noisy, o).report;
        for (size_t j = 0; j < r.predicted.names.size(); ++j) {
          const double v = f.Parameter(r.predicted.names[j]).value;
          sum[j] += v, sum2[j] += v * v;
        }
      } catch (const SolverError&) {
        ++r.failed;
      }
      if (progress) progress->Update(static_cast<double>(++step) / static_cast<double>(steps), c.name + ": replicate fits");
    }
    const int n = r.replicates - r.failed;
    for (size_t j = 0; j < sum.size(); ++j)
      r.achieved.push_back(n >= 3 ? std::optional(std::sqrt(std::max(0.0, (sum2[j] - sum[j] * sum[j] / n) / (n - 1))))
                                  : std::nullopt);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace maglev::identify
