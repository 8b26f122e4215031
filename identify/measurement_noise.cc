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

// The columns of one rig's simulated trace: `camera` ones are decimated to --z-rate.
struct SimulatedColumns {
  const char* rig;  // for messages: "a ring trace"
  const std::vector<double>& t;
  std::vector<std::string> names;
  std::vector<const std::vector<double>*> data;
  std::vector<std::string> camera;
};

MeasuredColumns MeasureColumns(const SimulatedColumns& trace, const MeasurementOptions& o) {
  const std::vector<std::string>& names = trace.names;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  auto known = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  for (const auto& [name, sd] : o.noise) {
    if (!known(name))
      throw InputError("--noise: " + std::string(trace.rig) + " has no channel '" + name + "' (" + list + ")");
    if (!(sd >= 0.0)) throw InputError("--noise " + name + ": the standard deviation must be >= 0");
  }
  for (const std::string& name : o.channels)
    if (!known(name))
      throw InputError("--channels: " + std::string(trace.rig) + " has no channel '" + name + "' (" + list + ")");
  const std::vector<double>& t = trace.t;
  const size_t n = t.size();
  if (!(o.z_rate >= 0.0)) throw InputError("--z-rate must be >= 0");
  if (o.z_rate > 0.0 && trace.camera.empty())
    throw InputError("--z-rate: " + std::string(trace.rig) + " has no camera channel");
  if (o.z_rate > 0.0 && n > 1) {
    const double rate = static_cast<double>(n - 1) / (t.back() - t.front());
    if (o.z_rate > rate * (1.0 + 1e-9))
      throw InputError("--z-rate exceeds the trace's sample rate (--rate)");
  }
  // Camera frames: the row nearest each frame time k / z_rate.
  std::vector<uint8_t> frame(n, o.z_rate > 0.0 ? 0 : 1);
  if (o.z_rate > 0.0) {
    for (double tf = t.front(); tf <= t.back() + 1e-12; tf += 1.0 / o.z_rate) {
      const auto it = std::lower_bound(t.begin(), t.end(), tf);
      size_t r = static_cast<size_t>(it - t.begin());
      if (r == n || (r > 0 && tf - t[r - 1] < t[r] - tf)) --r;
      frame[r] = 1;
    }
  }
  MeasuredColumns out;
  out.names.push_back("t");
  out.columns.push_back(t);
  std::mt19937_64 rng(o.seed);
  for (size_t c = 0; c < names.size(); ++c) {
    const bool keep = o.channels.empty() ||
                      std::find(o.channels.begin(), o.channels.end(), names[c]) != o.channels.end();
    std::vector<double> col = *trace.data[c];
    const auto it = o.noise.find(names[c]);
    if (it != o.noise.end() && it->second > 0.0) {
      std::normal_distribution<double> noise(0.0, it->second);
      for (double& x : col) x += noise(rng);  // drawn for every row: decimation keeps the draws
    }
    if (std::find(trace.camera.begin(), trace.camera.end(), names[c]) != trace.camera.end())
      for (size_t r = 0; r < n; ++r)
        if (!frame[r]) col[r] = NAN;
    if (!keep) continue;
    out.names.push_back(names[c]);
    out.columns.push_back(std::move(col));
  }
  return out;
}

}  // namespace

MeasuredColumns Measure(const RingTrace& trace, const MeasurementOptions& o) {
  return MeasureColumns({"a ring trace", trace.t, {"v", "i1", "i2", "z", "zdot"},
                         {&trace.v, &trace.i1, &trace.i2, &trace.z, &trace.zdot}, {"z", "zdot"}},
                        o);
}

MeasuredColumns Measure(const TunedLcTrace& trace, const MeasurementOptions& o) {
  return MeasureColumns({"a tuned_lc trace", trace.t, {"e", "i", "x"}, {&trace.e, &trace.i, &trace.x}, {}}, o);
}

}  // namespace maglev::identify
