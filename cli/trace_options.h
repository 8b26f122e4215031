// The options of every command that reads measured traces with a rig's model (identify,
// validate): the model and traces, the noise, the integration tolerance, the rigs' own options
// and how the trace files are written. Registered from the rig registry, so a new rig's
// options appear by themselves.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "identify/trace_identification.h"
#include "io/output_set.h"
#include "rig/rig.h"

namespace CLI {
class App;
}

namespace maglev::cli {

struct TraceCliOptions {
  std::string model;
  std::vector<std::string> traces;
  std::string noise;           // "i1=0.05,z=0.001"
  std::string sensors;         // "z.delay=0.004,z.offset=0.002"
  std::optional<double> rtol;  // default: the rig's
  std::map<std::string, std::vector<double>> rig_options;  // by option name; empty: not given
  std::string delimiter = "auto", columns;
  std::vector<std::string> switch_on;  // "auto" or seconds, one for all traces or one per trace
  bool decimal_comma = false, bridge_gaps = false, force = false;
};

// Adds --model, --trace (with `trace_help`), --noise, --rtol, every registered rig's options
// and the trace-format options to `cmd`.
void AddTraceOptions(CLI::App* cmd, TraceCliOptions* o, const std::string& model_help,
                     const std::string& trace_help);

// The model's rig with the rig options given (InputError for one of another rig).
std::unique_ptr<Rig> LoadRigWithOptions(const TraceCliOptions& o);

// Every --trace read for `rig` in the given format.
std::vector<TraceData> ReadTraces(const TraceCliOptions& o, const RigDescription& rig);

// The noise, rtol (default: the rig's) and sensors given.
identify::TraceModelOptions ModelOptions(const TraceCliOptions& o, const RigDescription& rig);

// " --trace A ... [--noise ...] [--sensors ...] --rtol R [rig options] [format options]" as given.
std::string TraceCommandLine(const TraceCliOptions& o, double rtol);

// One output file per trace in folder `dir` ("" : none): <dir>/<trace stem><suffix>.csv.
std::vector<std::string> PerTracePaths(const std::string& dir, const std::vector<std::string>& traces,
                                       const std::string& suffix);
// Expects `dir` (given by `option`) as a folder of outputs and each of `paths` in it.
void ExpectPerTraceOutputs(OutputSet* outputs, const std::string& option, const std::string& dir,
                           const std::vector<std::string>& paths);

// For --help: each registered rig's columns ("thomson_ring: v (drives the model), i1, i2, z"),
// its parameters, and its fitted-trace columns, one rig a line.
std::string RigColumnsHelp();
std::string RigParametersHelp();
std::string RigOutputColumnsHelp();

}  // namespace maglev::cli
