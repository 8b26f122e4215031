// A results JSON written by one of maglev's commands, read strictly: which command made it
// (its kind), what it recorded about its input files, and the document itself.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace maglev::reports {

enum class ResultKind {
  kRingEquilibrium,    // maglev equilibrium --json, thomson_ring: an array, one object per V_rms
  kLcStatic,           // maglev equilibrium --json, tuned_lc: A_e, B_e, rho, F_e, ...
  kRoots,              // maglev roots --json
  kDesign,             // maglev design --json
  kFitExponential,     // maglev fit exponential --json
  kFitSemiEmpirical,   // maglev fit semi-empirical --json
  kFitInductanceGap,   // maglev fit inductance-gap --json
  kIdentify,           // maglev identify --json
  kFit,                // another results file with a `parameters` table (the format of docs/file_formats.md, "Results")
};

// "ring_equilibrium", "design", "fit_semi_empirical", ...
const char* KindName(ResultKind kind);
// Results that follow the fit format of docs/file_formats.md (parameters, correlation, statistics, ...).
bool IsFitKind(ResultKind kind);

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
  nlohmann::json json;

  // The recorded input whose path ends in `extension` (".toml", ".csv"), in order.
  std::vector<const RecordedInput*> InputsWithExtension(const std::string& extension) const;
};

// Reads and classifies `path`. InputError naming the file if it is missing, is not JSON, or
// is not a results file of a known kind (and has no `parameters` table to show generically).
ResultFile LoadResultFile(const std::string& path);

// A path recorded in a result, which is relative to where that command ran: as given
// (relative to the working directory), else relative to the results file's directory or one
// of its ancestors. With `hash`, the first candidate whose FNV-1a 64 matches wins (else the
// first that exists). "" if none exists.
std::string ResolveRecordedPath(const std::string& results_path, const std::string& recorded,
                                const std::optional<std::string>& hash = std::nullopt);

}  // namespace maglev::reports
