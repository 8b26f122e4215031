#include "identify/trace_inputs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/command_line.h"
#include "common/errors.h"
#include "identify/measurement_noise.h"
#include "io/trace_reader.h"
#include "rig/registry.h"

namespace maglev::identify {
namespace {

// A finite number written in full as `text`, else InputError naming `option`.
double ParseFiniteNumber(const std::string& text, const std::string& option) {
  size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw InputError(option + ": '" + text + "' is neither 'auto' nor a time in s");
  return v;
}

}  // namespace

std::unique_ptr<Rig> LoadRigWithOptions(const TraceInputs& o) {
  std::unique_ptr<Rig> rig = LoadRig(o.model);
  const RigDescription& d = rig->Description();
  for (const auto& [name, values] : o.rig_options) {
    if (values.empty()) continue;
    const bool own = std::any_of(d.options.begin(), d.options.end(),
                                 [&](const RigOptionInfo& i) { return i.name == name; });
    if (!own) {
      std::string owners;
      for (const RigEntry& e : RegisteredRigs())
        for (const RigOptionInfo& i : e.description.options)
          if (i.name == name) owners += (owners.empty() ? "" : ", ") + e.description.system;
      throw InputError("--" + name + " applies to " + owners + " models only (" + o.model + " is " +
                       d.system + ")");
    }
    rig->SetOption(name, values);
  }
  return rig;
}

std::vector<TraceData> ReadTraces(const TraceInputs& o, const RigDescription& rig) {
  TraceFormat format;
  const std::map<std::string, char> delimiters = {{"auto", '\0'}, {"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}};
  const auto delimiter = delimiters.find(o.delimiter);
  if (delimiter == delimiters.end())
    throw InputError("--delimiter: expected auto, comma, semicolon or tab, got '" + o.delimiter + "'");
  format.dialect.delimiter = delimiter->second;
  format.dialect.decimal_comma = o.decimal_comma;
  if (!o.columns.empty()) format.columns = ParseColumnSources(o.columns);
  format.bridge_gaps = o.bridge_gaps;
  format.force = o.force;
  if (!o.switch_on.empty() && o.switch_on.size() != 1 && o.switch_on.size() != o.traces.size())
    throw InputError("--switch-on: give one value for all traces or one per --trace (" +
                     std::to_string(o.traces.size()) + "), not " + std::to_string(o.switch_on.size()));
  std::vector<TraceData> traces;
  for (size_t k = 0; k < o.traces.size(); ++k) {
    if (!o.switch_on.empty()) {
      const std::string& given = o.switch_on[o.switch_on.size() == 1 ? 0 : k];
      format.switch_on = given == "auto" ? std::nan("") : ParseFiniteNumber(given, "--switch-on");
    }
    traces.push_back(ReadTrace(o.traces[k], rig, format));
  }
  return traces;
}

TraceModelOptions ModelOptions(const TraceInputs& o, const RigDescription& rig) {
  TraceModelOptions m;
  if (!o.noise.empty()) m.noise = ParseChannelValues(o.noise, "--noise");
  if (!o.sensors.empty()) m.sensors = ParseChannelValues(o.sensors, "--sensors");
  m.rtol = o.rtol.value_or(rig.rtol);
  return m;
}

std::string TraceCommandLine(const TraceInputs& o, double rtol) {
  std::ostringstream os;
  for (const std::string& t : o.traces) os << " --trace " << t;
  if (!o.noise.empty()) os << " --noise " << o.noise;
  if (!o.sensors.empty()) os << " --sensors " << o.sensors;
  os << " --rtol " << Exact(rtol);
  for (const auto& [name, values] : o.rig_options) {
    if (values.empty()) continue;
    os << " --" << name << " ";
    for (size_t k = 0; k < values.size(); ++k) os << (k ? "," : "") << Exact(values[k]);
  }
  if (o.delimiter != "auto") os << " --delimiter " << o.delimiter;
  if (o.decimal_comma) os << " --decimal-comma";
  if (!o.columns.empty()) os << " --columns " << o.columns;
  if (o.bridge_gaps) os << " --bridge-gaps";
  if (o.force) os << " --force";
  for (size_t k = 0; k < o.switch_on.size(); ++k) os << (k ? "," : " --switch-on ") << o.switch_on[k];
  return os.str();
}

std::vector<std::string> PerTracePaths(const std::string& dir, const std::vector<std::string>& traces,
                                       const std::string& suffix) {
  std::vector<std::string> paths;
  if (dir.empty()) return paths;
  for (const std::string& t : traces)
    paths.push_back((std::filesystem::path(dir) / (std::filesystem::path(t).stem().string() + suffix + ".csv")).string());
  return paths;
}

}  // namespace maglev::identify
