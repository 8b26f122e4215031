// What produced a results file (docs/file_formats.md, "Results"): the command line, the tool version and
// the FNV-1a hash of every input, under the keys command, version, hash_algorithm and
// inputs [{path, fnv1a64}] — the same keys src/results/fit_report.cc writes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace maglev {

// InputError if an input cannot be read.
nlohmann::json Provenance(const std::string& command, const std::vector<std::string>& inputs);

}  // namespace maglev
