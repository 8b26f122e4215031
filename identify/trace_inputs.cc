#include "identify/trace_inputs.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/command_line.h"
#include "common/errors.h"
#include "identify/measurement_noise.h"
#include "io/model_sensors.h"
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

// `text` as one shell word: itself if it needs no quoting, else in single quotes.
std::string ShellQuoted(const std::string& text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string("_=:,.[]/+-#").find(c) != std::string::npos;
  });
  if (plain) return text;
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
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

std::vector<TraceData> ReadTraces(const TraceInputs& inputs, const RigDescription& rig) {
  TraceInputs o = inputs;
  ExpandTraces(o);
  TraceFormat format;
  const std::map<std::string, char> delimiters = {{"auto", '\0'}, {"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}};
  const auto delimiter = delimiters.find(o.delimiter);
  if (delimiter == delimiters.end())
    throw InputError("--delimiter: expected auto, comma, semicolon or tab, got '" + o.delimiter + "'");
  format.dialect.delimiter = delimiter->second;
  format.dialect.decimal_comma = o.decimal_comma;
  format.dialect.no_header = o.no_header;
  const std::map<std::string, TextEncoding> encodings = {
      {"auto", TextEncoding::kAuto}, {"utf-8", TextEncoding::kUtf8}, {"latin-1", TextEncoding::kLatin1}};
  const auto encoding = encodings.find(o.encoding);
  if (encoding == encodings.end())
    throw InputError("--encoding: expected auto, utf-8 or latin-1, got '" + o.encoding + "'");
  format.dialect.encoding = encoding->second;
  const std::map<std::string, char> separators = {
      {"auto", '\0'}, {"comma", ','}, {"point", '.'}, {"apostrophe", '\''}, {"space", ' '}};
  const auto thousands = separators.find(o.thousands);
  if (thousands == separators.end())
    throw InputError("--thousands-separator: expected auto, comma, point, apostrophe or space, got '" + o.thousands + "'");
  format.dialect.thousands = thousands->second;
  if ((format.dialect.thousands == ',' && o.decimal_comma) || (format.dialect.thousands == '.' && !o.decimal_comma))
    throw InputError("--thousands-separator " + o.thousands + ": that is the decimal mark" +
                     (o.decimal_comma ? " (--decimal-comma)" : " (give --decimal-comma for 1.234,5)"));
  if (o.sample_time && !(*o.sample_time > 0.0 && std::isfinite(*o.sample_time)))
    throw InputError("--sample-time: expected a time step > 0 in s");
  format.sample_time = o.sample_time;
  for (const auto& [name, value] : ModelOptions(o, rig).sensors)  // the clock offsets given (or to start from)
    if (name.size() > 6 && name.compare(name.size() - 6, 6, ".clock") == 0) format.clocks[name.substr(0, name.size() - 6)] = value;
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
  if (!o.model.empty()) m.sensors = ReadModelSensors(o.model);
  if (!o.sensors.empty())
    for (const auto& [name, value] : ParseChannelValues(o.sensors, "--sensors")) m.sensors[name] = value;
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
  if (!o.columns.empty()) os << " --columns " << ShellQuoted(o.columns);
  if (o.no_header) os << " --no-header";
  if (o.sample_time) os << " --sample-time " << Exact(*o.sample_time);
  if (o.encoding != "auto") os << " --encoding " << o.encoding;
  if (o.thousands != "auto") os << " --thousands-separator " << o.thousands;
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
    paths.push_back((std::filesystem::path(dir) / (TraceStem(t) + suffix + ".csv")).string());
  return paths;
}

void ExpandTraces(TraceInputs& o) {
  std::vector<std::string> expanded;
  for (const std::string& t : o.traces)
    for (const std::string& e : ExpandTrace(t)) expanded.push_back(e);
  o.traces = expanded;
}

std::vector<std::string> TraceInputFiles(const std::vector<std::string>& traces) {
  std::vector<std::string> files;
  for (const std::string& t : traces)
    for (const std::string& f : TraceFiles(t))
      if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  return files;
}

}  // namespace maglev::identify
