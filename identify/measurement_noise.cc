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

MeasuredColumns Measure(const RingTrace& trace, const MeasurementOptions& o) {
  const std::vector<std::string> names = {"v", "i1", "i2", "z", "zdot"};
  const std::vector<const std::vector<double>*> data = {&trace.v, &trace.i1, &trace.i2, &trace.z,
                                                        &trace.zdot};
  auto known = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  for (const auto& [name, sd] : o.noise) {
    if (!known(name))
      throw InputError("--noise: a ring trace has no channel '" + name + "' (v, i1, i2, z, zdot)");
    if (!(sd >= 0.0)) throw InputError("--noise " + name + ": the standard deviation must be >= 0");
  }
  for (const std::string& name : o.channels)
    if (!known(name))
      throw InputError("--channels: a ring trace has no channel '" + name + "' (v, i1, i2, z, zdot)");
  const size_t n = trace.t.size();
  if (!(o.z_rate >= 0.0)) throw InputError("--z-rate must be >= 0");
  if (o.z_rate > 0.0 && n > 1) {
    const double rate = static_cast<double>(n - 1) / (trace.t.back() - trace.t.front());
    if (o.z_rate > rate * (1.0 + 1e-9))
      throw InputError("--z-rate exceeds the trace's sample rate (--rate)");
  }
  // Camera frames: the row nearest each frame time k / z_rate.
  std::vector<uint8_t> frame(n, o.z_rate > 0.0 ? 0 : 1);
  if (o.z_rate > 0.0) {
    for (double tf = trace.t.front(); tf <= trace.t.back() + 1e-12; tf += 1.0 / o.z_rate) {
      const auto it = std::lower_bound(trace.t.begin(), trace.t.end(), tf);
      size_t r = static_cast<size_t>(it - trace.t.begin());
      if (r == n || (r > 0 && tf - trace.t[r - 1] < trace.t[r] - tf)) --r;
      frame[r] = 1;
    }
  }
  MeasuredColumns out;
  out.names.push_back("t");
  out.columns.push_back(trace.t);
  std::mt19937_64 rng(o.seed);
  for (size_t c = 0; c < names.size(); ++c) {
    const bool keep = o.channels.empty() ||
                      std::find(o.channels.begin(), o.channels.end(), names[c]) != o.channels.end();
    std::vector<double> col = *data[c];
    const auto it = o.noise.find(names[c]);
    if (it != o.noise.end() && it->second > 0.0) {
      std::normal_distribution<double> noise(0.0, it->second);
      for (double& x : col) x += noise(rng);  // drawn for every row: decimation keeps the draws
    }
    if (names[c] == "z" || names[c] == "zdot")
      for (size_t r = 0; r < n; ++r)
        if (!frame[r]) col[r] = NAN;
    if (!keep) continue;
    out.names.push_back(names[c]);
    out.columns.push_back(std::move(col));
  }
  return out;
}

}  // namespace maglev::identify
