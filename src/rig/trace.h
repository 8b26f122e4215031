// A measured trace as every rig's identification sees it: the time base, the measured input
// that drives the model (a supply voltage), and the channels the model predicts, each with
// the rows where it was sampled and its noise level.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/waveform.h"

namespace maglev {

struct MeasuredChannel {
  std::string name;  // the rig's output name: "i1", "z", "x", ...
  std::string unit;  // SI
  size_t output = 0;  // index into the rig's outputs (RigDescription::outputs)
  std::vector<size_t> rows;  // trace rows where the channel was sampled
  std::vector<double> values;
  double sigma = 0.0;            // noise standard deviation used as weight
  bool sigma_estimated = false;
};

struct TraceData {
  std::string file;
  std::vector<double> t;                  // s, every row
  std::shared_ptr<const Waveform> input;  // the measured input column; null if absent
  std::vector<MeasuredChannel> channels;  // at least one
  std::map<std::string, double> settings;  // per-trace settings of the rig ("V_rms")
  // One experiment from several files (io/trace_reader.h): each file but the reference one is
  // a clock of its own, by name (its file stem: "camera"), with the channels it gave ({"z"}).
  std::map<std::string, std::vector<std::string>> clocks;
  std::vector<std::string> notes;         // e.g. ignored columns
};

}  // namespace maglev
