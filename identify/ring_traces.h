// Measured traces for identification: the CSV of design.md (columns t, the measured supply
// and the channels the model predicts; an empty cell = not sampled), split into the supply and
// the channels, each with its sample rows and noise level. The jumping ring's layout (v; i1,
// i2, z) is here; the tuned-LC one (e; i, x) in lc_identification.h reads through the same
// ReadTraceColumns, as both fits share the channel, schedule and noise helpers below.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "results/fit_report.h"
#include "io/csv.h"
#include "ring/ring_model.h"

namespace maglev::identify {

// A channel of the ring model that a trace can measure.
struct RingChannelInfo {
  const char* name;  // CSV column
  const char* unit;
  int state;         // RingState index it observes
};
const std::vector<RingChannelInfo>& RingChannels();  // i1 [A], i2 [A], z [m]

struct MeasuredChannel {
  RingChannelInfo info;
  std::vector<size_t> rows;   // trace rows where the channel was sampled
  std::vector<double> values;
  double sigma = 0.0;            // noise standard deviation used as weight
  bool sigma_estimated = false;
};

struct RingTraceData {
  std::string file;
  std::vector<double> t;                    // s, every row
  std::shared_ptr<const Waveform> v;        // measured supply voltage, if column v exists
  std::optional<double> V_rms;              // the supply of a trace without v
  std::vector<MeasuredChannel> channels;    // at least one
  std::vector<std::string> notes;           // e.g. ignored columns
};

// Minimum samples per measured channel (the noise estimate needs a few dozen).
constexpr size_t kMinChannelSamples = 20;

// How a rig's trace CSV is read: the measured supply column that drives the model, the
// channels the model predicts, and the other rig's columns (an input error naming them).
struct TraceLayout {
  const char* rig;                               // "thomson_ring"
  const char* supply;                            // "v"
  const std::vector<RingChannelInfo>& channels;  // RingChannels()
  const char* other_rig;                         // "tuned_lc"
  std::vector<std::string> other_columns;        // {"e", "i", "x"}
};

struct TraceColumns {
  std::vector<double> t;                  // s, every row
  std::vector<MeasuredChannel> channels;  // at least one
  std::shared_ptr<Waveform> supply;       // the supply column as a cubic spline; null if absent
  std::vector<std::string> notes;         // ignored columns
};

// Reads `path` by `layout`. InputError (naming the file, and the line where there is one) for:
// no t column or t not strictly increasing, another rig's column, no measured channel, fewer
// than kMinChannelSamples samples in a channel, fewer than 2 samples of the supply, a channel
// sampled outside the span of the supply. Unknown columns are ignored with a note.
TraceColumns ReadTraceColumns(const std::string& path, const TraceLayout& layout);

// Reads a trace. InputError (naming the file, and the line where there is one) for: no t
// column or t not strictly increasing, a tuned_lc channel (e, i, x), no measured channel,
// fewer than kMinChannelSamples samples in a channel, fewer than 2 samples of v, a
// measured channel sampled outside the span of v. Unknown columns are ignored with a note.
RingTraceData LoadRingTrace(const std::string& path);

// Noise standard deviation of a smoothly varying, uniformly sampled signal from its
// high-frequency content: 4th differences d_k = y_k − 4y_{k+1} + 6y_{k+2} − 4y_{k+3} + y_{k+4}
// of white noise have variance 70 σ², and the signal's share is O((ωΔt)⁴); the median
// absolute difference makes it robust to the few samples around lift-off:
//   σ₀ = 1.4826 · median|d|, then σ̂ = RMS(d over |d| <= 4 σ₀) / √70.
double EstimateNoise(const std::vector<double>& values);

// The columns of `table` that are channels of the model, with their sampled rows. InputError
// (naming the file) for a channel with fewer than kMinChannelSamples samples.
std::vector<MeasuredChannel> ReadChannels(const CsvTable& table,
                                          const std::vector<RingChannelInfo>& model_channels);

// Output times of a trace — its first row (where the model starts), then every row where some
// channel is sampled — and, per channel, the index of each of its samples among those times.
struct TraceSchedule {
  std::vector<double> times;
  std::vector<std::vector<size_t>> index;  // index[c][k]
  size_t residuals = 0;
};
TraceSchedule MakeSchedule(const std::vector<double>& t,
                           const std::vector<MeasuredChannel>& channels);

// Sets ch.sigma to the user's --noise value for its channel, or else estimates it from the data
// (EstimateNoise, floored at 1e-6 of the channel's rms for noise-free data) and returns a note
// saying so, with `caveat` appended. Used by the ring and the tuned-LC fits alike.
std::optional<std::string> AssignChannelNoise(MeasuredChannel& ch,
                                              const std::map<std::string, double>& given,
                                              const std::string& file,
                                              const std::string& caveat = "");

// Fit statistics of channel `ch` of trace `file`: predicted(k) is the model at its k-th sample.
ChannelStatistics ChannelFitStatistics(const std::string& file, const MeasuredChannel& ch,
                                       const std::function<double(size_t k)>& predicted);

// The model's channels that no trace measures, in `model_channels` order.
// Trace: any type with a `channels` vector of MeasuredChannel (RingTraceData, LcTraceData).
template <typename Trace>
std::vector<RingChannelInfo> UnmeasuredChannels(const std::vector<Trace>& traces,
                                                const std::vector<RingChannelInfo>& model_channels) {
  std::vector<RingChannelInfo> missing;
  for (const RingChannelInfo& info : model_channels) {
    bool measured = false;
    for (const Trace& trace : traces)
      for (const MeasuredChannel& ch : trace.channels)
        measured |= ch.info.name == std::string(info.name);
    if (!measured) missing.push_back(info);
  }
  return missing;
}

}  // namespace maglev::identify
