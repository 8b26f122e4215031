// What already works, kept (issue 14, part 6): a SIGINT or SIGTERM in the middle of
// `maglev identify` leaves no output file (not even a temporary), and a seeded identification
// gives bit-identical results with one and with two threads.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kRing = SourcePath("datasets/thomson_ring/maximov2020.toml");
const std::string kTrace120 = SourcePath("datasets/thomson_ring/traces/switch_on_120V.csv");
const std::string kTrace170 = SourcePath("datasets/thomson_ring/traces/switch_on_170V.csv");

// Starts `maglev args...` with stdout and stderr to /dev/null; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(MAGLEV_CLI));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(MAGLEV_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

class Interrupted : public ::testing::TestWithParam<int> {};

TEST_P(Interrupted, IdentifyLeavesNoOutputFile) {
  const int signal_number = GetParam();
  TempDir dir;
  // Many starts of a three-parameter fit on both traces: tens of seconds of work, so the
  // signal lands in the middle of the fit (checked below: the process dies by the signal
  // instead of exiting).
  const pid_t pid = Spawn({"identify", "--model", kRing, "--trace", kTrace120, "--trace", kTrace170,
                           "--free", "R1,l1,R2", "--starts", "200", "--threads", "1", "--json",
                           dir.path() + "/out.json", "--out-model", dir.path() + "/fitted.toml",
                           "--fitted-traces", dir.path()});
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // past reading and the first runs
  ASSERT_EQ(kill(pid, signal_number), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "identify finished before the signal (status " << status << ")";
  EXPECT_EQ(WTERMSIG(status), signal_number);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) left.push_back(e.path().string());
  EXPECT_TRUE(left.empty()) << "left behind: " << left.front();
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, Interrupted, ::testing::Values(SIGINT, SIGTERM));

// The JSON of a seeded two-start identification of R1 and R2 with `threads` worker threads.
nlohmann::json SeededIdentify(const TempDir& dir, int threads) {
  const std::string out = dir.path() + "/t" + std::to_string(threads) + ".json";
  const auto r = RunMaglev("identify --model " + kRing + " --trace " + kTrace120 +
                           " --free R1,R2 --starts 2 --seed 7 --threads " + std::to_string(threads) +
                           " --json " + out);
  EXPECT_EQ(r.status, 0) << r.output;
  return nlohmann::json::parse(ReadFile(out));
}

TEST(SeededIdentify, IsBitIdenticalForOneAndTwoThreads) {
  TempDir dir;
  nlohmann::json one = SeededIdentify(dir, 1), two = SeededIdentify(dir, 2);
  for (nlohmann::json* j : {&one, &two}) j->at("statistics").erase("seconds");
  // Exact equality is the property under test: the starts are drawn from the seed before the
  // threads run, each start's arithmetic is sequential, and the best is picked by a fixed rule,
  // so the thread count must not change one bit (the measurement over repeated runs).
  // The wall times and the command line (which records --threads) differ by design.
  for (const char* key : {"parameters", "correlation", "statistics", "derived", "directions", "termination"})
    EXPECT_EQ(one.at(key), two.at(key)) << key;
  ASSERT_EQ(one.at("starts").size(), two.at("starts").size());
  for (size_t k = 0; k < one.at("starts").size(); ++k) {
    nlohmann::json a = one.at("starts")[k], b = two.at("starts")[k];
    EXPECT_EQ(a, b) << "start " << k;
  }
}

}  // namespace
}  // namespace maglev
