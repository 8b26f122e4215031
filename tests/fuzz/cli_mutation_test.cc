// Seeded mutation test of the commands that read each input kind, run as a user runs them:
// every run must end with exit status 0, 1 or 2 (never a signal, a sanitizer abort, a hang or
// the exit-3 internal error), print and write no non-finite number when it succeeds, and leave
// no file behind when it fails. The commands are the fast ones of each kind (a rejected file
// fails in milliseconds; an accepted one runs the whole job), so fewer mutations run here than
// in the in-process reader test: MAGLEV_FUZZ_CLI_MUTATIONS sets the count per kind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/mutator.h"
#include "fuzz/non_finite.h"
#include "test_support.h"

namespace maglev {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::SourcePath;
using testing::TempDir;

// Per kind: enough to reach every mutation operator several times (7 operators, 1-3 each).
constexpr int kDefaultCliMutations = 40;
// Seconds a run may take before it counts as a hang (the slowest accepted job takes < 2 s).
constexpr int kHangSeconds = 60;

int CliMutationCount() {
  const char* v = std::getenv("MAGLEV_FUZZ_CLI_MUTATIONS");
  return v && *v ? std::atoi(v) : kDefaultCliMutations;
}

struct CommandRun {
  bool exited = false;  // false: killed by a signal (or the shell could not run it)
  int status = -1;      // exit status, or the signal number
  std::string output;   // stdout and stderr
};

CommandRun RunCommand(const std::string& args) {
  CommandRun r;
  const std::string cmd = "timeout -s KILL " + std::to_string(kHangSeconds) + " " + MAGLEV_CLI + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.exited = WIFEXITED(raw);
  r.status = r.exited ? WEXITSTATUS(raw) : WTERMSIG(raw);
  // `timeout -s KILL` reports a killed child as 128 + 9 = 137; a sanitizer abort gives 134.
  if (r.exited && r.status > 128) r.exited = false, r.status -= 128;
  return r;
}

// Every file under `dir`, relative to it.
std::vector<std::string> FilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (!e.is_directory()) files.push_back(fs::relative(e.path(), dir).string());
  return files;
}

// What exit status 1 means for a command.
enum class ExitOne {
  kFailedJob,  // the job failed: it must leave nothing behind
  kVerdict,    // `report --baseline` found a regression: its report is written, as after exit 0
};

// Runs `args` (with {input} replaced by the mutated file and {out} by an empty output folder)
// on mutations of `seed_file`.
void FuzzCommand(const std::string& seed_file, const std::string& extension, const std::string& args,
                 uint64_t first_seed, ExitOne exit_one = ExitOne::kFailedJob) {
  TempDir dir;
  const std::string input = dir.path() + "/in/input" + extension, out = dir.path() + "/out";
  fs::create_directories(dir.path() + "/in");
  const std::string seed_text = ReadFile(seed_file);
  ASSERT_FALSE(seed_text.empty()) << seed_file;
  auto command = [&] {
    std::string c = args;
    for (const auto& [key, value] : {std::pair{std::string("{input}"), input}, {std::string("{out}"), out}})
      for (size_t at; (at = c.find(key)) != std::string::npos;) c.replace(at, key.size(), value);
    return c;
  };
  std::vector<std::string> failures;
  std::array<int, 3> statuses{};
  const uint64_t first = fuzz::FirstSeed(first_seed);
  const int count = CliMutationCount();
  for (int i = -1; i < count; ++i) {  // i = -1: the seed unmutated, which must succeed
    const uint64_t seed = first + static_cast<uint64_t>(i);
    const fuzz::Mutation m = i < 0 ? fuzz::Mutation{seed_text, "unmutated"} : fuzz::Mutate(seed_text, seed);
    fs::remove_all(out);
    fs::create_directories(out);
    std::ofstream(input, std::ios::binary) << m.text;
    const CommandRun r = RunCommand(command());
    const std::string where = "seed " + std::to_string(seed) + " (" + m.description + "): ";
    if (i < 0) {
      ASSERT_TRUE(r.exited && r.status == 0) << "unmutated " << seed_file << ": " << r.output;
    }
    if (!r.exited) {
      failures.push_back(where + "killed by signal " + std::to_string(r.status) + "\n" + r.output);
      continue;
    }
    if (r.status > 2) {
      failures.push_back(where + "exit status " + std::to_string(r.status) + "\n" + r.output);
      continue;
    }
    ++statuses[static_cast<size_t>(r.status)];
    const std::vector<std::string> written = FilesUnder(out);
    const bool succeeded = r.status == 0 || (r.status == 1 && exit_one == ExitOne::kVerdict);
    if (!succeeded && !written.empty()) failures.push_back(where + "exit " + std::to_string(r.status) + " left " + written[0]);
    if (FilesUnder(dir.path() + "/in").size() != 1) failures.push_back(where + "a file appeared beside the input");
    if (succeeded) {
      std::string problem = fuzz::NonFiniteToken(r.output);
      if (!problem.empty()) failures.push_back(where + "exit " + std::to_string(r.status) + " with a non-finite number in its output, " + problem);
      for (const std::string& f : written)
        if (!(problem = fuzz::NonFiniteToken(ReadFile(out + "/" + f))).empty())
          failures.push_back(where + "exit " + std::to_string(r.status) + " with a non-finite number in " + f + ", " + problem);
    }
  }
  std::ostringstream listed;
  for (size_t k = 0; k < failures.size() && k < 10; ++k) listed << failures[k] << "\n";
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << count << " runs failed:\n" << listed.str();
  EXPECT_GT(statuses[2], 0) << "no mutation was rejected: the mutations do not reach the reader";
  std::cout << count << " mutations (and the seed) through maglev " << args << ": exit 0: " << statuses[0] << ", 1: " << statuses[1]
            << ", 2: " << statuses[2] << "\n";
}

