#include "cli/trace_options.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "cli/command_line.h"
#include "cli/validators.h"
#include "common/errors.h"
#include "identify/measurement_noise.h"
#include "io/trace_reader.h"
#include "rig/registry.h"

namespace maglev::cli {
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

void AddTraceOptions(CLI::App* cmd, TraceCliOptions* o, const std::string& model_help,
                     const std::string& trace_help) {
  cmd->add_option("--model", o->model, model_help)->required()->check(CLI::ExistingFile);
  cmd->add_option("--trace", o->traces, trace_help + " Columns:" + RigColumnsHelp())
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--noise", o->noise,
                  "noise sd per channel, e.g. i1=0.05,z=0.001 (A, m); unlisted channels are\n"
                  "estimated from 4th differences of the data and reported");
  cmd->add_option("--sensors", o->sensors,
                  "known sensor parameters of measured channels, e.g. z.delay=0.004,z.offset=0.002\n"
                  "(X.gain, X.offset in X's unit, X.delay in s: y = gain y_model(t - delay) + offset);\n"
                  "one also in --free starts there");
  std::string rtols;
  for (const RigEntry& e : RegisteredRigs()) {
    std::ostringstream os;
    os << e.description.system << " " << e.description.rtol;
    rtols += (rtols.empty() ? "" : ", ") + os.str();
  }
  cmd->add_option("--rtol", o->rtol, "CVODES relative tolerance (states and sensitivities); default " + rtols)
      ->check(Within(1e-12, 1e-3));
  for (const RigEntry& e : RegisteredRigs()) {
    for (const RigOptionInfo& info : e.description.options) {
      if (o->rig_options.count(info.name)) continue;  // an option two rigs share
      CLI::Option* opt = cmd->add_option("--" + info.name, o->rig_options[info.name],
                                         e.description.system + ": " + info.help)
                             ->check(Within(info.lower, info.upper));
      if (info.per_trace) opt->delimiter(',');
      else opt->expected(1);
    }
  }
  cmd->add_option("--delimiter", o->delimiter,
                  "cell separator of the trace files (auto: the most frequent of , ; tab in the header)")
      ->check(CLI::IsMember({"auto", "comma", "semicolon", "tab"}))->capture_default_str();
  cmd->add_flag("--decimal-comma", o->decimal_comma, "numbers in the trace files are written 3,14");
  cmd->add_option("--columns", o->columns,
                  "read a column from another header, with its unit: t=Time:ms,i1=I_coil,z=height:mm\n"
                  "(headers may also carry units themselves: 't [ms]', 'i1 (mA)')");
  cmd->add_flag("--bridge-gaps", o->bridge_gaps,
                "interpolate the measured input across gaps in t (missing rows) instead of\n"
                "refusing the trace; residuals are only where measured");
  cmd->add_flag("--force", o->force, "accept a trace whose time span is implausible for the rig");
  cmd->add_option("--switch-on", o->switch_on,
                  "the supply's switch-on time in each trace's t, s, for traces with pre-trigger rows\n"
                  "(one for all or one per --trace; 'auto': the last quiet row before the input, or\n"
                  "without one the first measured channel, exceeds max(5 sigma, 2 % of its peak));\n"
                  "earlier rows are not fitted and t is counted from it")
      ->delimiter(',');
}

std::unique_ptr<Rig> LoadRigWithOptions(const TraceCliOptions& o) {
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

std::vector<TraceData> ReadTraces(const TraceCliOptions& o, const RigDescription& rig) {
  TraceFormat format;
  const std::map<std::string, char> delimiters = {{"auto", '\0'}, {"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}};
  format.dialect.delimiter = delimiters.at(o.delimiter);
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

identify::TraceModelOptions ModelOptions(const TraceCliOptions& o, const RigDescription& rig) {
  identify::TraceModelOptions m;
  if (!o.noise.empty()) m.noise = identify::ParseChannelValues(o.noise, "--noise");
  if (!o.sensors.empty()) m.sensors = identify::ParseChannelValues(o.sensors, "--sensors");
  m.rtol = o.rtol.value_or(rig.rtol);
  return m;
}

std::string TraceCommandLine(const TraceCliOptions& o, double rtol) {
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

void ExpectPerTraceOutputs(OutputSet* outputs, const std::string& option, const std::string& dir,
                           const std::vector<std::string>& paths) {
  if (dir.empty()) return;
  outputs->Expect(option, dir, OutputSet::Kind::kFolder);
  for (const std::string& path : paths) outputs->Expect(option, path, OutputSet::Kind::kFileInFolder);
}

std::string RigColumnsHelp() {
  std::string s;
  for (const RigEntry& e : RegisteredRigs()) {
    s += "\n  " + e.description.system + ": " + e.description.input + " (drives the model)";
    for (const OutputInfo& out : e.description.outputs)
      if (out.measurable) s += ", " + out.name;
  }
  return s;
}

std::string RigParametersHelp() {
  std::string s;
  for (const RigEntry& e : RegisteredRigs()) s += "\n  " + e.description.system + ": " + e.description.parameters_help;
  return s;
}

std::string RigOutputColumnsHelp() {
  std::string s;
  for (const RigEntry& e : RegisteredRigs()) {
    s += "\n  " + e.description.system + ": t";
    for (const OutputInfo& out : e.description.outputs) s += "," + out.name;
  }
  return s;
}

}  // namespace maglev::cli
