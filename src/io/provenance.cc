#include "io/provenance.h"

#include "common/errors.h"
#include "io/file_hash.h"

namespace maglev {

nlohmann::json Provenance(const std::string& command, const std::vector<std::string>& inputs) {
  nlohmann::json j;
  j["command"] = command;
  j["version"] = MAGLEV_VERSION;
  j["hash_algorithm"] = "FNV-1a 64-bit of the file bytes";
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& path : inputs) {
    const auto hash = HashFile(path);
    if (!hash) throw InputError(path + ": cannot be read");
    files.push_back({{"path", path}, {"fnv1a64", *hash}});
  }
  j["inputs"] = files;
  return j;
}

}  // namespace maglev