TEST(CliMutation, EquilibriumRingModel) {
  FuzzCommand(SourcePath("datasets/thomson_ring/maximov2020.toml"), ".toml",
              "equilibrium --model {input} --json {out}/eq.json", 11000000);
}

TEST(CliMutation, InductanceGeometry) {
  FuzzCommand(SourcePath("datasets/thomson_ring/maximov2020_geometry.toml"), ".toml",
              "inductance --geometry {input} --z 0:0.02:0.01 --out {out}/mz.csv", 12000000);
}

TEST(CliMutation, RootsTunedLc) {
  FuzzCommand(SourcePath("datasets/tuned_lc/jin_higuchi1996.toml"), ".toml",
              "roots --model {input} --json", 13000000);
}

TEST(CliMutation, ValidateTrace) {
  FuzzCommand(SourcePath("datasets/thomson_ring/traces/dialects/canonical.csv"), ".csv",
              "validate --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") +
                  " --trace {input} --json {out}/v.json",
              14000000);
}

TEST(CliMutation, FitHeights) {
  FuzzCommand(SourcePath("datasets/thomson_ring/heights_synthetic.csv"), ".csv",
              "fit semi-empirical --heights {input} --model " + SourcePath("datasets/thomson_ring/maximov2020.toml") +
                  " --json {out}/fit.json",
              15000000);
}

TEST(CliMutation, FitCurve) {
  FuzzCommand(SourcePath("tests/reports/fixtures/mz_curve.csv"), ".csv",
              "fit exponential --curve {input} --json {out}/fit.json", 16000000);
}

TEST(CliMutation, ReportResultsJson) {
  FuzzCommand(SourcePath("tests/reports/fixtures/exponential_fit.json"), ".json",
              "report --no-progress --results {input} --out {out}/report.html", 17000000);
}

// A baseline of the fixture's own quantities, so that the unmutated regression report passes.
class CliRegressionMutation : public ::testing::Test {
 protected:
  void SetUp() override {
    const CommandRun r = RunCommand("report --no-progress --results " + results_ + " --write-baseline " + baseline_ +
                             " --out " + seeds_.path() + "/report.html");
    ASSERT_TRUE(r.exited && r.status == 0) << r.output;
  }
  TempDir seeds_;
  const std::string results_ = SourcePath("tests/reports/fixtures/exponential_fit.json");
  const std::string baseline_ = seeds_.path() + "/baseline.json";
};

TEST_F(CliRegressionMutation, BaselineJson) {
  FuzzCommand(baseline_, ".json", "report --no-progress --results " + results_ + " --baseline {input} --out {out}/report.html",
              18000000, ExitOne::kVerdict);
}

TEST_F(CliRegressionMutation, TolerancesToml) {
  FuzzCommand(SourcePath("tests/fuzz/seeds/tolerances.toml"), ".toml",
              "report --no-progress --results " + results_ + " --baseline " + baseline_ +
                  " --tolerances {input} --out {out}/report.html",
              19000000, ExitOne::kVerdict);
}

}  // namespace
}  // namespace maglev
