// What every command that reads measured traces with a rig's model (identify, validate; the
// CLI and the Python module alike) is given: the model and traces, the noise, the integration
// tolerance, the rigs' own options and how the trace files are read; and the helpers that turn
// it into a loaded rig, read traces and the engine's model options.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "identify/trace_identification.h"
#include "rig/rig.h"

namespace maglev::identify {

struct TraceInputs {
  std::string model;
  std::vector<std::string> traces;
  std::string noise;           // "i1=0.05,z=0.001"
  std::string sensors;         // "z.delay=0.004,z.offset=0.002"
  std::optional<double> rtol;  // default: the rig's
  std::map<std::string, std::vector<double>> rig_options;  // by option name; empty: not given
  std::string delimiter = "auto", columns;  // delimiter: auto, comma, semicolon or tab
  std::string encoding = "auto";             // auto, utf-8 or latin-1
  std::string thousands = "auto";            // auto, comma, point, apostrophe or space
  std::optional<double> sample_time;         // [s] for files without a time column
  std::vector<std::string> switch_on;  // "auto" or seconds, one for all traces or one per trace
  bool decimal_comma = false, bridge_gaps = false, force = false, no_header = false;
};

// Each LabVIEW file of o.traces with several segments (and none named) replaced by one trace
// per segment ("run.lvm#1", ...; io/trace_reader.h ExpandTrace). Idempotent.
void ExpandTraces(TraceInputs& o);

// The files the traces are read from ("a.csv+b.csv" is two; "run.lvm#2" is run.lvm), in order,
// each once: the inputs a command records and hashes.
std::vector<std::string> TraceInputFiles(const std::vector<std::string>& traces);

// The model's rig with the rig options given (InputError for one of another rig).
std::unique_ptr<Rig> LoadRigWithOptions(const TraceInputs& o);

// Every trace of `o` read for `rig` in the given format.
std::vector<TraceData> ReadTraces(const TraceInputs& o, const RigDescription& rig);

// The noise, rtol (default: the rig's) and sensors: the model file's [sensors] table
// (io/model_sensors.h), with the --sensors given in place of its values.
TraceModelOptions ModelOptions(const TraceInputs& o, const RigDescription& rig);

// " --trace A ... [--noise ...] [--sensors ...] --rtol R [rig options] [format options]" as given.
std::string TraceCommandLine(const TraceInputs& o, double rtol);

// One output file per trace in folder `dir` ("" : none): <dir>/<trace stem><suffix>.csv (the
// stem of a trace's first file; "run_2" for "run.lvm#2").
std::vector<std::string> PerTracePaths(const std::string& dir, const std::vector<std::string>& traces,
                                       const std::string& suffix);

}  // namespace maglev::identify
