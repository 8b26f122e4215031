// Robust design against an identification's uncertainty (design/identified_sets.h): the draws
// follow the reported distribution, bad results files are named, and `maglev design
// --robust-from` designs against exactly the sets it reports.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "design/gain_design.h"
#include "design/identified_sets.h"
#include "test_support.h"
#include "tests/tuned_lc/test_util.h"
#include "tuned_lc/dynamics.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::TempDir;

// A results file as `maglev identify` writes it (results/results_json.h): R and m free.
std::string Results(double R, double sigma_R, double m, double sigma_m, double rho) {
  nlohmann::json j;
  j["command"] = "maglev identify --model lc.toml --trace a.csv --free R,m";
  j["parameters"]["R"] = {{"value", R}, {"std_error", sigma_R}, {"fixed", false}};
  j["parameters"]["m"] = {{"value", m}, {"std_error", sigma_m}, {"fixed", false}};
  j["parameters"]["C"] = {{"value", 9.54e-6}, {"std_error", nullptr}, {"fixed", true}};
  j["correlation"] = {{"parameters", {"R", "m"}}, {"matrix", {{1.0, rho}, {rho, 1.0}}}};
  return j.dump();
}

TEST(IdentifiedSets, DrawsFollowTheReportedDistribution) {
  // 4000 draws: in θ = log p the sample mean, sd and correlation must match the reported
  // log p̂, σ/p̂ and ρ within ~4 standard errors of each estimator (mean: sd/√N; sd: sd/√(2N);
  // correlation: (1 − ρ²)/√N); parameters that were not free stay at the nominal values.
  TempDir dir;
  TunedLcParameters nominal = testing::JinHiguchi().nominal;
  nominal.R = 17.1;
  nominal.m = 1.12;
  const double sR = 0.2, sm = 0.01, rho = 0.8;
  const std::string path = dir.File("r.json", Results(17.1, sR, 1.12, sm, rho));
  const design::IdentifiedUncertainty u = design::ReadIdentifiedUncertainty(path, nominal);
  ASSERT_EQ(u.names, (std::vector<std::string>{"R", "m"}));  // C is fixed: not drawn
  const int N = 4000;
  const auto sets = design::DrawParameterSets(nominal, u, N, 5);
  ASSERT_EQ(sets.size(), static_cast<size_t>(N));
  double mR = 0, mm = 0, vR = 0, vm = 0, cRm = 0;
  for (const TunedLcParameters& p : sets) {
    mR += std::log(p.R) / N;
    mm += std::log(p.m) / N;
    EXPECT_EQ(p.C, nominal.C);
    EXPECT_EQ(p.inductance.k1, nominal.inductance.k1);
  }
  for (const TunedLcParameters& p : sets) {
    const double a = std::log(p.R) - mR, b = std::log(p.m) - mm;
    vR += a * a / (N - 1);
    vm += b * b / (N - 1);
    cRm += a * b / (N - 1);
  }
  const double tR = sR / 17.1, tm = sm / 1.12;  // σ_θ
  EXPECT_NEAR(mR, std::log(17.1), 4.0 * tR / std::sqrt(N));
  EXPECT_NEAR(mm, std::log(1.12), 4.0 * tm / std::sqrt(N));
  EXPECT_NEAR(std::sqrt(vR), tR, 4.0 * tR / std::sqrt(2.0 * N));
  EXPECT_NEAR(std::sqrt(vm), tm, 4.0 * tm / std::sqrt(2.0 * N));
  EXPECT_NEAR(cRm / std::sqrt(vR * vm), rho, 4.0 * (1 - rho * rho) / std::sqrt(N));
  // Seeded: the same seed gives the same draws.
  EXPECT_EQ(design::DrawParameterSets(nominal, u, 3, 5)[2].R, sets[2].R);
}

