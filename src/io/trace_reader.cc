#include "io/trace_reader.h"

#include <algorithm>
#include <sstream>

#include "common/errors.h"
#include "io/csv.h"
#include "rig/registry.h"

namespace maglev {
namespace {

bool IsColumnOf(const RigDescription& rig, const std::string& name) {
  if (name == rig.input) return true;
  return std::any_of(rig.outputs.begin(), rig.outputs.end(),
                     [&](const OutputInfo& o) { return o.name == name; });
}

// The registered rig other than `rig` that has column `name`, if any.
const RigDescription* OtherRigWithColumn(const RigDescription& rig, const std::string& name) {
  for (const RigEntry& e : RegisteredRigs())
    if (e.description.system != rig.system && IsColumnOf(e.description, name))
      return &e.description;
  return nullptr;
}

std::vector<MeasuredChannel> ReadChannels(const CsvTable& table, const RigDescription& rig) {
  std::vector<MeasuredChannel> channels;
  for (size_t c = 0; c < rig.outputs.size(); ++c) {
    const OutputInfo& info = rig.outputs[c];
    const auto column = table.Find(info.name);
    if (!info.measurable || !column) continue;
    MeasuredChannel ch;
    ch.name = info.name;
    ch.unit = info.unit;
    ch.output = c;
    for (size_t r = 0; r < table.rows(); ++r) {
      if (!table.present[*column][r]) continue;
      ch.rows.push_back(r);
      ch.values.push_back(table.columns[*column][r]);
    }
    if (ch.rows.size() < kMinChannelSamples) {
      std::ostringstream os;
      os << table.file << ": column '" << info.name << "' has " << ch.rows.size()
         << " samples, too few to fit and to estimate its noise (need at least "
         << kMinChannelSamples << ")";
      throw InputError(os.str());
    }
    channels.push_back(std::move(ch));
  }
  return channels;
}

// The rows of column `c` where it is given, against column `tc`.
std::shared_ptr<Waveform> InputSamples(const CsvTable& table, size_t tc, size_t c) {
  auto w = std::make_shared<Waveform>();
  w->source = table.file;
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[c][r]) continue;
    w->t.push_back(table.columns[tc][r]);
    w->v.push_back(table.columns[c][r]);
  }
  if (w->t.size() < 2)
    throw InputError(table.file + ": column '" + table.names[c] + "' has fewer than 2 samples");
  return w;
}

}  // namespace

std::shared_ptr<Waveform> ReadInputWaveform(const std::string& path, const std::string& column) {
  const CsvTable table = ReadCsv(path);
  const size_t tc = table.Require("t"), c = table.Require(column);
  table.RequireStrictlyIncreasing(tc);
  return InputSamples(table, tc, c);
}

TraceData ReadTrace(const std::string& path, const RigDescription& rig) {
  const CsvTable table = ReadCsv(path);
  TraceData out;
  out.file = path;
  const size_t tc = table.Require("t");
  table.RequireStrictlyIncreasing(tc);
  out.t = table.columns[tc];
  std::string predicted;
  for (const OutputInfo& o : rig.outputs)
    if (o.measurable) predicted += (predicted.empty() ? "" : ", ") + o.name;
  for (const std::string& name : table.names) {
    if (name == "t" || name == rig.input) continue;
    const auto own = std::find_if(rig.outputs.begin(), rig.outputs.end(),
                                  [&](const OutputInfo& o) { return o.name == name; });
    if (own != rig.outputs.end() && own->measurable) continue;
    if (own == rig.outputs.end())
      if (const RigDescription* other = OtherRigWithColumn(rig, name))
        throw InputError(path + ": column '" + name + "' is a " + other->system + " channel; the " +
                         rig.system + " model has no such channel (it predicts " + predicted +
                         ", driven by " + rig.input + ")");
    out.notes.push_back(path + ": column '" + name + "' is not a measured channel of the " +
                        rig.system + " model; ignored");
  }
  out.channels = ReadChannels(table, rig);
  if (out.channels.empty())
    throw InputError(path + ": no measured channel (" + predicted + ") to fit");
  const auto ic = table.Find(rig.input);
  if (!ic) {
    if (rig.input_required)
      throw InputError(path + ": no column '" + rig.input + "': the " + rig.system +
                       " identification is driven by its measured input " + rig.input);
    return out;
  }
  std::shared_ptr<Waveform> w = InputSamples(table, tc, *ic);
  w->FitCubicSpline();
  const double t0 = w->t.front(), t1 = w->t.back();
  for (const MeasuredChannel& ch : out.channels)
    for (size_t r : ch.rows)
      if (out.t[r] < t0 || out.t[r] > t1) {
        std::ostringstream os;
        os << path << ":" << table.lines[r] << ": '" << ch.name << "' sampled at t = " << out.t[r]
           << " s, outside the span of the measured input " << rig.input << " [" << t0 << ", "
           << t1 << "] s";
        throw InputError(os.str());
      }
  out.input = w;
  return out;
}

}  // namespace maglev
