// Which rig a model file describes: the value of its root key `system`.
#pragma once

#include <string>

namespace maglev {

// A registered rig's system ("thomson_ring", "tuned_lc", rig/registry.h); an InputError if the
// file cannot be read or the key is missing or names no registered rig.
std::string ReadModelSystem(const std::string& path);

}  // namespace maglev
