// `maglev fit`, `maglev identify` and `maglev simulate --noise` end to end: outputs, the
// results JSON, model files other commands accept, and exit statuses with messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <cmath>

#include "io/csv.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kModel = SourcePath("datasets/thomson_ring/maximov2020.toml");

// A short noisy trace at 170 V (v, i1 at 5 kHz; z at 120 fps) of the perturbed truth of
// datasets/thomson_ring/traces (so that a fit from Table 1 has work to do).
std::string MakeTrace(const TempDir& dir, const std::string& name, double duration = 0.3) {
  const std::string path = dir.File(name);
  const auto r = RunMaglev("simulate --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") +
                           " --V-rms 170 --duration " +
                           std::to_string(duration) +
                           " --noise i1=0.05,v=0.2,z=0.001 --seed 3 --z-rate 120 --channels v,i1,z --out " + path);
  EXPECT_EQ(r.status, 0) << r.output;
  return path;
}

TEST(SimulateNoise, IsSeededAndDecimatesTheCamera) {
  TempDir dir;
  const std::string a = MakeTrace(dir, "a.csv"), b = MakeTrace(dir, "b.csv");
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  const CsvTable t = ReadCsv(a);
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "v", "i1", "z"}));
  const size_t z = *t.Find("z");
  size_t frames = 0;
  for (uint8_t p : t.present[z]) frames += p;
  EXPECT_EQ(frames, 37u);  // frames at k/120 s for t in [0, 0.3]
  const auto other = RunMaglev("simulate --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") +
                               " --V-rms 170 --duration 0.3 --noise i1=0.05,v=0.2,z=0.001 --seed 4 "
                               "--z-rate 120 --channels v,i1,z --out " + dir.File("c.csv"));
  EXPECT_EQ(other.status, 0) << other.output;
  EXPECT_NE(ReadFile(dir.File("c.csv")), ReadFile(a));
  const auto bad = RunMaglev("simulate --model " + kModel + " --duration 0.01 --noise x=1 --out " + dir.File("d.csv"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("no channel 'x'"), std::string::npos) << bad.output;
}

TEST(FitCli, CurveFitsWriteResultsAndModels) {
  TempDir dir;
  const std::string json = dir.File("gap.json");
  const auto gap = RunMaglev("fit inductance-gap --data " + SourcePath("datasets/tuned_lc/inductance_gap.csv") +
                             " --x-e 1.4e-3 --json " + json);
  ASSERT_EQ(gap.status, 0) << gap.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["termination"]["type"], "CONVERGENCE");
  EXPECT_NEAR(j["derived"]["L_e"]["value"].get<double>(), 19.2e-3, 0.1e-3);
  EXPECT_TRUE(j["parameters"]["k1"]["std_error"].is_number());
  EXPECT_EQ(j["inputs"][0]["fnv1a64"].get<std::string>().size(), 16u);
  EXPECT_EQ(j["correlation"]["matrix"].size(), 3u);

  const std::string curve = dir.File("m.csv"), model = dir.File("se.toml");
  const auto se = RunMaglev("fit semi-empirical --heights " + SourcePath("datasets/thomson_ring/heights_synthetic.csv") +
                            " --model " + kModel + " --curve-out " + curve + " --out-model " + model);
  ASSERT_EQ(se.status, 0) << se.output;
  EXPECT_NE(se.output.find("model = \"semi_empirical\""), std::string::npos) << se.output;
  const auto sim = RunMaglev("simulate --model " + model + " --duration 0.05");
  EXPECT_EQ(sim.status, 0) << sim.output;

  const auto exp_fit = RunMaglev("fit exponential --curve " + curve + " --json " + dir.File("e.json"));
  EXPECT_EQ(exp_fit.status, 0) << exp_fit.output;
  EXPECT_NE(exp_fit.output.find("max_relative_deviation"), std::string::npos) << exp_fit.output;

  std::ofstream(dir.File("bad.csv")) << "z,M\n0,1e-4\n0.01,nan\n";
  const auto bad = RunMaglev("fit exponential --curve " + dir.File("bad.csv"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("bad.csv:3"), std::string::npos) << bad.output;
}

