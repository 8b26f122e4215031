// Atomic output: write to a temporary file beside the target, rename on Commit(). A run that
// fails before Commit() leaves no half-written file (and removes the temporary); so does one
// stopped by SIGINT, SIGTERM or SIGHUP (a handler removes the temporaries, then the signal
// takes its default action).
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
  // Flushes and closes the temporary; InputError if writing failed. Commit() calls it.
  void Finish();
  void Commit();  // finishes and renames onto the target

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool finished_ = false, committed_ = false;
  int slot_ = -1;  // the temporary's slot for the signal handler
};

// Convenience: the whole content at once.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace maglev
