// Every command checks its output paths before its work starts (io/output_set.h): each must be
// writable, and none may replace one of the command's inputs or another output.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/output_set.h"

namespace maglev::cli {

// InputError naming the option for the first output (option, path; an empty path is not
// asked for; "-" is stdout) that cannot be written.
inline void CheckOutputPaths(const std::vector<std::string>& inputs,
                             const std::vector<std::pair<std::string, std::string>>& outputs) {
  OutputSet set(inputs);
  for (const auto& [option, path] : outputs)
    if (!path.empty() && path != "-") set.Expect(option, path);
}

}  // namespace maglev::cli
