// Which rig a model file describes: the value of its root key `system`.
#pragma once

#include <string>

#include "io/toml_reader.h"

namespace maglev {

// A registered rig's system ("thomson_ring", "tuned_lc", rig/registry.h); an InputError if the
// file cannot be read or the key is missing or names no registered rig.
std::string ReadModelSystem(const std::string& path);

// The model file `path` of rig `system`, its `system` key read: an InputError naming the file
// and key if the file names another system.
TomlSection ParseModelFile(const std::string& path, const std::string& system);

}  // namespace maglev
