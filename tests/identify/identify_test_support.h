// Synthetic measurements for the identification tests: a simulated switch-on transient of a
// known model, with seeded noise and a 120 fps camera channel, written as a trace CSV the
// way `maglev simulate --noise` writes it.
#pragma once

#include <string>
#include <vector>

#include "identify/measurement_noise.h"
#include "identify/trace_identification.h"
#include "io/trace_reader.h"
#include "io/csv.h"
#include "ring/ring_model.h"
#include "ring/ring_rig.h"
#include "ring/ring_simulation.h"
#include "test_support.h"

namespace maglev::testing {

inline RingModel Table1() { return LoadRingModel(SourcePath("datasets/thomson_ring/maximov2020.toml")); }

// Table 1 with R1, l1, R2, beta and the M(z) parameters moved by a few per cent: the "truth"
// the fits must find when they start from Table 1 (as datasets/thomson_ring/traces/truth.toml).
inline RingModel PerturbedTruth() {
  RingModel m = Table1();
  m.parameters[kR1] = 10.6;
  m.parameters[kL1] = 35.2e-3;
  m.parameters[kR2] = 64.5e-6;
  m.parameters[kBeta] = 0.45;
  m.parameters[kMz0] = 445e-6;
  m.parameters[kMz1] = 95e-6;
  m.parameters[kMz2] = 4.95;
  m.parameters[kMz3] = 21.5;
  return m;
}

struct TraceSpec {
  double V_rms = 120.0;
  double duration = 1.0;
  double rate = 5000.0;
  std::string noise = "i1=0.05,v=0.2,z=0.001";
  uint64_t seed = 1;
  double z_rate = 120.0;
  std::vector<std::string> channels = {"v", "i1", "z"};
};

// Simulates `truth` and writes the noisy trace to `path`.
inline std::string WriteSyntheticTrace(const RingModel& truth, const TraceSpec& spec,
                                       const std::string& path) {
  RingModel m = truth;
  m.supply.V_rms = spec.V_rms;
  RingSimulationOptions so;
  so.duration = spec.duration;
  so.rate = spec.rate;
  so.ode.rtol = 1e-9;
  so.ode.atol = {1e-11};
  const RingSimulationResult r = SimulateRing(m, so);
  identify::MeasurementOptions mo;
  if (!spec.noise.empty()) mo.noise = identify::ParseChannelValues(spec.noise, "noise");
  mo.seed = spec.seed;
  mo.z_rate = spec.z_rate;
  mo.channels = spec.channels;
  const identify::MeasuredColumns c = identify::Measure(r.trace, mo);
  WriteCsv(path, c.names, c.columns);
  return path;
}

// The ring rig's trace reader, defaults and identification for a model built in code.
inline TraceData LoadRingTrace(const std::string& path) {
  return ReadTrace(path, RingRigEntry().description);
}
inline identify::TraceIdentifyOptions RingOptions() {
  return identify::DefaultIdentifyOptions(RingRigEntry().description);
}
inline identify::TraceIdentifyResult IdentifyRing(const RingModel& model, std::vector<TraceData> traces,
                                                  const identify::TraceIdentifyOptions& options) {
  RingRig rig(model);
  return identify::IdentifyTraces(rig, std::move(traces), options);
}

}  // namespace maglev::testing
