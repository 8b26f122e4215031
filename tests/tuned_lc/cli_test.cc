#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"
#include "tests/tuned_lc/test_util.h"

namespace maglev {
namespace {

using testing::RunMaglev;

TEST(TunedLcCli, RootsJson) {
  const auto r = RunMaglev("roots --model " + testing::JinHiguchiPath() + " --uncontrolled --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  // Uncontrolled: 6 envelope/body modes, no spurious root, unstable (Fig. 4).
  EXPECT_EQ(j["roots"].size(), 6u);
  EXPECT_TRUE(j["spurious_roots"].empty());
  EXPECT_GT(j["spectral_abscissa"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("dominant_pair"));
  // What was run (results/results_json.h): the command and the model file with its hash.
  EXPECT_EQ(j["command"].get<std::string>().rfind("maglev roots --model", 0), 0u);
  ASSERT_EQ(j["inputs"].size(), 1u);
  EXPECT_EQ(j["inputs"][0]["path"], testing::JinHiguchiPath());
  EXPECT_EQ(j["inputs"][0]["fnv1a64"].get<std::string>().size(), 16u);
}

TEST(TunedLcCli, BadInputExitsWithStatusTwo) {
  const testing::TempDir dir;
  const std::string path = dir.File("bad.toml");
  std::ifstream in(testing::JinHiguchiPath());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("R = 16.4"), 8, "R = -1.0");
  std::ofstream(path) << text;
  const auto r = RunMaglev("roots --model " + path);
  // README.md, "Exit status": 2 for bad input, with a message naming the key.
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("circuit.R"), std::string::npos) << r.output;
  // A malformed range is bad usage too.
  const auto d = RunMaglev("design --model " + testing::JinHiguchiPath() + " --Kp 5 --json " + dir.File("x.json"));
  EXPECT_EQ(d.status, 2) << d.output;
}

TEST(TunedLcCli, DesignPaperSignFailsWithStatusOne) {
  const testing::TempDir dir;
  const std::string out = dir.File("design.json");
  const auto r = RunMaglev("design --model " + testing::JinHiguchiPath() + " --sign -1 --json " + out);
  // No stabilising gains with sign -1 (see PaperSignAloneCannotStabilise): exit 1, plainly.
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("no gains within the bounds stabilise"), std::string::npos) << r.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["feasible"].get<bool>());
}

// No --sign: both conventions are searched (the issue: the paper's sign alone exits 1), the
// summary names the model file's sign (-1 in the bundled file, the paper's) and the one that
// stabilises (+1, PaperSignAloneCannotStabilise), and the margins are reported beside the
// abscissa: the JSON's margins are those of the loop broken at the supply amplitude, and the
// chosen sign's rows include the abscissa goal (< 0, met).
TEST(TunedLcCli, DesignWithoutSignTriesBothAndSaysWhichStabilises) {
  const testing::TempDir dir;
  const std::string out = dir.File("design.json");
  const auto r = RunMaglev("design --model " + testing::JinHiguchiPath() + " --json " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sign -1 (the model file's): NOT stabilising"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the model file's sign -1 does not stabilise; sign +1 does"), std::string::npos) << r.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["by_sign"].size(), 2u);
  EXPECT_EQ(j["sign"].get<int>(), 1);
  EXPECT_EQ(j["model_sign"].get<int>(), -1);
  EXPECT_TRUE(j["margins"]["Ms"].is_number());
  EXPECT_EQ(j["margins"]["break_point"], "supply amplitude E (the amplifier's input)");
  EXPECT_EQ(j["checks"][0]["name"], "spectral_abscissa");
  EXPECT_TRUE(j["checks"][0]["passes"].get<bool>());
  EXPECT_NE(j["command"].get<std::string>().find("--sign both"), std::string::npos);
}

// A margin goal: --max-Ms 10 is met (the unconstrained design has Ms 18, so the constraint is
// active and the design moves: its abscissa is worse than the unconstrained -21.83 1/s);
// --max-Ms 3 cannot be met (the search's best Ms is 6.6; the loop is fragile, docs/tuned_lc.md
// section 8) and exits 1 naming Ms.
TEST(TunedLcCli, MarginGoalIsMetOrTheFailureNamesIt) {
  const testing::TempDir dir;
  const std::string out = dir.File("design.json");
  const auto r = RunMaglev("design --model " + testing::JinHiguchiPath() + " --sign 1 --max-Ms 10 --json " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_LE(j["margins"]["Ms"].get<double>(), 10.0);
  EXPECT_GT(j["spectral_abscissa"].get<double>(), -21.8);
  const auto bad = RunMaglev("design --model " + testing::JinHiguchiPath() + " --sign 1 --max-Ms 3 --json " + out);
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("no gains within the bounds meet the goals (Ms"), std::string::npos) << bad.output;
}

TEST(TunedLcCli, DesignBothSignsVerifies) {
  const testing::TempDir dir;
  const std::string out = dir.File("design.json");
  const auto r = RunMaglev("design --model " + testing::JinHiguchiPath() +
                           " --sign both --verify --seed 3 --json " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["by_sign"].size(), 2u);  // each sign reported
  EXPECT_EQ(j["sign"].get<int>(), 1);   // only +1 stabilises (PaperSignAloneCannotStabilise)
  EXPECT_TRUE(j["verify"]["decays"].get<bool>());
  EXPECT_TRUE(j.contains("nominal_gains"));
}

}  // namespace
}  // namespace maglev
