// FNV-1a 64-bit hash of a file's bytes: what results files record for their inputs, so a
// report can tell whether an input changed since the run.
#pragma once

#include <optional>
#include <string>

namespace maglev {

// 16 hex digits, or nullopt if the file cannot be read.
std::optional<std::string> HashFile(const std::string& path);

}  // namespace maglev
