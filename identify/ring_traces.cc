#include "identify/ring_traces.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "io/csv.h"
#include "ring/ring_dynamics.h"

namespace maglev::identify {

const std::vector<RingChannelInfo>& RingChannels() {
  static const std::vector<RingChannelInfo> channels = {
      {"i1", "A", kI1}, {"i2", "A", kI2}, {"z", "m", kZ}};
  return channels;
}

TraceColumns ReadTraceColumns(const std::string& path, const TraceLayout& layout) {
  const CsvTable table = ReadCsv(path);
  TraceColumns out;
  const size_t tc = table.Require("t");
  table.RequireStrictlyIncreasing(tc);
  out.t = table.columns[tc];
  std::string predicted;
  for (const RingChannelInfo& c : layout.channels)
    predicted += (predicted.empty() ? "" : ", ") + std::string(c.name);
  for (const std::string& name : table.names) {
    if (name == "t" || name == layout.supply) continue;
    const auto& other = layout.other_columns;
    if (std::find(other.begin(), other.end(), name) != other.end())
      throw InputError(path + ": column '" + name + "' is a " + layout.other_rig + " channel; the " +
                       layout.rig + " model has no such channel (it predicts " + predicted +
                       ", driven by " + layout.supply + ")");
    const auto known = std::find_if(layout.channels.begin(), layout.channels.end(),
                                    [&](const RingChannelInfo& c) { return name == c.name; });
    if (known == layout.channels.end())
      out.notes.push_back(path + ": column '" + name + "' is not a measured channel of the " +
                          layout.rig + " model; ignored");
  }
  out.channels = ReadChannels(table, layout.channels);
  if (out.channels.empty())
    throw InputError(path + ": no measured channel (" + predicted + ") to fit");
  const auto sc = table.Find(layout.supply);
  if (!sc) return out;
  auto w = std::make_shared<Waveform>();
  w->source = path;
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[*sc][r]) continue;
    w->t.push_back(out.t[r]);
    w->v.push_back(table.columns[*sc][r]);
  }
  if (w->t.size() < 2)
    throw InputError(path + ": column '" + layout.supply + "' has fewer than 2 samples");
  w->FitCubicSpline();  // see Waveform: linear interpolation would bias the impedances
  const double t0 = w->t.front(), t1 = w->t.back();
  for (const MeasuredChannel& ch : out.channels)
    for (size_t r : ch.rows)
      if (out.t[r] < t0 || out.t[r] > t1) {
        std::ostringstream os;
        os << path << ":" << table.lines[r] << ": '" << ch.info.name << "' sampled at t = "
           << out.t[r] << " s, outside the span of the measured supply " << layout.supply << " ["
           << t0 << ", " << t1 << "] s";
        throw InputError(os.str());
      }
  out.supply = w;
  return out;
}

RingTraceData LoadRingTrace(const std::string& path) {
  TraceColumns columns = ReadTraceColumns(
      path, {"thomson_ring", "v", RingChannels(), "tuned_lc", {"e", "i", "x"}});
  RingTraceData trace;
  trace.file = path;
  trace.t = std::move(columns.t);
  trace.channels = std::move(columns.channels);
  trace.v = std::move(columns.supply);
  trace.notes = std::move(columns.notes);
  return trace;
}

double EstimateNoise(const std::vector<double>& y) {
  if (y.size() < 5) return NAN;
  std::vector<double> d(y.size() - 4);
  for (size_t k = 0; k + 4 < y.size(); ++k)
    d[k] = std::fabs(y[k] - 4.0 * y[k + 1] + 6.0 * y[k + 2] - 4.0 * y[k + 3] + y[k + 4]);
  std::vector<double> sorted = d;
  auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double robust = 1.4826 * *mid;  // sd of d from its median absolute value
  // Refined: the RMS of the differences within 4 robust sds (Gaussian efficiency ~100 %
  // instead of the median's 37 %; the cut loses 6e-5 of a Gaussian's mass).
  double sum = 0.0;
  size_t used = 0;
  for (double x : d)
    if (x <= 4.0 * robust) {
      sum += x * x;
      ++used;
    }
  if (used == 0 || !(robust > 0.0)) return robust / std::sqrt(70.0);
  return std::sqrt(sum / static_cast<double>(used) / 70.0);
}

std::vector<MeasuredChannel> ReadChannels(const CsvTable& table,
                                          const std::vector<RingChannelInfo>& model_channels) {
  std::vector<MeasuredChannel> channels;
  for (const RingChannelInfo& info : model_channels) {
    const auto column = table.Find(info.name);
    if (!column) continue;
    MeasuredChannel ch;
    ch.info = info;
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

TraceSchedule MakeSchedule(const std::vector<double>& t,
                           const std::vector<MeasuredChannel>& channels) {
  std::set<size_t> rows;
  for (const MeasuredChannel& ch : channels) rows.insert(ch.rows.begin(), ch.rows.end());
  TraceSchedule s;
  std::vector<size_t> position(t.size(), 0);
  s.times.push_back(t.front());
  for (size_t r : rows) {
    if (r != 0) s.times.push_back(t[r]);
    position[r] = s.times.size() - 1;
  }
  for (const MeasuredChannel& ch : channels) {
    std::vector<size_t> idx;
    for (size_t r : ch.rows) idx.push_back(position[r]);
    s.residuals += idx.size();
    s.index.push_back(std::move(idx));
  }
  return s;
}

std::optional<std::string> AssignChannelNoise(MeasuredChannel& ch,
                                              const std::map<std::string, double>& given,
                                              const std::string& file, const std::string& caveat) {
  if (const auto it = given.find(ch.info.name); it != given.end()) {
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
  os << file << ": noise of " << ch.info.name << " estimated from 4th differences as " << ch.sigma
     << " " << ch.info.unit << caveat;
  const double floor = 1e-6 * rms;
  if (!(ch.sigma > floor)) {
    ch.sigma = floor > 0.0 ? floor : 1e-12;
    os << "; the data look noise-free, so sigma = 1e-6 rms = " << ch.sigma << " is used";
  }
  return os.str();
}

ChannelStatistics ChannelFitStatistics(const std::string& file, const MeasuredChannel& ch,
                                       const std::function<double(size_t k)>& predicted) {
  ChannelStatistics st;
  st.source = file;
  st.channel = ch.info.name;
  st.unit = ch.info.unit;
  st.samples = ch.values.size();
  st.sigma = ch.sigma;
  st.sigma_estimated = ch.sigma_estimated;
  double sse = 0.0, sy = 0.0;
  for (size_t k = 0; k < ch.values.size(); ++k) {
    const double d = predicted(k) - ch.values[k];
    sse += d * d;
    sy += ch.values[k] * ch.values[k];
  }
  const auto n = static_cast<double>(st.samples);
  st.rms_residual = std::sqrt(sse / n);
  st.chi2_per_sample = sse / (ch.sigma * ch.sigma * n);
  st.relative_l2 = sy > 0.0 ? std::sqrt(sse / sy) : NAN;
  return st;
}

}  // namespace maglev::identify
