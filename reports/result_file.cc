#include "reports/result_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "io/file_hash.h"

namespace maglev::reports {
namespace {

namespace fs = std::filesystem;

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// `maglev equilibrium --json` on a ring: {command, ..., equilibria: [...]}, or the bare array
// of maglev before 2026-12-12.
const nlohmann::json& Equilibria(const nlohmann::json& j) {
  static const nlohmann::json none;
  if (j.is_array()) return j;
  if (j.is_object() && j.contains("equilibria")) return j["equilibria"];
  return none;
}

bool IsEquilibriumArray(const nlohmann::json& j) {
  if (!j.is_array() || j.empty()) return false;
  for (const auto& e : j)
    if (!e.is_object() || !e.contains("V_rms") || !e.contains("z0_perturbation")) return false;
  return true;
}

bool HasParameterTable(const nlohmann::json& j) {
  if (!j.contains("parameters") || !j["parameters"].is_object() || j["parameters"].empty())
    return false;
  for (const auto& [name, p] : j["parameters"].items())
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number()) return false;
  return true;
}

ResultKind Classify(const std::string& path, const nlohmann::json& j) {
  if (IsEquilibriumArray(Equilibria(j))) return ResultKind::kRingEquilibrium;
  if (!j.is_object())
    throw InputError(path + ": unknown result kind: expected a JSON object or the array of "
                            "`maglev equilibrium --json`");
  const std::string command = j.value("command", std::string());
  if (StartsWith(command, "maglev design") && j.contains("by_sign")) return ResultKind::kDesign;
  if (HasParameterTable(j)) {
    if (StartsWith(command, "maglev fit exponential")) return ResultKind::kFitExponential;
    if (StartsWith(command, "maglev fit semi-empirical")) return ResultKind::kFitSemiEmpirical;
    if (StartsWith(command, "maglev fit inductance-gap")) return ResultKind::kFitInductanceGap;
    if (StartsWith(command, "maglev identify")) return ResultKind::kIdentify;
    return ResultKind::kFit;
  }
  if (j.contains("roots") && j.contains("spectral_abscissa") && j.contains("gains"))
    return ResultKind::kRoots;
  if (j.contains("A_e") && j.contains("B_e") && j.contains("rho") && j.contains("units"))
    return ResultKind::kLcStatic;
  throw InputError(path + ": unknown result kind: not the JSON of maglev equilibrium, roots, "
                          "design, fit or identify, and no `parameters` table");
}

std::vector<RecordedInput> ReadInputs(const std::string& path, const nlohmann::json& j) {
  std::vector<RecordedInput> inputs;
  auto add = [&](const std::string& recorded, std::optional<std::string> hash) {
    RecordedInput in;
    in.recorded = recorded;
    in.recorded_hash = std::move(hash);
    in.resolved = ResolveRecordedPath(path, recorded, in.recorded_hash);
    if (!in.resolved.empty()) in.current_hash = HashFile(in.resolved);
    inputs.push_back(std::move(in));
  };
  if (!j.is_object()) return inputs;
  if (j.contains("inputs")) {
    if (!j["inputs"].is_array()) throw InputError(path + ": `inputs` must be an array");
    for (const auto& e : j["inputs"]) {
      if (!e.is_object() || !e.contains("path") || !e["path"].is_string())
        throw InputError(path + ": every entry of `inputs` needs a string `path`");
      std::optional<std::string> hash;
      if (e.contains("fnv1a64") && e["fnv1a64"].is_string()) hash = e["fnv1a64"].get<std::string>();
      add(e["path"].get<std::string>(), hash);
    }
  } else if (j.contains("model") && j["model"].is_string()) {  // design, tuned-LC equilibrium
    add(j["model"].get<std::string>(), std::nullopt);
  }
  return inputs;
}

}  // namespace

const char* KindName(ResultKind kind) {
  switch (kind) {
    case ResultKind::kRingEquilibrium: return "ring_equilibrium";
    case ResultKind::kLcStatic: return "lc_static";
    case ResultKind::kRoots: return "roots";
    case ResultKind::kDesign: return "design";
    case ResultKind::kFitExponential: return "fit_exponential";
    case ResultKind::kFitSemiEmpirical: return "fit_semi_empirical";
    case ResultKind::kFitInductanceGap: return "fit_inductance_gap";
    case ResultKind::kIdentify: return "identify";
    case ResultKind::kFit: return "fit";
  }
  return "unknown";
}

bool IsFitKind(ResultKind kind) {
  return kind == ResultKind::kFitExponential || kind == ResultKind::kFitSemiEmpirical ||
         kind == ResultKind::kFitInductanceGap || kind == ResultKind::kIdentify ||
         kind == ResultKind::kFit;
}

std::vector<const RecordedInput*> ResultFile::InputsWithExtension(const std::string& ext) const {
  std::vector<const RecordedInput*> out;
  for (const RecordedInput& in : inputs)
    if (fs::path(in.recorded).extension() == ext) out.push_back(&in);
  return out;
}

std::string ResolveRecordedPath(const std::string& results_path, const std::string& recorded,
                                const std::optional<std::string>& hash) {
  std::vector<fs::path> candidates = {recorded};
  if (fs::path(recorded).is_relative()) {
    std::error_code ec;
    fs::path dir = fs::absolute(results_path, ec).parent_path();
    for (; !dir.empty(); dir = dir.parent_path()) {
      candidates.push_back(dir / recorded);
      if (dir == dir.root_path()) break;
    }
  }
  std::string first;
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (!fs::is_regular_file(c, ec)) continue;
    if (!hash || HashFile(c.string()) == hash) return c.string();
    if (first.empty()) first = c.string();
  }
  return first;
}

ResultFile LoadResultFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read (missing file or no permission)");
  std::ostringstream text;
  text << in.rdbuf();
  ResultFile r;
  r.path = path;
  r.label = fs::path(path).stem().string();
  try {
    r.json = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  r.kind = Classify(path, r.json);
  r.hash = HashFile(path).value_or("");
  if (r.json.is_object()) {
    r.command = r.json.value("command", std::string());
    r.version = r.json.value("version", std::string());
  }
  r.inputs = ReadInputs(path, r.json);
  if (r.kind == ResultKind::kRingEquilibrium) r.json = nlohmann::json(Equilibria(r.json));  // the array
  return r;
}

}  // namespace maglev::reports