TEST(IdentifyCli, FitsAndWritesJsonModelAndFittedTraces) {
  TempDir dir;
  const std::string trace = MakeTrace(dir, "a.csv");
  const std::string json = dir.File("out.json"), model = dir.File("fitted.toml");
  const auto r = RunMaglev("identify --model " + kModel + " --trace " + trace +
                           " --free R1,l1 --json " + json + " --out-model " + model +
                           " --fitted-traces " + dir.path());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  for (const char* key : {"command", "version", "inputs", "parameters", "correlation", "statistics",
                          "termination", "identifiability"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["parameters"]["R1"]["unit"], "Ohm");
  // Four starts by default (the model file, then three seeded perturbations), recorded with
  // the seed; this well-posed fit brings every one to the same optimum: costs within 0.5, i.e.
  // 2 Δcost < 1, far below χ²₁'s 3.84 (the stopping tolerances and rtol 1e-6 leave ~0.1).
  ASSERT_EQ(j["starts"].size(), 4u);
  for (const auto& s : j["starts"])
    EXPECT_NEAR(s["final_cost"].get<double>(), j["starts"][0]["final_cost"].get<double>(), 0.5) << s.dump();
  EXPECT_NE(j["command"].get<std::string>().find("--starts 4 --seed 1"), std::string::npos);
  EXPECT_FALSE(j["parameters"]["R1"]["fixed"].get<bool>());
  EXPECT_TRUE(j["parameters"]["m"]["fixed"].get<bool>());
  EXPECT_TRUE(j["parameters"]["m"]["std_error"].is_null());
  EXPECT_EQ(j["inputs"].size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(dir.File("a_fit.csv")));
  const auto sim = RunMaglev("simulate --model " + model + " --duration 0.05");
  EXPECT_EQ(sim.status, 0) << sim.output;
}

TEST(IdentifyCli, BadInputExitsWith2AndNamesTheCause) {
  TempDir dir;
  const std::string trace = MakeTrace(dir, "a.csv", 0.3);
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"--free R1,foo", "unknown parameter 'foo'"},
      {"--free R1 --bounds R1=12:20", "lies outside its bounds"},
      {"--free R1 --noise x=0.1", "no channel 'x'"},
      {"--free R1 --bounds R1=12", "expected name=lower:upper"},
      {"--free R1 --initial-state fit:q", "has no state 'q' (its states: i1, i2, z, zdot)"},
      {"--free R1 --initial-state fit:z,z", "'z' is given twice"},
      {"--free R1 --initial-state somewhere", "expected rest, fit or fit:<state>"},
      {"--free R1 --initial-state fit:z --bounds x0.i1[1]=0:1", "'x0.i1[1]' is not a fitted initial state"},
      {"--free R1 --initial-state fit:z --bounds x0.z[1]=0.5:0.2", "need lower < upper"},
  };
  for (const Case& c : cases) {
    const auto r = RunMaglev("identify --model " + kModel + " --trace " + trace + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.args << "\n" << r.output;
  }
  // A NaN cell names the file and line.
  std::string text = ReadFile(trace);
  const size_t at = text.find('\n', text.find("t,v,i1,z")) + 1;
  const size_t comma = text.find(',', at);
  text.replace(comma + 1, text.find(',', comma + 1) - comma - 1, "nan");
  std::ofstream(dir.File("nan.csv")) << text;
  const auto nan = RunMaglev("identify --model " + kModel + " --trace " + dir.File("nan.csv") + " --free R1");
  EXPECT_EQ(nan.status, 2) << nan.output;
  EXPECT_NE(nan.output.find("nan.csv:"), std::string::npos) << nan.output;
}

