#include "reports/result_file.h"

#include <filesystem>

#include "io/file_hash.h"

namespace maglev::reports {

namespace fs = std::filesystem;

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
  ResultFile r;
  r.doc = ReadResults(path);
  r.path = path;
  r.label = fs::path(path).stem().string();
  r.kind = r.doc.kind;
  r.hash = HashFile(path).value_or("");
  r.command = r.doc.command;
  r.version = r.doc.version;
  for (const RecordedFile& f : r.doc.inputs) {
    RecordedInput in;
    in.recorded = f.path;
    in.recorded_hash = f.fnv1a64;
    in.resolved = ResolveRecordedPath(path, f.path, in.recorded_hash);
    if (!in.resolved.empty()) in.current_hash = HashFile(in.resolved);
    r.inputs.push_back(std::move(in));
  }
  return r;
}

}  // namespace maglev::reports
