// The options of every command that reads measured traces with a rig's model (identify,
// validate): the model and traces, the noise, the integration tolerance, the rigs' own options
// and how the trace files are written. Registered from the rig registry, so a new rig's
// options appear by themselves.
#pragma once

#include <string>
#include <vector>

#include "identify/trace_inputs.h"
#include "io/output_set.h"
#include "rig/rig.h"

namespace CLI {
class App;
class Validator;
}

namespace maglev::cli {

// The trace inputs live in the library (identify/trace_inputs.h), shared with the Python module.
using TraceCliOptions = identify::TraceInputs;
using identify::LoadRigWithOptions;
using identify::ModelOptions;
using identify::PerTracePaths;
using identify::ReadTraces;
using identify::TraceCommandLine;

// Adds --model, --trace (with `trace_help`), --noise, --rtol, every registered rig's options
// and the trace-format options to `cmd`.
void AddTraceOptions(CLI::App* cmd, TraceCliOptions* o, const std::string& model_help,
                     const std::string& trace_help);

// A --trace value: each file of "daq.csv+camera.csv" exists ("run.lvm#2": run.lvm).
CLI::Validator TraceFilesExist();

// Expects `dir` (given by `option`) as a folder of outputs and each of `paths` in it.
void ExpectPerTraceOutputs(OutputSet* outputs, const std::string& option, const std::string& dir,
                           const std::vector<std::string>& paths);

// For --help: each registered rig's columns ("thomson_ring: v (drives the model), i1, i2, z"),
// its parameters, and its fitted-trace columns, one rig a line.
std::string RigColumnsHelp();
std::string RigParametersHelp();
std::string RigOutputColumnsHelp();

}  // namespace maglev::cli
