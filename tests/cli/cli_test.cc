// End-to-end tests of the `maglev` command line: help, version, outputs, and bad input
// (every error names the file and key or line, and exits with status 2).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "io/csv.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kModel = SourcePath("datasets/thomson_ring/maximov2020.toml");

// A valid ring model with `replace` substituted for `find` (to make one thing wrong).
std::string ModelWith(const std::string& find, const std::string& replace) {
  std::string text = ReadFile(kModel);
  const size_t at = text.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  if (at != std::string::npos) text.replace(at, find.size(), replace);
  return text;
}

TEST(Cli, HelpListsEverySubcommandAndVersionPrints) {
  const auto help = RunMaglev("--help");
  EXPECT_EQ(help.status, 0);
  for (const char* cmd : {"simulate", "equilibrium"})
    EXPECT_NE(help.output.find(cmd), std::string::npos) << cmd;
  const auto sim_help = RunMaglev("simulate --help");
  EXPECT_EQ(sim_help.status, 0);
  for (const char* opt : {"--rtol", "--atol", "--duration", "--V-rms", "--rate", "--out"})
    EXPECT_NE(sim_help.output.find(opt), std::string::npos) << opt;
  const auto version = RunMaglev("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.output.find("maglev 0."), std::string::npos) << version.output;
}

TEST(Cli, SimulateWritesTheTraceAndSummary) {
  TempDir dir;
  const std::string out = dir.path() + "/trace.csv";
  const auto r = RunMaglev("simulate --model " + kModel + " --duration 0.5 --rate 1000 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("lift-off at t ="), std::string::npos) << r.output;
  const CsvTable t = ReadCsv(out);
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "v", "i1", "i2", "z", "zdot"}));
  EXPECT_EQ(t.rows(), 501u);  // 0.5 s at 1 kHz, both ends included
}

