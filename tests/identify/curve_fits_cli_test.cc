// `maglev fit` noise options end to end: --noise-model, --sigma, the intervals block of the
// results JSON, the CSV dialect options, and exit status 2 naming the option for bad values.
#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kHeights = SourcePath("datasets/thomson_ring/heights_synthetic.csv");
const std::string kModel = SourcePath("datasets/thomson_ring/maximov2020.toml");
const std::string kGap = SourcePath("datasets/tuned_lc/inductance_gap.csv");

nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(ReadFile(path)); }

TEST(FitNoiseCli, DefaultReportsStudentTIntervalsAndKeepsTheResults) {
  TempDir dir;
  const auto r = RunMaglev("fit semi-empirical --heights " + kHeights + " --model " + kModel + " --json " +
                           dir.File("a.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = Json(dir.File("a.json"));
  const nlohmann::json& iv = j["intervals"];
  EXPECT_EQ(iv["noise_model"], "absolute");
  EXPECT_TRUE(iv["sigma"].is_null());
  EXPECT_EQ(iv["distribution"], "student_t");
  const double nu = iv["dof"].get<double>();
  EXPECT_EQ(nu, j["statistics"]["channels"][0]["samples"].get<double>() - 2.0);  // ν = N − P
  // q = t_{ν,0.975} by Boost's Student t, independently of the fit.
  const double q = boost::math::quantile(boost::math::complement(boost::math::students_t(nu), 0.025));
  EXPECT_NEAR(iv["quantile"].get<double>(), q, 1e-12 * q);
  const double g = j["parameters"]["gamma"]["value"], se = j["parameters"]["gamma"]["std_error"];
  EXPECT_NEAR(iv["bounds"]["gamma"][0].get<double>(), g - q * se, 1e-9 * g);
  EXPECT_NEAR(iv["bounds"]["gamma"][1].get<double>(), g + q * se, 1e-9 * g);
  EXPECT_NE(r.output.find("student_t quantile"), std::string::npos) << r.output;
  EXPECT_EQ(j["command"].get<std::string>().find("--noise-model"), std::string::npos);
}

TEST(FitNoiseCli, GivenSigmaScalesStandardErrorsAndTestsChi2) {
  TempDir dir;
  const auto est = RunMaglev("fit inductance-gap --data " + kGap + " --x-e 1.4e-3 --json " + dir.File("e.json"));
  ASSERT_EQ(est.status, 0) << est.output;
  const auto giv = RunMaglev("fit inductance-gap --data " + kGap + " --x-e 1.4e-3 --noise-model absolute --sigma 1e-5"
                             " --json " + dir.File("g.json"));
  ASSERT_EQ(giv.status, 0) << giv.output;
  const nlohmann::json e = Json(dir.File("e.json")), g = Json(dir.File("g.json"));
  // Same weighting up to a constant, so the same optimum; the standard errors scale by σ/s with
  // s = rms(L) sqrt(residual variance) the estimated σ (the default residuals are (L_fit − L)/rms(L)).
  const nlohmann::json& ch = e["statistics"]["channels"][0];
  const double n = ch["samples"].get<double>();
  // rms(L) from the channel's own statistics: relative_l2 = ‖res‖/‖L‖ and rms_residual = ‖res‖/√N.
  const double rms_l = ch["rms_residual"].get<double>() / ch["relative_l2"].get<double>();
  const double s = rms_l * std::sqrt(e["statistics"]["residual_variance"].get<double>());
  EXPECT_NEAR(s * s * (n - 3.0), n * std::pow(ch["rms_residual"].get<double>(), 2), 1e-9 * s * s * n);
  for (const char* p : {"L_inf", "k1", "k2"}) {
    EXPECT_NEAR(g["parameters"][p]["value"].get<double>(), e["parameters"][p]["value"].get<double>(),
                1e-6 * std::fabs(e["parameters"][p]["value"].get<double>())) << p;
    const double ratio = g["parameters"][p]["std_error"].get<double>() / e["parameters"][p]["std_error"].get<double>();
    EXPECT_NEAR(ratio, 1e-5 / s, 1e-6 * ratio) << p;
  }
  const nlohmann::json& iv = g["intervals"];
  EXPECT_EQ(iv["distribution"], "normal");
  EXPECT_NEAR(iv["quantile"].get<double>(), 1.959963984540054, 1e-12);
  EXPECT_EQ(iv["sigma"].get<double>(), 1e-5);
  // χ² = Σ ((L_fit − L)/σ)² = ν s²/σ².
  const double nu = iv["dof"].get<double>();
  EXPECT_NEAR(iv["chi2"].get<double>(), nu * s * s / 1e-10, 1e-6 * iv["chi2"].get<double>());
  EXPECT_TRUE(iv["chi2_p_value"].is_number());
  EXPECT_TRUE(g["statistics"]["channels"][0]["goodness"]["chi2_p_value"].is_number());
  EXPECT_NE(g["command"].get<std::string>().find("--noise-model absolute --sigma 1e-05"),
            std::string::npos) << g["command"];
  EXPECT_NE(giv.output.find("chi2/nu"), std::string::npos) << giv.output;
}

TEST(FitNoiseCli, BadNoiseOptionsExit2NamingTheOption) {
  for (const char* bad_c : {"--sigma 0", "--sigma -1", "--sigma nan", "--sigma x", "--noise-model poisson"}) {
    const std::string bad = bad_c;
    const auto r = RunMaglev("fit inductance-gap --data " + kGap + " " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    const std::string option = bad.substr(0, bad.find(' '));
    EXPECT_NE(r.output.find(option), std::string::npos) << bad << ": " << r.output;
  }
}

TEST(FitNoiseCli, CurvesAcceptTheTraceCsvDialect) {
  // The same heights written with ';', a decimal comma and z in mm fit to the same line.
  TempDir dir;
  std::ifstream in(kHeights);
  std::ofstream out(dir.File("h.csv"));
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      out << "V_rms [V];z [mm]\n";
      header = false;
      continue;
    }
    const size_t c = line.find(',');
    const double a = std::stod(line.substr(0, c)), b = std::stod(line.substr(c + 1));
    std::ostringstream row;
    row.precision(17);
    row << a << ";" << b * 1e3;
    std::string s = row.str();
    for (char& ch : s) if (ch == '.') ch = ',';
    out << s << "\n";
  }
  out.close();
  const auto ref = RunMaglev("fit semi-empirical --heights " + kHeights + " --model " + kModel + " --json " + dir.File("r.json"));
  ASSERT_EQ(ref.status, 0) << ref.output;
  const auto alt = RunMaglev("fit semi-empirical --heights " + dir.File("h.csv") + " --model " + kModel +
                             " --delimiter semicolon --decimal-comma --json " + dir.File("a.json"));
  ASSERT_EQ(alt.status, 0) << alt.output;
  const nlohmann::json r = Json(dir.File("r.json")), a = Json(dir.File("a.json"));
  for (const char* p : {"gamma", "delta"})
    EXPECT_NEAR(a["parameters"][p]["value"].get<double>(), r["parameters"][p]["value"].get<double>(),
                1e-9 * std::fabs(r["parameters"][p]["value"].get<double>())) << p;
  EXPECT_NE(a["command"].get<std::string>().find("--delimiter semicolon --decimal-comma"), std::string::npos);
  const auto wrong = RunMaglev("fit semi-empirical --heights " + dir.File("h.csv") + " --model " + kModel);
  EXPECT_EQ(wrong.status, 2) << wrong.output;
}

}  // namespace
}  // namespace maglev
