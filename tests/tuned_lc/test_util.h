// Shared helpers of the tuned-LC tests.
#pragma once

#include <string>

#include "tuned_lc/model.h"

namespace maglev::testing {

inline std::string JinHiguchiPath() {
  return std::string(MAGLEV_SOURCE_DIR) + "/datasets/tuned_lc/jin_higuchi1996.toml";
}
inline TunedLcModel JinHiguchi() { return LoadTunedLcModel(JinHiguchiPath()); }

}  // namespace maglev::testing
