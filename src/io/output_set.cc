#include "io/output_set.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "common/errors.h"
#include "io/atomic_file.h"

namespace maglev {
namespace {

namespace fs = std::filesystem;

std::string Canonical(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (ec) return path;
  const fs::path p = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.string() : p.string();
}

bool Writable(const fs::path& folder) { return access(folder.c_str(), W_OK | X_OK) == 0; }

}  // namespace

OutputSet::OutputSet(std::vector<std::string> inputs) {
  for (const std::string& in : inputs)
    if (!in.empty()) inputs_.push_back(Canonical(in));
}

void OutputSet::Expect(const std::string& option, const std::string& path, Kind kind) {
  const bool directory = kind == Kind::kFolder;
  const std::string where = option + " " + path + ": ";
  if (path.empty()) throw InputError(where + "an empty path");
  const std::string canonical = Canonical(path);
  if (std::find(inputs_.begin(), inputs_.end(), canonical) != inputs_.end())
    throw InputError(where + "is an input of this command; it would be overwritten");
  if (std::find(expected_.begin(), expected_.end(), canonical) != expected_.end())
    throw InputError(where + "is given for another output too");
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  if (ec) throw InputError(where + "not a usable path (" + ec.message() + ")");
  if (directory && fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) throw InputError(where + "exists and is not a folder");
    if (!Writable(p)) throw InputError(where + "the folder is not writable");
  } else {
    if (!directory && fs::is_directory(p, ec)) throw InputError(where + "is a folder");
    if (kind == Kind::kFileInFolder) {
      expected_.push_back(canonical);
      return;
    }
    const fs::path parent = p.parent_path();
    if (!fs::is_directory(parent, ec))
      throw InputError(where + "the folder " + parent.string() + " does not exist");
    if (!Writable(parent)) throw InputError(where + "the folder " + parent.string() + " is not writable");
  }
  expected_.push_back(canonical);
}

void OutputSet::Add(const std::string& path, std::string content) {
  files_.emplace_back(path, std::move(content));
}

void OutputSet::Commit() {
  std::vector<std::unique_ptr<AtomicFile>> files;  // each removes its temporary unless committed
  for (const auto& [path, content] : files_) {
    fs::create_directories(fs::absolute(path).parent_path());
    files.push_back(std::make_unique<AtomicFile>(path));
    files.back()->stream() << content;
    files.back()->Finish();
  }
  for (const auto& file : files) file->Commit();
  files_.clear();
}

}  // namespace maglev
