// Output paths are checked before any work, for every command that writes files: an output
// that would replace an input, one into a missing folder, or two outputs on one path are exit
// 2 with a message naming the option, and no output file appears.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kRing = SourcePath("datasets/thomson_ring/maximov2020.toml");
const std::string kLc = SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
const std::string kHeights = SourcePath("datasets/thomson_ring/heights_synthetic.csv");

TEST(CommandOutputs, AreCheckedBeforeTheWorkAndNeverReplaceAnInput) {
  TempDir dir;
  // A copy of the model, so that a failure to refuse cannot damage the bundled file.
  const std::string model = dir.File("ring.toml", ReadFile(kRing));
  const std::string missing = dir.path() + "/missing/out";
  struct Case {
    std::string args, option, message;
    std::vector<std::string> must_not_exist;
  };
  const std::vector<Case> cases = {
      {"simulate --model " + model + " --duration 0.1 --out " + model, "--out", "is an input", {}},
      {"simulate --model " + model + " --duration 0.1 --out " + missing + ".csv", "--out", "does not exist", {}},
      {"equilibrium --model " + model + " --json " + dir.path() + "/e.json --waveform " + dir.path() + "/e.json",
       "--waveform", "another output", {dir.path() + "/e.json"}},
      {"fit semi-empirical --heights " + kHeights + " --model " + model + " --json " + dir.path() +
           "/f.json --out-model " + missing + ".toml",
       "--out-model", "does not exist", {dir.path() + "/f.json"}},
      {"design --model " + kLc + " --json " + kLc, "--json", "is an input", {}},
      {"report --results " + SourcePath("tests/reports/fixtures/exponential_fit.json") + " --out " +
           dir.path() + "/r.html --write-baseline " + missing + ".json",
       "--write-baseline", "does not exist", {dir.path() + "/r.html"}},
  };
  for (const Case& c : cases) {
    const auto r = RunMaglev(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.option), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    for (const std::string& path : c.must_not_exist) EXPECT_FALSE(std::filesystem::exists(path)) << path;
  }
  EXPECT_EQ(ReadFile(model), ReadFile(kRing));  // the input is untouched
}

}  // namespace
}  // namespace maglev