// The trace is streamed into a temporary beside --out while the run goes on; a run that fails
// (here the ring leaves a table M(z) ending at 5 cm, SolverError, exit 1) leaves neither the
// file nor the temporary.
TEST(Cli, FailedSimulateLeavesNoTrace) {
  TempDir dir;
  std::string curve = "z,M\n";
  for (int k = 0; k <= 10; ++k) {
    const double z = 0.005 * k;
    curve += std::to_string(z) + "," + std::to_string(464e-6 * std::exp(-4.77562 * z) + 88e-6 * std::exp(-22.74612 * z)) + "\n";
  }
  dir.File("curve.csv", curve);
  std::string text = ReadFile(kModel);
  text = text.substr(0, text.find("[mutual_inductance]")) + "[mutual_inductance]\nmodel = \"table\"\ncurve = \"curve.csv\"\n";
  const std::string model = dir.File("short_table.toml", text);
  const std::string out = dir.path() + "/trace.csv";
  // 200 kHz: several 64 kB blocks reach the temporary before the ring leaves the table.
  const auto r = RunMaglev("simulate --model " + model + " --duration 1 --rate 200000 --out " + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("left the modelled range"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find("trace.csv"), std::string::npos) << entry.path();
}

TEST(Cli, EquilibriumJsonHasTheDocumentedKeys) {
  const auto r = RunMaglev("equilibrium --model " + kModel + " --V-rms 120 170 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto all = nlohmann::json::parse(r.output);
  // What was run: the command and the model file with its hash (results/results_json.h).
  EXPECT_EQ(all["command"].get<std::string>().rfind("maglev equilibrium --model", 0), 0u);
  ASSERT_EQ(all["inputs"].size(), 1u);
  EXPECT_EQ(all["inputs"][0]["path"], kModel);
  EXPECT_EQ(all["inputs"][0]["fnv1a64"].get<std::string>().size(), 16u);
  const auto& j = all["equilibria"];
  ASSERT_EQ(j.size(), 2u);
  for (const char* key : {"z0_perturbation", "z0_periodic", "i1_rms", "i2_rms", "i1_rms_exact",
                          "i2_rms_exact", "mean_force", "mean_force_exact"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  EXPECT_LT(j[0]["z0_periodic"].get<double>(), j[1]["z0_periodic"].get<double>());
}

struct BadInput {
  std::string name, find, replace, expect;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class CliBadModel : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadModel, ExitsTwoNamingFileAndKey) {
  const BadInput& c = GetParam();
  TempDir dir;
  const std::string path = dir.File("model.toml", ModelWith(c.find, c.replace));
  for (const char* cmd : {"simulate", "equilibrium"}) {
    const auto r = RunMaglev(std::string(cmd) + " --model " + path);
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find(path), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadModel,
    ::testing::Values(
        BadInput{"malformed", "[circuit]", "[circuit", "invalid TOML"},
        BadInput{"missing_key", "R1 = 10.2", "", "key 'circuit.R1': missing"},
        BadInput{"unknown_key", "R1 = 10.2", "R1 = 10.2\nR3 = 1.0", "key 'circuit.R3': unknown key"},
        BadInput{"negative_resistance", "R1 = 10.2", "R1 = -10.2", "key 'circuit.R1': must be in [1e-06, 1e+06] Ohm"},
        BadInput{"wrong_type", "m = 0.053", "m = \"heavy\"", "key 'mechanics.m': expected a number"},
        BadInput{"inductance_matrix", "l2 = 58.2e-6", "l2 = 5e-6", "l1*l2"},
        BadInput{"unknown_model", "model = \"exponential\"", "model = \"magic\"", "mutual_inductance.model"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) { return param_info.param.name; });

TEST(Cli, BadTablesAndTracesExitTwoNamingTheLine) {
  TempDir dir;
  const std::string unsorted = dir.File("curve.csv", "z,M\n0,5e-4\n0.1,3e-4\n0.05,4e-4\n");
  const std::string model = dir.File(
      "table.toml", ModelWith("model = \"exponential\"", "model = \"table\"\ncurve = \"curve.csv\"\n#"));
  // The exponential parameters stay behind as unknown keys unless removed: drop them.
  std::string text = ReadFile(model);
  for (const char* key : {"alpha1", "alpha2", "beta1", "beta2"}) {
    const size_t at = text.find(std::string(key) + " =");
    text.erase(at, text.find('\n', at) - at + 1);
  }
  std::ofstream(model) << text;
  auto r = RunMaglev("simulate --model " + model);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(unsorted + ":4"), std::string::npos) << r.output;

  const std::string text_cell = dir.File("trace.csv", "t,v\n0,0\n0.001,abc\n");
  r = RunMaglev("simulate --model " + kModel + " --supply-trace " + text_cell);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(text_cell + ":3: column 'v': not a number"), std::string::npos) << r.output;
  const std::string no_t = dir.File("no_t.csv", "time,v\n0,0\n0.001,1\n");
  r = RunMaglev("simulate --model " + kModel + " --supply-trace " + no_t);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("missing column 't'"), std::string::npos) << r.output;
}

TEST(Cli, BadOptionsExitTwo) {
  EXPECT_EQ(RunMaglev("simulate --model " + kModel + " --rtol -1").status, 2);
  EXPECT_EQ(RunMaglev("simulate --model /nonexistent.toml").status, 2);
  EXPECT_EQ(RunMaglev("frobnicate").status, 2);
}

TEST(Cli, SolverFailureExitsOneWithoutWritingTheTrace) {
  // A table M(z) ending at 2 cm: the ring leaves the modelled range during the transient.
  TempDir dir;
  dir.File("short.csv", "z,M\n0,5.52e-4\n0.01,4.9e-4\n0.02,4.4e-4\n");
  std::string text = ModelWith("model = \"exponential\"", "model = \"table\"\ncurve = \"short.csv\"");
  for (const char* key : {"alpha1", "alpha2", "beta1", "beta2"}) {
    const size_t at = text.find(std::string(key) + " =");
    text.erase(at, text.find('\n', at) - at + 1);
  }
  const std::string model = dir.File("m.toml", text);
  const std::string out = dir.path() + "/trace.csv";
  // 200 kHz: several 64 kB blocks reach the temporary before the ring leaves the table.
  const auto r = RunMaglev("simulate --model " + model + " --duration 1 --rate 200000 --out " + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("left the modelled range"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace maglev
