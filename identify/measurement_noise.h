// Synthetic measurements from a simulated trace (`maglev simulate --noise`): seeded Gaussian
// noise per channel, the ring's camera channel z decimated to its frame rate (the other rows
// left empty, "not sampled"), and a choice of recorded columns.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <random>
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

// The same measurement made row by row, as a simulation delivers its samples (`maglev simulate
// --noise ... --out`: memory flat in the duration), bit for bit Measure's columns: each
// channel's noise comes from the generator positioned where Measure's column-by-column draws
// reach that channel, and a camera frame goes to the row nearest its time, decided once the next
// row is known (rows leave one behind).
class MeasurementStream {
 public:
  using Emit = std::function<void(const double* row)>;  // t, then the kept channels; NaN: not sampled
  // `rows` rows at `rate` Hz will be pushed (for the noise generators and the z_rate check).
  // InputError as Measure.
  static MeasurementStream Ring(const MeasurementOptions& options, size_t rows, double rate);
  static MeasurementStream TunedLc(const MeasurementOptions& options, size_t rows, double rate);

  const std::vector<std::string>& names() const { return names_; }  // "t" first
  // One simulated row: t and every channel of the rig (ring v, i1, i2, z, zdot; tuned_lc e, i, x).
  void Push(const double* row, const Emit& emit);
  void Finish(const Emit& emit);  // the last row

 private:
  struct Channel {
    bool keep = false, camera = false;
    double sd = 0.0;
    std::optional<std::mt19937_64> rng;  // positioned at this channel's first draw
    std::normal_distribution<double> noise;
  };
  MeasurementStream(const char* rig, const std::vector<std::string>& channels,
                    const std::vector<std::string>& camera, const MeasurementOptions& options, size_t rows,
                    double rate);
  void Release(const Emit& emit);  // emits the pending row

  std::vector<std::string> names_;
  std::vector<Channel> channels_;
  double frame_step_ = 0.0;       // 1 / z_rate, s; 0: every row is a frame
  double next_frame_ = NAN;       // the next camera frame's time, s
  std::vector<double> pending_;   // the measured row not yet emitted (t, every channel)
  bool have_pending_ = false, pending_frame_ = false;
  double pending_t_ = 0.0;
  std::vector<double> out_;
};

}  // namespace maglev::identify
