// All the output files of one command: each path is checked before the work starts, and the
// files appear together when it has finished (each written to a temporary beside it, then all
// renamed), or not at all.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace maglev {

class OutputSet {
 public:
  // `inputs`: the command's input files, which no output may replace.
  explicit OutputSet(std::vector<std::string> inputs);
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  enum class Kind {
    kFile,          // its folder must exist and be writable
    kFolder,        // a folder for several outputs: writable, or creatable in a writable folder
    kFileInFolder,  // a file in a kFolder output (which was checked)
  };
  // InputError naming `option` unless `path` can be written as `kind`: not an input, not another
  // output, and not a folder where a file is expected.
  void Expect(const std::string& option, const std::string& path, Kind kind = Kind::kFile);
  // A file to write at Commit (its path, or its folder, checked by Expect).
  void Add(const std::string& path, std::string content);
  // Writes every file to its temporary (io/atomic_file.h), then renames them all onto their
  // paths (creating an expected folder first). InputError naming the file if one cannot be
  // written; then nothing is renamed and the temporaries are removed.
  void Commit();

 private:
  std::vector<std::string> inputs_, expected_;
  std::vector<std::pair<std::string, std::string>> files_;  // path, content
};

}  // namespace maglev