// InputError whose message contains `needle`.
void ExpectInputError(const std::string& path, const TunedLcParameters& nominal,
                      const std::string& needle) {
  try {
    design::ReadIdentifiedUncertainty(path, nominal);
    ADD_FAILURE() << "no InputError for " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(IdentifiedSets, BadResultsAreNamed) {
  // Messages: ReadIdentifiedUncertainty in design/identified_sets.cc.
  TempDir dir;
  TunedLcParameters nominal = testing::JinHiguchi().nominal;
  nominal.R = 17.1;
  nominal.m = 1.12;
  // The model still holds Table I's R: the design would not be around the fitted model.
  ExpectInputError(dir.File("a.json", Results(17.3, 0.2, 1.12, 0.01, 0.5)), nominal,
                   "the fitted R = 17.3 differs from the model's 17.1");
  nlohmann::json j = nlohmann::json::parse(Results(17.1, 0.2, 1.12, 0.01, 0.5));
  j["parameters"]["m"]["std_error"] = nullptr;
  ExpectInputError(dir.File("b.json", j.dump()), nominal, "free parameter 'm' has no standard error");
  j = nlohmann::json::parse(Results(17.1, 0.2, 1.12, 0.01, 0.5));
  j["parameters"]["alpha1"] = {{"value", 4.6e-4}, {"fixed", false}};
  ExpectInputError(dir.File("c.json", j.dump()), nominal, "'alpha1' is not a tuned_lc parameter");
  ExpectInputError(dir.File("d.json", "[1, 2]"), nominal, "not the results of `maglev identify`");
  // A value of the wrong type is named by its key (results/results_json.h).
  j = nlohmann::json::parse(Results(17.1, 0.2, 1.12, 0.01, 0.5));
  j["parameters"]["R"]["value"] = "17.1";
  ExpectInputError(dir.File("e.json", j.dump()), nominal, "parameters.R.value: expected a number, got string");
  // The correlation matrix must be one (the issue: every entry 5.0 gave a "stabilising" design):
  // unit diagonal, symmetric, entries in [-1, 1], positive semidefinite (three parameters whose
  // pairwise correlations 0.9, 0.9, -0.9 no distribution has: the eigenvalues of that matrix are
  // -0.8, 1.9, 1.9).
  j = nlohmann::json::parse(Results(17.1, 0.2, 1.12, 0.01, 0.5));
  j["correlation"]["matrix"] = {{5.0, 5.0}, {5.0, 5.0}};
  ExpectInputError(dir.File("f.json", j.dump()), nominal, "diagonal entry of 'R' is 5, not 1");
  j["correlation"]["matrix"] = {{1.0, 0.5}, {0.4, 1.0}};
  ExpectInputError(dir.File("g.json", j.dump()), nominal, "not symmetric: (R, m) = 0.5 but (m, R) = 0.4");
  j["correlation"]["matrix"] = {{1.0, 5.0}, {5.0, 1.0}};
  ExpectInputError(dir.File("h.json", j.dump()), nominal, "the correlation of 'R' and 'm' is 5, outside [-1, 1]");
  j["parameters"]["C"] = {{"value", nominal.C}, {"std_error", 1e-8}, {"fixed", false}};
  j["correlation"] = {{"parameters", {"R", "m", "C"}}, {"matrix", {{1.0, 0.9, -0.9}, {0.9, 1.0, 0.9}, {-0.9, 0.9, 1.0}}}};
  ExpectInputError(dir.File("i.json", j.dump()), nominal, "not positive semidefinite (smallest eigenvalue -0.8");
}

TEST(IdentifiedSets, DesignCommandIsRobustAgainstTheSetsItReports) {
  // identify (R, C, m from a short noise-free trace with the stated noise levels) -> --out-model -> design --robust-from:
  // the reported worst abscissa is the objective recomputed over the nominal and the drawn
  // sets listed in the JSON (an independent evaluation of design::DesignObjective).
  TempDir dir;
  const std::string lc = testing::JinHiguchiPath();
  const std::string trace = dir.File("lc.csv"), results = dir.File("r.json"),
                    fitted = dir.File("fitted.toml"), out = dir.File("d.json");
  ASSERT_EQ(RunMaglev("simulate --model " + lc + " --duration 0.05 --out " + trace).status, 0);
  const auto id = RunMaglev("identify --model " + lc + " --trace " + trace +
                            " --free R,m --noise i=0.01,x=2e-8 --json " + results +
                            " --out-model " + fitted);
  ASSERT_EQ(id.status, 0) << id.output;
  const auto d = RunMaglev("design --model " + fitted + " --sign 1 --robust-from " + results +
                           " --robust-samples 6 --json " + out);
  ASSERT_EQ(d.status, 0) << d.output;
  EXPECT_NE(d.output.find("worst of 7 sets"), std::string::npos) << d.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out));
  ASSERT_EQ(j["robust_from"]["sets"].size(), 6u);
  const TunedLcModel model = LoadTunedLcModel(fitted);
  std::vector<TunedLcParameters> sets = {model.nominal};
  for (const auto& drawn : j["robust_from"]["sets"]) {
    TunedLcParameters p = model.nominal;
    p.R = drawn["R"].get<double>();
    p.m = drawn["m"].get<double>();
    EXPECT_NE(p.R, model.nominal.R);
    sets.push_back(p);
  }
  TunedLcGains g;
  g.Kp = j["Kp"].get<double>();
  g.T = j["T"].get<double>();
  g.n = j["n"].get<int>();
  g.sign = j["sign"].get<int>();
  const double worst = design::DesignObjective(sets, g, 0.0);
  EXPECT_NEAR(j["spectral_abscissa"].get<double>(), worst, 1e-9 * std::fabs(worst));
  EXPECT_LT(worst, 0.0);
  // The results file is an input of the design, with its hash.
  bool listed = false;
  for (const auto& in : j["inputs"]) listed |= in["path"] == results;
  EXPECT_TRUE(listed) << j["inputs"].dump();
  // The report says where the sets came from (reports/section_parameters.cc).
  const std::string html = dir.File("r.html");
  ASSERT_EQ(RunMaglev("report --no-progress --results " + out + " --out " + html).status, 0);
  EXPECT_NE(ReadFile(html).find("7 parameter set(s), 6 of them drawn from the uncertainty reported in"),
            std::string::npos);
}

}  // namespace
}  // namespace maglev