TEST(IdentifyCli, BadProfileListsExitWith2AndNameTheParameter) {
  // Checked before the fit: an unknown name, a fixed parameter or sensor, an empty list, a
  // name given twice, and 'all' among names.
  TempDir dir;
  const std::string trace = MakeTrace(dir, "a.csv", 0.3);
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"--profile R1,foo", "--profile: unknown parameter 'foo'"},
      {"--profile m", "--profile: 'm' is fixed (not in --free)"},
      {"--profile z.offset", "--profile: 'z.offset' is fixed (not in --free)"},
      {"--profile ''", "--profile: the list is empty"},
      {"--profile ,", "--profile: the list is empty"},
      {"--profile l1,l1", "--profile: 'l1' is given twice"},
      {"--profile all,R1", "--profile: 'all' stands alone"},
  };
  for (const Case& c : cases) {
    const auto r = RunMaglev("identify --model " + kModel + " --trace " + trace + " --free R1,l1 " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(IdentifyCli, ProfilesAreWrittenToTheJsonAndTheCommand) {
  // --profile all on a well-determined two-parameter ring fit: both profiles cross the
  // threshold on both sides, and each likelihood-ratio interval holds the estimate.
  TempDir dir;
  const std::string trace = MakeTrace(dir, "a.csv", 0.3);
  const std::string json = dir.File("out.json");
  const auto r = RunMaglev("identify --model " + kModel + " --trace " + trace +
                           " --free R1,l1 --noise i1=0.05,z=0.001 --profile all --profile-points 3 --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_NE(j["command"].get<std::string>().find("--profile all --profile-points 3"), std::string::npos);
  const nlohmann::json& p = j["profiles"];
  EXPECT_EQ(p["rule"], "chi2(1)");
  ASSERT_EQ(p["parameters"].size(), 2u);
  for (const nlohmann::json& q : p["parameters"]) {
    EXPECT_EQ(q["verdict"], "identifiable") << q.dump();
    const double value = q["value"].get<double>();
    EXPECT_LT(q["interval"][0].get<double>(), value) << q.dump();
    EXPECT_GT(q["interval"][1].get<double>(), value) << q.dump();
  }
}

TEST(IdentifyCli, NonConvergenceExitsWith1AndWritesNothing) {
  TempDir dir;
  const std::string trace = MakeTrace(dir, "a.csv", 0.2);
  const std::string json = dir.File("out.json");
  const auto r = RunMaglev("identify --model " + kModel + " --trace " + trace +
                           " --free R1,l1,alpha1 --bounds R1=1:100 --max-iterations 1 --json " + json);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("did not converge"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(json));
}

TEST(IdentifyCli, UnwritableOutputsFailBeforeTheFitAndLeaveNoFile) {
  // Every output path is checked before the fit (which takes seconds): a --out-model into a
  // missing folder or onto an input, and two outputs on one path, are exit 2 at once, and
  // none of the outputs (the JSON first of all) appears.
  TempDir dir;
  const std::string trace = MakeTrace(dir, "a.csv", 0.2);
  const std::string json = dir.path() + "/r.json";
  const std::string base = "identify --model " + kModel + " --trace " + trace + " --free R1 --json " + json;
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {" --out-model " + dir.path() + "/missing/fitted.toml", "does not exist"},
      {" --out-model " + trace, "is an input of this command"},
      {" --out-model " + json, "is given for another output too"},
      {" --fitted-traces " + dir.File("note.txt", "a file"), "exists and is not a folder"},
  };
  for (const Case& c : cases) {
    const auto r = RunMaglev(base + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output.find("termination"), std::string::npos) << "the fit ran: " << r.output;
    EXPECT_FALSE(std::filesystem::exists(json)) << c.args;
  }
  // All outputs together once the fit has run.
  const std::string model = dir.path() + "/fitted.toml", fitted = dir.path() + "/fitted";
  const auto ok = RunMaglev(base + " --out-model " + model + " --fitted-traces " + fitted);
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_TRUE(std::filesystem::exists(json));
  EXPECT_TRUE(std::filesystem::exists(model));
  EXPECT_TRUE(std::filesystem::exists(fitted + "/a_fit.csv"));
}

TEST(ValidateCli, HeldOutTracesOfTheTruthPassAndAWrongModelIsAMisfit) {
  // The truth of datasets/thomson_ring/traces simulated twice with different noise seeds: the
  // truth validated on one of them has white residuals of the noise's size (no misfit) and an
  // NRMSE fit near 100 %; Table 1 (4-10 % off the truth) is a misfit on the same data.
  TempDir dir;
  const std::string truth = SourcePath("datasets/thomson_ring/traces/truth.toml");
  const std::string held_out = dir.File("held_out.csv");
  ASSERT_EQ(RunMaglev("simulate --model " + truth + " --V-rms 170 --duration 0.5 --noise i1=0.05,v=0.2,z=0.001"
                      " --seed 11 --z-rate 120 --channels v,i1,z --out " + held_out).status, 0);
  const std::string json = dir.path() + "/v.json";
  const auto good = RunMaglev("validate --model " + truth + " --trace " + held_out +
                              " --noise i1=0.05,z=0.001 --json " + json + " --predicted " + dir.path() + "/p");
  ASSERT_EQ(good.status, 0) << good.output;
  EXPECT_EQ(good.output.find("misfit"), std::string::npos) << good.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["termination"]["type"], "VALIDATION");
  for (const auto& ch : j["statistics"]["channels"]) {
    EXPECT_GT(ch["fit_percent"].get<double>(), 90.0) << ch.dump();
    EXPECT_FALSE(ch["goodness"]["misfit"].get<bool>()) << ch.dump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path() + "/p/held_out_predicted.csv"));
  const auto wrong = RunMaglev("validate --model " + kModel + " --trace " + held_out + " --noise i1=0.05,z=0.001");
  EXPECT_EQ(wrong.status, 0) << wrong.output;
  EXPECT_NE(wrong.output.find("fit warning (misfit)"), std::string::npos) << wrong.output;
  // Bad input: an empty held-out trace, a channel the rig lacks.
  const auto empty = RunMaglev("validate --model " + truth + " --trace " + dir.File("empty.csv", "t,v,i1\n"));
  EXPECT_EQ(empty.status, 2) << empty.output;
  EXPECT_NE(empty.output.find("empty.csv"), std::string::npos) << empty.output;
  const auto channel = RunMaglev("validate --model " + truth + " --trace " + held_out + " --noise x=1e-3");
  EXPECT_EQ(channel.status, 2) << channel.output;
  EXPECT_NE(channel.output.find("no channel 'x'"), std::string::npos) << channel.output;
}

