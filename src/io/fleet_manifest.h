// A fleet manifest (`maglev batch plan`, docs/fleets.md): the rigs, each with its model file and
// its runs (a label, e.g. a date, and the traces of that run as globs), and the commands to run
// on every run of every rig. Paths are relative to the manifest's folder.
#pragma once

#include <string>
#include <vector>

namespace maglev {

struct FleetCommand {
  std::string name;  // a maglev command that takes --model and --trace: identify | validate
  std::string args;  // its other options, as typed on a command line
};

struct FleetRun {
  std::string label;                // a folder name: "2026-12-01"
  std::vector<std::string> traces;  // the globs expanded, sorted, absolute
};

struct FleetRig {
  std::string name;   // a folder name: "rig-A"
  std::string model;  // absolute path
  std::vector<FleetRun> runs;
};

struct FleetManifest {
  std::string file;
  std::string out;  // absolute: each job writes <out>/<rig>/<run>/<command>.json
  std::vector<FleetRig> rigs;
  std::vector<FleetCommand> commands;
};

// InputError naming the file, line and key: a missing or unknown key, a name that is no plain
// folder name or is repeated, a model file that does not exist, a glob that matches nothing, a
// command that is not identify or validate.
FleetManifest ReadFleetManifest(const std::string& path);

}  // namespace maglev
