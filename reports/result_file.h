// A results file of one of maglev's commands as the report sees it: the document read by the
// results layer (results/results_json.h), its label and hash, and where the input files it
// recorded are now.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "results/results_json.h"

namespace maglev::reports {

using maglev::IsFitKind;
using maglev::KindName;
using maglev::ResultKind;

// An input file a result names: as recorded, where it is now, and whether it changed.
struct RecordedInput {
  std::string recorded;                     // the path as the command was given it
  std::string resolved;                     // the path to open ("" if not found)
  std::optional<std::string> recorded_hash; // FNV-1a 64 recorded by the command, if any
  std::optional<std::string> current_hash;  // of the file found now, if any
};

struct ResultFile {
  std::string path;
  std::string label;  // the file's stem: prefix of its quantities in regression comparisons
  std::string hash;   // FNV-1a 64 of the results file itself
  ResultKind kind = ResultKind::kFit;
  std::string command;  // what was run, if recorded
  std::string version;  // maglev version that wrote it, if recorded
  std::vector<RecordedInput> inputs;
  ResultsDocument doc;  // the contents

  // The recorded input whose path ends in `extension` (".toml", ".csv"), in order.
  std::vector<const RecordedInput*> InputsWithExtension(const std::string& extension) const;
};

// Reads and classifies `path` (ReadResults). InputError naming the file (and the key) if it is
// missing, is not JSON, or is not a results file of a known kind.
ResultFile LoadResultFile(const std::string& path);

// A path recorded in a result, which is relative to where that command ran: as given
// (relative to the working directory), else relative to the results file's directory or one
// of its ancestors. With `hash`, the first candidate whose FNV-1a 64 matches wins (else the
// first that exists). "" if none exists.
std::string ResolveRecordedPath(const std::string& results_path, const std::string& recorded,
                                const std::optional<std::string>& hash = std::nullopt);

}  // namespace maglev::reports
