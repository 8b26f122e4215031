// The identification's integration check (IntegrationShift in identify/trace_identification.cc):
// after a fit at rtol, the Gauss–Newton estimate of how far the optimum of the cost integrated
// at rtol / 100 lies, in standard errors. The independent expectation is a second fit at
// rtol / 100 itself: the distance between the two optima in the first fit's covariance
// (Mahalanobis, on the fit coordinates). On the RL spring–mass test rig (rl_spring_rig.cc,
// CVODES), 2 s of a step with a 7 Hz sine at 2 kHz.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "io/trace_reader.h"
#include "rl_spring_support.h"
#include "test_support.h"

namespace maglev::identify {
namespace {

using testing::TempDir;

const double kSigmaI = 2e-3, kSigmaY = 2e-6;  // A, m

struct Data {
  TempDir dir;
  std::string model = dir.File("truth.toml", testing::RlSpringValues{}.Toml());
  std::string csv = testing::WriteRlSpringTrace(
      testing::RlSpringTruth(model, testing::RlSpringInput(
                                        [](double t) { return 2.0 + 1.2 * std::sin(2.0 * M_PI * 7.0 * t); }, 2.0,
                                        2000.0)),
      kSigmaI, kSigmaY, 11, dir.File("trace.csv"));
};

Data& Shared() {
  static Data d;
  return d;
}

const std::vector<std::string> kFree = {"R", "L0", "x0", "k", "c"};  // all on log coordinates

FitReport Fit(double rtol) {
  std::unique_ptr<Rig> rig = LoadRig(Shared().model);
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
  o.free = kFree;
  o.noise = {{"i", kSigmaI}, {"y", kSigmaY}};
  o.rtol = rtol;
  return IdentifyTraces(*rig, {ReadTrace(Shared().csv, rig->Description())}, o).report;
}

// √(Δθᵀ C⁻¹ Δθ) between the optima of `a` and `b`, C = a's covariance of θ = log p.
double Mahalanobis(const FitReport& a, const FitReport& b) {
  const auto P = static_cast<Eigen::Index>(kFree.size());
  Eigen::VectorXd delta(P), sigma(P);
  for (Eigen::Index j = 0; j < P; ++j) {
    const FitParameter& pa = a.Parameter(kFree[static_cast<size_t>(j)]);
    delta[j] = std::log(b.Parameter(pa.name).value / pa.value);
    sigma[j] = *pa.std_error / pa.value;
  }
  const Eigen::MatrixXd C = sigma.asDiagonal() * a.correlation * sigma.asDiagonal();
  return std::sqrt(delta.dot(C.ldlt().solve(delta)));
}

bool Warned(const FitReport& r) {
  for (const IdentifiabilityWarning& w : r.identifiability)
    if (w.kind == "integration_error") return true;
  return false;
}

TEST(IntegrationCheck, PredictsTheShiftOfARefitAtTheTighterTolerance) {
  // At rtol 1e-5 CVODES' error moves the optimum by about a third of a standard error (0.35
  // measured); the check must say so, to 30 % of the shift the refit at 1e-7 shows (a
  // Gauss–Newton step from θ̂; the refit's own integration error at 1e-7 is 100× smaller; it
  // agrees to 1 % here, and overshoots by 40 % at 1e-4, where the shift is 1.6), and warn.
  const FitReport loose = Fit(1e-5), tight = Fit(1e-7);
  ASSERT_TRUE(loose.converged && tight.converged) << loose.Summary() << tight.Summary();
  ASSERT_TRUE(loose.integration_shift) << loose.Summary();
  const double actual = Mahalanobis(loose, tight);
  EXPECT_GT(actual, 0.2) << "the case must be one where the tolerance matters (warning above 0.1)";
  EXPECT_NEAR(*loose.integration_shift, actual, 0.3 * actual);
  EXPECT_TRUE(Warned(loose)) << loose.Summary();
}

TEST(IntegrationCheck, IsQuietWhereTheToleranceDoesNotMatter) {
  // At the rig's default rtol (1e-8) the refit at 1e-10 moves the optimum by well under 0.1
  // standard errors, and so must the check's estimate (no warning).
  const FitReport fit = Fit(1e-8), tight = Fit(1e-10);
  ASSERT_TRUE(fit.converged && tight.converged);
  ASSERT_TRUE(fit.integration_shift);
  EXPECT_LT(Mahalanobis(fit, tight), 0.1);
  EXPECT_LT(*fit.integration_shift, 0.1);
  EXPECT_FALSE(Warned(fit)) << fit.Summary();
}

}  // namespace
}  // namespace maglev::identify