TEST(IdentifyCli, ValidateOnCarriesTheFittedSensorsToHeldOutTraces) {
  // Both traces (170 V to fit, 120 V held out) come from a camera whose zero sits 2 mm below
  // the coil's top (z read 2 mm high). Fitted with z.offset free, the offset is recovered
  // within 4 sigma and --validate-on predicts the held-out trace with that sensor: no misfit. So
  // does the fitted model file alone (its [sensors] table) and `validate --sensors
  // z.offset=<fitted>`; the model file without its [sensors] table is a misfit in z.
  TempDir dir;
  auto shifted = [&](const std::string& name, const std::string& volts, const std::string& seed) {
    const std::string raw = dir.File("raw_" + name);
    EXPECT_EQ(RunMaglev("simulate --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") + " --V-rms " +
                        volts + " --duration 0.3 --noise i1=0.05,v=0.2,z=0.001 --seed " + seed +
                        " --z-rate 120 --channels v,i1,z --out " + raw).status, 0);
    CsvTable t = ReadCsv(raw);
    for (size_t r = 0; r < t.rows(); ++r)  // camera frames only; the other z cells stay empty
      t.columns[3][r] = t.present[3][r] ? t.columns[3][r] + 2e-3 : NAN;
    WriteCsv(dir.File(name), t.names, t.columns);
    return dir.File(name);
  };
  const std::string fit = shifted("fit.csv", "170", "3"), held = shifted("held.csv", "120", "4");
  const std::string model = dir.File("fitted.toml"), json = dir.File("v.json");
  const std::string base = "identify --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") + " --trace " + fit +
                           " --free R1,beta,z.offset --noise i1=0.05,z=0.001 --validate-on " + held;
  const auto r = RunMaglev(base + " --out-model " + model + " --validation-json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("validation of the fitted model on held-out traces"), std::string::npos) << r.output;
  const nlohmann::json v = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(v["termination"]["type"], "VALIDATION");
  const double offset = v["parameters"]["z.offset"]["value"].get<double>();
  EXPECT_TRUE(v["parameters"]["z.offset"]["fixed"].get<bool>());
  EXPECT_NEAR(offset, 2e-3, 4.0 * 1e-3 / std::sqrt(36.0)) << v.dump();  // 36 frames of sd 1 mm
  for (const auto& ch : v["statistics"]["channels"]) EXPECT_FALSE(ch["goodness"]["misfit"].get<bool>()) << ch.dump();
  // The fitted model file carries the fitted z.offset in its [sensors] table (issue 28): alone it
  // predicts the held-out trace as --validate-on did; without that table it is a misfit in z.
  const auto alone = RunMaglev("validate --model " + model + " --trace " + held + " --noise i1=0.05,z=0.001");
  EXPECT_EQ(alone.status, 0) << alone.output;
  EXPECT_EQ(alone.output.find("misfit"), std::string::npos) << alone.output;
  const std::string fitted_text = ReadFile(model);
  const std::string bare = dir.File("bare.toml", fitted_text.substr(0, fitted_text.find("\n[sensors]")) + "\n");
  const auto plain = RunMaglev("validate --model " + bare + " --trace " + held + " --noise i1=0.05,z=0.001");
  EXPECT_NE(plain.output.find("misfit"), std::string::npos) << plain.output;
  std::ostringstream known;
  known.precision(17);
  known << offset;
  const auto with = RunMaglev("validate --model " + model + " --trace " + held + " --noise i1=0.05,z=0.001 --sensors z.offset=" + known.str());
  EXPECT_EQ(with.status, 0) << with.output;
  EXPECT_EQ(with.output.find("misfit"), std::string::npos) << with.output;
  // Bad input, each refused before any fit: an empty held-out trace, an unknown sensor,
  // --validation-json without --validate-on.
  const auto empty = RunMaglev(base + " --validate-on " + dir.File("empty.csv", "t,v,i1\n"));
  EXPECT_EQ(empty.status, 2) << empty.output;
  EXPECT_NE(empty.output.find("empty.csv"), std::string::npos) << empty.output;
  const auto sensor = RunMaglev(base + " --sensors q.gain=1");
  EXPECT_EQ(sensor.status, 2) << sensor.output;
  EXPECT_NE(sensor.output.find("--sensors: 'q.gain'"), std::string::npos) << sensor.output;
  const auto lonely = RunMaglev("identify --model " + kModel + " --trace " + fit + " --free R1 --validation-json " + json);
  EXPECT_EQ(lonely.status, 2) << lonely.output;
  EXPECT_NE(lonely.output.find("--validate-on"), std::string::npos) << lonely.output;
}

}  // namespace
}  // namespace maglev

