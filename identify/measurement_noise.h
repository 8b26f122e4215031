// Synthetic measurements from a simulated trace (`maglev simulate --noise`): seeded Gaussian
// noise per channel, the ring's camera channel z decimated to its frame rate (the other rows
// left empty, "not sampled"), and a choice of recorded columns.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ring/ring_simulation.h"
#include "tuned_lc/simulation.h"

namespace maglev::identify {

// "i1=0.05,z=0.001" → {i1: 0.05, z: 0.001}. InputError naming `option` for a malformed pair,
// a repeated name or a non-finite value.
std::map<std::string, double> ParseChannelValues(const std::string& spec, const std::string& option);

struct MeasurementOptions {
  // channel → standard deviation: ring v [V], i1, i2 [A], z [m], zdot [m/s]; tuned_lc e [V],
  // i [A], x [m]
  std::map<std::string, double> noise;
  uint64_t seed = 1;                    // std::mt19937_64 seed; same seed, same noise
  double z_rate = 0.0;                  // ring: camera frame rate for z and zdot, Hz; 0: every row
  std::vector<std::string> channels;    // columns to write besides t; empty: all of them
};

struct MeasuredColumns {
  std::vector<std::string> names;            // "t" first
  std::vector<std::vector<double>> columns;  // NaN = not sampled (written as an empty cell)
};

// InputError for unknown channel names, negative noise or a z_rate above the trace's rate
// (or any z_rate for a tuned_lc trace, which has no camera channel).
MeasuredColumns Measure(const RingTrace& trace, const MeasurementOptions& options);
MeasuredColumns Measure(const TunedLcTrace& trace, const MeasurementOptions& options);

}  // namespace maglev::identify
