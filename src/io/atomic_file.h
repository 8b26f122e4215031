// Atomic output: write to a temporary file beside the target, rename on Commit(). A run that
// fails before Commit() leaves no half-written file (and removes the temporary).
#pragma once

#include <fstream>
#include <string>

namespace maglev {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // InputError if the directory is not writable
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  void Commit();  // flushes, closes and renames onto the target

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Convenience: the whole content at once.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace maglev
