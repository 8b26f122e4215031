// Which rig a model file describes: the value of its root key `system`.
#pragma once

#include <string>

namespace maglev {

// "thomson_ring" or "tuned_lc"; an InputError if the file cannot be read or the key is
// missing or names another system.
std::string ReadModelSystem(const std::string& path);

}  // namespace maglev
