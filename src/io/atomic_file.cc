#include "io/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "common/errors.h"

namespace maglev {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  temp_path_ = path_ + ".tmp." + std::to_string(getpid());
  out_.open(temp_path_, std::ios::out | std::ios::trunc);
  if (!out_) throw InputError(path_ + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_path_.c_str());
  }
}

void AtomicFile::Finish() {
  if (finished_) return;
  out_.flush();
  out_.close();
  if (!out_) throw InputError(path_ + ": write failed");
  finished_ = true;
}

void AtomicFile::Commit() {
  Finish();
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) throw InputError(path_ + ": cannot rename temporary file: " + ec.message());
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.Commit();
}

}  // namespace maglev
