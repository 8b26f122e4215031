#include "identify/measurement_noise.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "common/errors.h"

namespace maglev::identify {

std::map<std::string, double> ParseChannelValues(const std::string& spec, const std::string& option) {
  std::map<std::string, double> out;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InputError(option + ": expected name=value pairs separated by commas, got '" + item + "'");
    const std::string name = item.substr(0, eq);
    double value = 0.0;
    try {
      size_t used = 0;
      value = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw InputError(option + ": '" + item.substr(eq + 1) + "' is not a number (in '" + item + "')");
    }
    if (!std::isfinite(value)) throw InputError(option + ": the value of '" + name + "' is not finite");
    if (!out.emplace(name, value).second) throw InputError(option + ": '" + name + "' is given twice");
  }
  if (out.empty()) throw InputError(option + ": no name=value pair given");
  return out;
}

namespace {

const std::vector<std::string> kRingChannels = {"v", "i1", "i2", "z", "zdot"};
const std::vector<std::string> kRingCamera = {"z", "zdot"};
const std::vector<std::string> kTunedLcChannels = {"e", "i", "x"};

// Measure over a whole trace: its rows through the stream.
MeasuredColumns MeasureColumns(MeasurementStream stream, const std::vector<double>& t,
                               const std::vector<const std::vector<double>*>& data) {
  MeasuredColumns out;
  out.names = stream.names();
  out.columns.resize(out.names.size());
  for (auto& c : out.columns) c.reserve(t.size());
  const MeasurementStream::Emit emit = [&](const double* row) {
    for (size_t c = 0; c < out.columns.size(); ++c) out.columns[c].push_back(row[c]);
  };
  std::vector<double> row(1 + data.size());
  for (size_t r = 0; r < t.size(); ++r) {
    row[0] = t[r];
    for (size_t c = 0; c < data.size(); ++c) row[1 + c] = (*data[c])[r];
    stream.Push(row.data(), emit);
  }
  stream.Finish(emit);
  return out;
}

// The rate of a trace's rows, Hz (0 for fewer than two).
double RowRate(const std::vector<double>& t) {
  return t.size() > 1 ? static_cast<double>(t.size() - 1) / (t.back() - t.front()) : 0.0;
}

}  // namespace

MeasurementStream::MeasurementStream(const char* rig, const std::vector<std::string>& names,
                                     const std::vector<std::string>& camera, const MeasurementOptions& o,
                                     size_t rows, double rate) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  auto known = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  for (const auto& [name, sd] : o.noise) {
    if (!known(name))
      throw InputError("--noise: " + std::string(rig) + " has no channel '" + name + "' (" + list + ")");
    if (!(sd >= 0.0)) throw InputError("--noise " + name + ": the standard deviation must be >= 0");
  }
  for (const std::string& name : o.channels)
    if (!known(name))
      throw InputError("--channels: " + std::string(rig) + " has no channel '" + name + "' (" + list + ")");
  if (!(o.z_rate >= 0.0)) throw InputError("--z-rate must be >= 0");
  if (o.z_rate > 0.0 && camera.empty())
    throw InputError("--z-rate: " + std::string(rig) + " has no camera channel");
  if (o.z_rate > 0.0 && rows > 1 && o.z_rate > rate * (1.0 + 1e-9))
    throw InputError("--z-rate exceeds the trace's sample rate (--rate)");
  frame_step_ = o.z_rate > 0.0 ? 1.0 / o.z_rate : 0.0;
  names_.push_back("t");
  // One generator for all channels in turn, `rows` draws for each noisy one: each channel's
  // copy starts where the draws of the channels before it end.
  std::mt19937_64 rng(o.seed);
  for (const std::string& name : names) {
    Channel ch;
    ch.keep = o.channels.empty() || std::find(o.channels.begin(), o.channels.end(), name) != o.channels.end();
    ch.camera = std::find(camera.begin(), camera.end(), name) != camera.end();
    const auto it = o.noise.find(name);
    if (it != o.noise.end() && it->second > 0.0) {
      ch.sd = it->second;
      ch.rng = rng;
      ch.noise = std::normal_distribution<double>(0.0, ch.sd);
      std::normal_distribution<double> skip(0.0, ch.sd);
      for (size_t r = 0; r < rows; ++r) skip(rng);
    }
    if (ch.keep) names_.push_back(name);
    channels_.push_back(std::move(ch));
  }
  pending_.resize(1 + channels_.size());
  out_.resize(names_.size());
}

MeasurementStream MeasurementStream::Ring(const MeasurementOptions& o, size_t rows, double rate) {
  return MeasurementStream("a ring trace", kRingChannels, kRingCamera, o, rows, rate);
}

MeasurementStream MeasurementStream::TunedLc(const MeasurementOptions& o, size_t rows, double rate) {
  return MeasurementStream("a tuned_lc trace", kTunedLcChannels, {}, o, rows, rate);
}

void MeasurementStream::Push(const double* row, const Emit& emit) {
  const double t = row[0];
  if (std::isnan(next_frame_)) next_frame_ = t;  // frames at t0 + k / z_rate
  // Frames up to t belong to this row or the pending one, whichever is nearer (the pending one
  // on a tie lost: the first row at or after the frame time, unless the one before is nearer).
  bool frame = frame_step_ == 0.0;
  while (frame_step_ > 0.0 && next_frame_ <= t) {
    if (have_pending_ && next_frame_ - pending_t_ < t - next_frame_)
      pending_frame_ = true;
    else
      frame = true;
    next_frame_ += frame_step_;
  }
  if (have_pending_) Release(emit);
  pending_t_ = t;
  pending_[0] = t;
  for (size_t c = 0; c < channels_.size(); ++c) {
    Channel& ch = channels_[c];
    pending_[1 + c] = ch.rng ? row[1 + c] + ch.noise(*ch.rng) : row[1 + c];  // drawn for every row
  }
  pending_frame_ = frame;
  have_pending_ = true;
}

void MeasurementStream::Finish(const Emit& emit) {
  // Frames past the last row (to 1e-12 s) belong to it.
  if (frame_step_ > 0.0 && have_pending_ && next_frame_ <= pending_t_ + 1e-12) pending_frame_ = true;
  if (have_pending_) Release(emit);
  have_pending_ = false;
}

void MeasurementStream::Release(const Emit& emit) {
  size_t k = 0;
  out_[k++] = pending_[0];
  for (size_t c = 0; c < channels_.size(); ++c) {
    if (!channels_[c].keep) continue;
    out_[k++] = channels_[c].camera && !pending_frame_ ? NAN : pending_[1 + c];
  }
  emit(out_.data());
}

MeasuredColumns Measure(const RingTrace& trace, const MeasurementOptions& o) {
  return MeasureColumns(MeasurementStream::Ring(o, trace.t.size(), RowRate(trace.t)), trace.t,
                        {&trace.v, &trace.i1, &trace.i2, &trace.z, &trace.zdot});
}

MeasuredColumns Measure(const TunedLcTrace& trace, const MeasurementOptions& o) {
  return MeasureColumns(MeasurementStream::TunedLc(o, trace.t.size(), RowRate(trace.t)), trace.t,
                        {&trace.e, &trace.i, &trace.x});
}

}  // namespace maglev::identify
