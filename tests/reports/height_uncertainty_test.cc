// The propagated standard error of a fitted ring's equilibrium height (reports/height_uncertainty.h)
// against a Monte Carlo of its fit's parameter covariance, and the summary's sentence on two
// models of the heights against their uncertainties (reports/height_disagreement.h).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <regex>

#include "reports/height_disagreement.h"
#include "reports/height_uncertainty.h"
#include "reports/report.h"
#include "reports/rig_models.h"
#include "ring/ring_equilibrium.h"
#include "test_support.h"

namespace maglev::reports {
namespace {

using maglev::testing::ReadFile;
using maglev::testing::RunMaglev;
using maglev::testing::SourcePath;
using maglev::testing::TempDir;

// An identify result (R1, l1, alpha1, beta1 of a bundled fleet trace: eq 12 M(z)) and a
// semi-empirical fit of the bundled heights (gamma, delta: eq 52 M(z)); both take < 1 s.
struct Fits {
  TempDir dir;
  std::string identify = dir.path() + "/identify.json", heights = dir.path() + "/heights.json";
  Fits() {
    const auto i = RunMaglev("identify --model " + SourcePath("datasets/thomson_ring/traces/truth.toml") +
                             " --trace " + SourcePath("datasets/fleet/traces/rig-01/2026-11-02/switch_on.csv") +
                             " --free R1,l1,alpha1,beta1 --starts 1 --noise i1=0.05,z=0.001 --json " + identify);
    const auto h = RunMaglev("fit semi-empirical --heights " + SourcePath("datasets/thomson_ring/heights_synthetic.csv") +
                             " --model " + SourcePath("datasets/thomson_ring/maximov2020.toml") + " --json " + heights);
    EXPECT_EQ(i.status, 0) << i.output;
    EXPECT_EQ(h.status, 0) << h.output;
  }
};

// The sample sd of the periodic height over `draws` parameter vectors from N(p̂, C).
double MonteCarloSigma(const RingModel& fitted, const RingFitCovariance& c, double V_rms, int draws) {
  const Eigen::MatrixXd L = c.covariance.llt().matrixL();
  std::mt19937_64 rng(20261219);
  std::normal_distribution<double> normal;
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < draws; ++k) {
    Eigen::VectorXd w(c.sigma.size());
    for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = normal(rng);
    const Eigen::VectorXd step = L * w;
    RingModel m = fitted;
    for (Eigen::Index i = 0; i < w.size(); ++i) m.parameters[c.slots[i]] += step[i];
    const double z = SolveRingEquilibrium(m, V_rms).z0_periodic.value_or(NAN);
    if (!std::isfinite(z)) continue;
    sum += z, sum2 += z * z, ++n;
  }
  EXPECT_EQ(n, draws) << "every drawn model has an equilibrium";
  const double mean = sum / n;
  return std::sqrt((sum2 - n * mean * mean) / (n - 1));
}

TEST(HeightUncertainty, DeltaMethodMatchesMonteCarloOfTheCovariance) {
  Fits fits;
  for (const std::string& path : {fits.identify, fits.heights}) {
    const ResultFile r = LoadResultFile(path);
    const RingModel base = LoadRingModel(r.InputsWithExtension(".toml").front()->resolved);
    const RingModel fitted = WithFittedRingParameters(base, r);
    const std::optional<RingFitCovariance> c = RingCovariance(r, fitted);
    ASSERT_TRUE(c) << path;
    EXPECT_EQ(c->omitted.size(), 0u);
    EXPECT_EQ(c->names.size(), r.kind == ResultKind::kIdentify ? 4u : 2u) << path;  // every free ring parameter
    for (double V : {120.0, 170.0}) {
      const HeightPrediction p = PredictHeight(fitted, c, V);
      ASSERT_TRUE(p.sigma) << path << " at " << V << " V";
      // Independent expectation: the sd of the height over 400 models drawn from the fit's
      // covariance (no derivatives). Its sampling error is 1/sqrt(2 N) = 3.5 %, so 15 % is
      // 4 of those plus room for the height's curvature over ±σ.
      const double mc = MonteCarloSigma(fitted, *c, V, 400);
      EXPECT_NEAR(*p.sigma / mc, 1.0, 0.15) << path << " at " << V << " V: delta " << *p.sigma << " m, MC " << mc << " m";
      EXPECT_GT(*p.sigma, 0.0);
    }
  }
}

// The first "<section id=summary>" of a report as text.
std::string Summary(const std::string& html) {
  const size_t a = html.find("<section id=\"summary\">"), b = html.find("</section>", a);
  return html.substr(a, b - a);
}

TEST(HeightDisagreement, SummaryStatesTheDisagreementInSigma) {
  Fits fits;
  TempDir dir;
  ReportOptions o;
  o.results = {fits.identify, fits.heights};
  o.out = dir.path() + "/report.html";
  o.progress = false;
  WriteReport(o);
  const std::string summary = Summary(ReadFile(o.out));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(summary, m, std::regex("The two disagree by ([0-9.]+) σ"))) << summary;
  // Independent expectation of the size: the largest |Δz| / sqrt(σ_a² + σ_b²) over the
  // measured voltages, with σ from the Monte Carlo above (not the report's delta method) and
  // z from SolveRingEquilibrium of each fitted model; 15 % as there.
  double worst = 0.0;
  const ResultFile a = LoadResultFile(fits.identify), b = LoadResultFile(fits.heights);
  const RingModel fa = WithFittedRingParameters(LoadRingModel(a.InputsWithExtension(".toml").front()->resolved), a);
  const RingModel fb = WithFittedRingParameters(LoadRingModel(b.InputsWithExtension(".toml").front()->resolved), b);
  const MeasuredHeights heights = ReadMeasuredHeights({b});
  ASSERT_EQ(heights.V_rms.size(), 10u);  // datasets/thomson_ring/heights_synthetic.csv
  for (double v : heights.V_rms) {
    const double za = SolveRingEquilibrium(fa, v).z0_periodic.value(), zb = SolveRingEquilibrium(fb, v).z0_periodic.value();
    const double sa = MonteCarloSigma(fa, *RingCovariance(a, fa), v, 200), sb = MonteCarloSigma(fb, *RingCovariance(b, fb), v, 200);
    worst = std::max(worst, std::fabs(za - zb) / std::hypot(sa, sb));
  }
  EXPECT_GT(worst, kDisagreeSigmas);
  EXPECT_NEAR(std::stod(m[1]) / worst, 1.0, 0.15) << summary;
  EXPECT_NE(summary.find("At least one model is wrong. Trust "), std::string::npos) << summary;
}

TEST(HeightDisagreement, TwoFitsOfTheSameHeightsAreConsistent) {
  // The same semi-empirical fit twice: identical heights, 0 σ apart.
  Fits fits;
  const std::string again = fits.dir.path() + "/heights_again.json";
  ASSERT_EQ(RunMaglev("fit semi-empirical --heights " + SourcePath("datasets/thomson_ring/heights_synthetic.csv") +
                      " --model " + SourcePath("datasets/thomson_ring/maximov2020.toml") + " --json " + again)
                .status,
            0);
  TempDir dir;
  ReportOptions o;
  o.results = {fits.heights, again};
  o.out = dir.path() + "/report.html";
  o.progress = false;
  WriteReport(o);
  const std::string summary = Summary(ReadFile(o.out));
  EXPECT_NE(summary.find("The two are consistent within their uncertainties"), std::string::npos) << summary;
  EXPECT_NE(summary.find("the largest difference is 0 σ"), std::string::npos) << summary;
}

}  // namespace
}  // namespace maglev::reports
