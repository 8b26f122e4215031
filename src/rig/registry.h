// The registered rigs: each `system` a model file can name, with its description and how to
// load its model. The built-in rigs are listed once in registry.cc; another (a test rig) adds
// itself with one line: `const bool registered = RegisterRig({Description(), Load});`.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rig/rig.h"

namespace maglev {

struct RigEntry {
  RigDescription description;
  // Loads a model file of this system; InputError naming the file and key for a bad one.
  std::function<std::unique_ptr<Rig>(const std::string& model_path)> load;
};

// Adds a rig. std::logic_error if its system is registered already. Returns true.
bool RegisterRig(RigEntry entry);

// The built-in rigs, then those registered, in order.
const std::vector<RigEntry>& RegisteredRigs();

// The entry of `system`; InputError listing the registered systems if there is none.
const RigEntry& FindRig(const std::string& system);

// Reads the model file's `system` and loads it with that rig.
std::unique_ptr<Rig> LoadRig(const std::string& model_path);

}  // namespace maglev
