#include "identify/experiment_plan.h"

#include <algorithm>
#include <cmath>
#include <random>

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

std::vector<CandidateOutcome> PlanExperiments(Rig& rig, const std::vector<CandidateExperiment>& candidates,
                                              const std::vector<std::string>& free, double rtol, int verify,
                                              uint64_t seed, Progress* progress) {
  std::vector<CandidateOutcome> out;
  size_t step = 0;
  const size_t steps = candidates.size() * static_cast<size_t>(1 + verify);
  for (const CandidateExperiment& c : candidates) {
    TraceIdentifyOptions o = DefaultIdentifyOptions(rig.Description());
    o.rtol = rtol;
    o.free = free;
    o.noise = c.noise;
    o.starts = 1;
    CandidateOutcome r;
    r.name = c.name;
    const std::vector<TraceData> traces = CandidateTraces(rig, c);
    r.predicted = PredictPrecision(rig, traces, o);
    if (progress) progress->Update(static_cast<double>(++step) / static_cast<double>(steps), c.name + ": predicted");
    // Replicates: the model's outputs at the planned rows plus seeded N(0, σ²) noise, fitted
    // from the model's values as an identification would be.
    std::vector<double> sum(r.predicted.names.size(), 0.0), sum2 = sum;
    std::mt19937_64 rng(seed);
    // The noise-free model at the planned rows, the same for every replicate.
    std::vector<TraceData> prepared = traces;
    std::vector<FittedTrace> model;
    if (verify > 0) {
      std::vector<std::string> notes;
      rig.Prepare(prepared, rtol, &notes);
      for (const TraceData& t : prepared) model.push_back(SimulateTrace(rig, t, {}));
    }
    for (int k = 0; k < verify; ++k) {
      std::vector<TraceData> noisy = prepared;
      for (size_t i = 0; i < noisy.size(); ++i)
        for (MeasuredChannel& ch : noisy[i].channels) {
          std::normal_distribution<double> noise(0.0, ch.sigma);
          for (size_t s = 0; s < ch.rows.size(); ++s) ch.values[s] = model[i].columns[1 + ch.output][ch.rows[s]] + noise(rng);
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
