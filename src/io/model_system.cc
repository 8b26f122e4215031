#include "io/model_system.h"

#include "io/toml_reader.h"

namespace maglev {

std::string ReadModelSystem(const std::string& path) {
  TomlSection root = TomlSection::ParseFile(path);
  std::string system = root.String("system");
  if (system != "thomson_ring" && system != "tuned_lc")
    root.Fail("system", "must be \"thomson_ring\" or \"tuned_lc\" (got \"" + system + "\")");
  return system;
}

}  // namespace maglev
