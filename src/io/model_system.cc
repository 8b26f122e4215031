#include "io/model_system.h"

#include "io/toml_reader.h"
#include "rig/registry.h"

namespace maglev {

std::string ReadModelSystem(const std::string& path) {
  TomlSection root = TomlSection::ParseFile(path);
  std::string system = root.String("system");
  std::string known;
  for (const RigEntry& e : RegisteredRigs()) {
    if (e.description.system == system) return system;
    known += (known.empty() ? "\"" : "\" or \"") + e.description.system;
  }
  root.Fail("system", "must be " + known + "\" (got \"" + system + "\")");
  return system;
}

TomlSection ParseModelFile(const std::string& path, const std::string& system) {
  TomlSection root = TomlSection::ParseFile(path);
  const std::string found = root.String("system");
  if (found != system)
    root.Fail("system", "is \"" + found + "\"; this command needs a \"" + system + "\" model");
  return root;
}

}  // namespace maglev