namespace maglev {
namespace {

TEST(PlanCli, FromAnIdentificationTakesItsFreeParametersAndNoiseAndWritesTheJson) {
  // identify (R1 and beta free, i1 and z noise given) then plan --from its results with a
  // candidate that names its channels only: the plan frees R1 and beta and weights i1 and z by
  // the identification's noise (0.05 A and 1 mm, as given there); the results JSON reads back
  // as a plan whose numbers are the terminal's, with relative = sd / |value|.
  TempDir dir;
  const std::string trace = MakeTrace(dir, "t.csv", 0.2), id = dir.File("id.json"), fitted = dir.File("fitted.toml");
  const auto r = RunMaglev("identify --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") + " --trace " +
                           trace + " --free R1,beta --noise i1=0.05,z=0.001 --json " + id + " --out-model " + fitted);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ofstream(dir.File("c.toml")) << "[[candidate]]\nname = \"again\"\nV_rms = [170]\nduration = 0.2\nrate = 5000\n"
                                       "channels = [\"i1\", \"z\"]\nrates = \"z=120\"\n";
  const std::string json = dir.File("plan.json");
  const auto p = RunMaglev("plan --model " + fitted + " --from " + id + " --candidates " + dir.File("c.toml") +
                           " --json " + json);
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_NE(p.output.find("i1 (sd 0.05), z (sd 0.001) at 120 Hz"), std::string::npos) << p.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["command"].get<std::string>().rfind("maglev plan ", 0), 0u);
  EXPECT_EQ(j["from"], id);
  std::vector<std::string> free = j["free"];
  std::sort(free.begin(), free.end());
  EXPECT_EQ(free, (std::vector<std::string>{"R1", "beta"}));
  ASSERT_EQ(j["candidates"].size(), 1u);
  for (const auto& q : j["candidates"][0]["parameters"]) {
    const double sd = q["std_error"], value = q["value"];
    EXPECT_NEAR(q["relative_std_error"].get<double>(), sd / std::fabs(value), 1e-12 * sd / std::fabs(value));
    EXPECT_TRUE(q["determined"].get<bool>());
  }
  EXPECT_NEAR(j["candidates"][0]["correlation"][0][0].get<double>(), 1.0, 1e-12);  // a correlation matrix
  EXPECT_EQ(j["best"]["D"], "again");
  // A report reads it as a plan.
  const auto rep = RunMaglev("report --results " + json + " --out " + dir.File("r.html"));
  EXPECT_EQ(rep.status, 0) << rep.output;
  EXPECT_NE(ReadFile(dir.File("r.html")).find("<section id=\"plan\">"), std::string::npos);
}

}  // namespace
}  // namespace maglev
