// Fuzz harness of the readers of one file format (docs/fuzzing.md), built as maglev_fuzz_toml,
// maglev_fuzz_csv, maglev_fuzz_json, maglev_fuzz_lvm and maglev_fuzz_mat (MAGLEV_FUZZ_FORMAT):
// libFuzzer's entry point, driven by libFuzzer under Clang or by standalone_fuzz_driver.cc
// otherwise. Each input is written to a file and given to every reader of the format; a
// finding aborts with what was wrong:
// an exception other than InputError/SolverError (the exit-3 "internal error"), or a file
// accepted with a non-finite number. Crashes and sanitizer reports abort by themselves.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "fuzz/reader_checks.h"

namespace {

using maglev::fuzz::Reader;

struct NamedReader {
  const char* name;
  Reader read;
};

#define MAGLEV_STRINGIFY2(x) #x
#define MAGLEV_STRINGIFY(x) MAGLEV_STRINGIFY2(x)
constexpr const char* kFormat = MAGLEV_STRINGIFY(MAGLEV_FUZZ_FORMAT);

const std::vector<NamedReader>& Readers() {
  namespace f = maglev::fuzz;
  static const std::vector<NamedReader> readers = [] {
    const std::string format = kFormat;
    if (format == "toml")
      return std::vector<NamedReader>{{"model (LoadRig)", f::ReadAnyModel}, {"ring model", f::ReadRingModel},
                                      {"tuned-LC model", f::ReadLcModel}, {"geometry", f::ReadGeometry},
                                      {"tolerances", f::ReadTolerances}};
    if (format == "csv")
      return std::vector<NamedReader>{{"ring trace", f::ReadRingTrace}, {"tuned-LC trace", f::ReadLcTrace},
                                      {"heights", f::CurveReader("V_rms", "z")}, {"M(z) curve", f::CurveReader("z", "M")},
                                      {"headerless trace", f::ReadHeaderlessTrace}};
    if (format == "lvm") return std::vector<NamedReader>{{"LabVIEW trace", f::ReadLvmTrace}};
    if (format == "mat") return std::vector<NamedReader>{{"MATLAB trace", f::ReadMatTrace}};
    return std::vector<NamedReader>{{"results", f::ReadResultsJson}, {"baseline", f::ReadBaselineJson}};
  }();
  return readers;
}

// The file each input is written to, in a folder of this process (removed at a normal exit;
// after a crash it holds the input that crashed).
const std::string& InputPath() {
  static const std::string path = [] {
    std::string templ = (std::filesystem::temp_directory_path() / "maglev-fuzz-XXXXXX").string();
    const std::string dir = mkdtemp(templ.data());
    static const std::string removed = dir;
    std::atexit([] { std::filesystem::remove_all(removed); });
    return dir + "/input." + kFormat;
  }();
  return path;
}

[[noreturn]] void Finding(const char* reader, const std::string& what) {
  std::fprintf(stderr, "maglev fuzz finding: %s reader: %s (input kept in %s)\n", reader, what.c_str(),
               InputPath().c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(InputPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  for (const NamedReader& r : Readers()) {
    try {
      const std::string problem = r.read(InputPath());
      if (!problem.empty()) Finding(r.name, "accepted with a non-finite number: " + problem);
    } catch (const maglev::InputError&) {
    } catch (const maglev::SolverError&) {
    } catch (const std::exception& e) {
      Finding(r.name, std::string("exception other than InputError/SolverError: ") + e.what());
    }
  }
  return 0;
}
