// Calibration of the curve fits' uncertainty: simulate each fit many times from a known truth,
// with the noise model the fit assumes, and check that the reported standard errors match the
// scatter of the estimates and that the reported 95 % intervals cover the truth 95 % of the time.
//
// Bounds (two-sided, 99.9 %, from the distributions for the N simulated experiments):
//   * σ_emp/σ̂, σ_emp² the sample variance of the N estimates, σ̂² the mean of the N reported
//     σ_p². For a linear model with Gaussian noise (and the nonlinear fits to first order in σ):
//     σ given: σ̂ is fixed and (N − 1) σ_emp²/σ² ~ χ²(N − 1), so σ_emp²/σ̂² lies within
//     χ²(N − 1) quantiles / (N − 1);
//     σ estimated: σ_p² ∝ s², each s² ~ σ² χ²(ν)/ν independent of the estimate, so the mean over
//     N experiments is σ² χ²(Nν)/(Nν) and σ_emp²/σ̂² ~ F(N − 1, Nν) (ratio of independent χ²s).
//   * coverage: the count of intervals containing the truth is Binomial(N, 0.95); its 0.05 %
//     and 99.95 % quantiles bound it.
// The experiments are seeded; each fit takes well under a millisecond.
#include <gtest/gtest.h>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "identify/curve_fits.h"

namespace maglev::identify {
namespace {

constexpr double kTail = 0.0005;  // each side of the 99.9 % bounds

struct Truth {
  std::string name;  // a parameter or derived quantity
  double value;
};

// One quantity's record over the experiments.
struct Record {
  std::vector<double> estimates, variances;
  int covered = 0, covered_normal = 0;
};

const ConfidenceInterval& Interval(const FitReport& r, const std::string& name) {
  for (const ConfidenceInterval& c : r.intervals->intervals)
    if (c.name == name) return c;
  throw std::out_of_range("no interval for " + name);
}

double Value(const FitReport& r, const std::string& name, double* se) {
  for (const FitParameter& p : r.parameters)
    if (p.name == name) return *se = p.std_error.value_or(NAN), p.value;
  const DerivedQuantity& d = r.Derived(name);
  *se = d.std_error.value_or(NAN);
  return d.value;
}

// One quantity's calibration over the experiments, with its 99.9 % bounds.
struct Calibration {
  std::string name;
  double ratio = 0.0, ratio_lo = 0.0, ratio_hi = 0.0;  // σ_emp/σ̂
  int covered = 0, covered_normal = 0;                 // of the reported / the ±1.96 σ̂ interval
  double count_lo = 0.0, count_hi = 0.0;
};

// Runs `n` experiments (experiment k from seed 1000 + k).
std::vector<Calibration> Calibrate(const std::string& what, int n, const std::vector<Truth>& truths,
                                   const std::function<FitReport(std::mt19937_64&)>& experiment,
                                   bool sigma_given) {
  std::vector<Record> rec(truths.size());
  double dof = 0.0;
  for (int k = 0; k < n; ++k) {
    std::mt19937_64 rng(1000 + static_cast<uint64_t>(k));
    const FitReport r = experiment(rng);
    if (!r.intervals) throw std::logic_error(what + ": no intervals");
    dof = r.intervals->dof;
    EXPECT_EQ(r.intervals->distribution, sigma_given ? "normal" : "student_t") << what;
    for (size_t q = 0; q < truths.size(); ++q) {
      double se = NAN;
      const double v = Value(r, truths[q].name, &se);
      EXPECT_TRUE(std::isfinite(se)) << what << ": " << truths[q].name << " has no standard error";
      const ConfidenceInterval& c = Interval(r, truths[q].name);
      rec[q].estimates.push_back(v);
      rec[q].variances.push_back(se * se);
      rec[q].covered += c.lower <= truths[q].value && truths[q].value <= c.upper;
      rec[q].covered_normal += std::fabs(v - truths[q].value) <= 1.959963984540054 * se;
    }
  }
  const double N = n;
  // σ_emp²/σ̂² bounds (see the top of the file).
  double lo2 = 0.0, hi2 = 0.0;
  if (sigma_given) {
    const boost::math::chi_squared chi(N - 1.0);
    lo2 = boost::math::quantile(chi, kTail) / (N - 1.0);
    hi2 = boost::math::quantile(boost::math::complement(chi, kTail)) / (N - 1.0);
  } else {
    const boost::math::fisher_f f(N - 1.0, N * dof);
    lo2 = boost::math::quantile(f, kTail);
    hi2 = boost::math::quantile(boost::math::complement(f, kTail));
  }
  const boost::math::binomial bin(N, 0.95);
  std::vector<Calibration> out;
  for (size_t q = 0; q < truths.size(); ++q) {
    double mean = 0.0, var = 0.0, mean_se2 = 0.0;
    for (double e : rec[q].estimates) mean += e / N;
    for (double e : rec[q].estimates) var += (e - mean) * (e - mean) / (N - 1.0);
    for (double s2 : rec[q].variances) mean_se2 += s2 / N;
    out.push_back({truths[q].name, std::sqrt(var / mean_se2), std::sqrt(lo2), std::sqrt(hi2), rec[q].covered,
                   rec[q].covered_normal, boost::math::quantile(bin, kTail),
                   boost::math::quantile(boost::math::complement(bin, kTail))});
  }
  return out;
}

// Calibrate, and expect every quantity within its bounds (and, for small ν, the normal-quantile
// interval outside them).
void ExpectCalibrated(const std::string& what, int n, const std::vector<Truth>& truths,
                      const std::function<FitReport(std::mt19937_64&)>& experiment,
                      bool sigma_given, bool expect_normal_fails = false) {
  for (const Calibration& c : Calibrate(what, n, truths, experiment, sigma_given)) {
    EXPECT_GE(c.ratio, c.ratio_lo) << what << ": " << c.name << " sigma_emp/sigma_hat";
    EXPECT_LE(c.ratio, c.ratio_hi) << what << ": " << c.name << " sigma_emp/sigma_hat";
    EXPECT_GE(c.covered, c.count_lo) << what << ": " << c.name << " coverage " << c.covered << "/" << n;
    EXPECT_LE(c.covered, c.count_hi) << what << ": " << c.name << " coverage " << c.covered << "/" << n;
    if (expect_normal_fails) {
      EXPECT_LT(c.covered_normal, c.count_lo) << what << ": " << c.name << " normal coverage "
                                              << c.covered_normal << "/" << n;
    }
  }
}

// y with noise of the given model: relative y (1 + σ ε), absolute y + σ ε, ε ~ N(0, 1).
double Noisy(double y, NoiseModel m, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> e(0.0, 1.0);
  return m == NoiseModel::kRelative ? y * (1.0 + sigma * e(rng)) : y + sigma * e(rng);
}

CurveFitOptions Options(NoiseModel m, bool sigma_given, double sigma) {
  CurveFitOptions o;
  o.noise_model = m;
  if (sigma_given) o.sigma = sigma;
  return o;
}

// ---- exponential, eq 12: Table 1's α, β on 61 points over z in [0, 0.3] m ----------------

const std::vector<Truth> kExponential = {
    {"alpha1", 464e-6}, {"alpha2", 88e-6}, {"beta1", 4.77562}, {"beta2", 22.74612}};

FitReport ExponentialExperiment(std::mt19937_64& rng, NoiseModel m, double sigma, bool given) {
  CurveData c;
  c.source = "synthetic";
  for (int k = 0; k <= 60; ++k) {
    const double z = 0.005 * k;
    c.x.push_back(z);
    c.y.push_back(Noisy(464e-6 * std::exp(-4.77562 * z) + 88e-6 * std::exp(-22.74612 * z), m, sigma, rng));
  }
  return FitExponentialMz(c, Options(m, given, sigma));
}

TEST(CurveFitCalibration, ExponentialRelativeNoise) {
  // 0.5 % relative noise (the existing fit's default model); ν = 57.
  for (bool given : {false, true})
    ExpectCalibrated(std::string("exponential relative, sigma ") + (given ? "given" : "estimated"), 1500,
                     kExponential, [&](std::mt19937_64& g) { return ExponentialExperiment(g, NoiseModel::kRelative, 0.005, given); },
                     given);
}

TEST(CurveFitCalibration, ExponentialAbsoluteNoise) {
  // 1 µH absolute noise, 0.2 % of M(0) to 0.9 % of M(0.3 m).
  for (bool given : {false, true})
    ExpectCalibrated(std::string("exponential absolute, sigma ") + (given ? "given" : "estimated"), 1500,
                     kExponential, [&](std::mt19937_64& g) { return ExponentialExperiment(g, NoiseModel::kAbsolute, 1e-6, given); },
                     given);
}

TEST(CurveFitCalibration, AWrongNoiseModelIsCaught) {
  // The same check has power: relative residuals on the absolutely noisy curve above take the
  // tail (large z, small M) for more precise than it is, and beta1, which the tail determines,
  // comes out with
  // sigma_emp/sigma_hat ≈ 1.2 and ≈ 90 % coverage (bench/README.md, "Calibration"): both outside
  // their bounds for N = 1500.
  const auto cal = Calibrate("exponential, relative residuals on absolute noise", 1500, kExponential,
                             [](std::mt19937_64& g) {
                               CurveData c;
                               c.source = "synthetic";
                               for (int k = 0; k <= 60; ++k) {
                                 const double z = 0.005 * k;
                                 c.x.push_back(z);
                                 c.y.push_back(Noisy(464e-6 * std::exp(-4.77562 * z) + 88e-6 * std::exp(-22.74612 * z),
                                                     NoiseModel::kAbsolute, 1e-6, g));
                               }
                               return FitExponentialMz(c, Options(NoiseModel::kRelative, false, 0.0));
                             },
                             false);
  const Calibration& beta1 = cal[2];
  ASSERT_EQ(beta1.name, "beta1");
  EXPECT_GT(beta1.ratio, beta1.ratio_hi);
  EXPECT_LT(beta1.covered, beta1.count_lo);
}

// ---- semi-empirical, eq 50: the §5.2 setting, 10 heights (ν = 8) ---------------------------

const std::vector<Truth> kLine = {{"gamma", 1377.91}, {"delta", 41.04}};

FitReport LineExperiment(std::mt19937_64& rng, NoiseModel m, double sigma, bool given) {
  CurveData c;
  c.source = "heights";
  for (int k = 0; k < 10; ++k) {
    const double z = (120.0 + 60.0 * k / 9.0 - 41.04) / 1377.91;
    c.x.push_back(z);
    c.y.push_back(Noisy(1377.91 * z + 41.04, m, sigma, rng));
  }
  return FitSemiEmpirical(c, Options(m, given, sigma));
}

TEST(CurveFitCalibration, SemiEmpiricalSmallNuNeedsStudentT) {
  // 4.3 V absolute noise on 10 heights: ν = 8, t_{8,0.975} = 2.306. The normal interval with
  // the estimated σ covers P(|t_8| < 1.96) = 91.4 %, below the binomial bound for N = 4000
  // (93.8 %): the test asserts that it fails and that the Student-t one passes.
  ExpectCalibrated("semi-empirical absolute, sigma estimated", 4000, kLine,
                   [](std::mt19937_64& g) { return LineExperiment(g, NoiseModel::kAbsolute, 4.3, false); },
                   false, /*expect_normal_fails=*/true);
  ExpectCalibrated("semi-empirical absolute, sigma given", 4000, kLine,
                   [](std::mt19937_64& g) { return LineExperiment(g, NoiseModel::kAbsolute, 4.3, true); }, true);
}

TEST(CurveFitCalibration, SemiEmpiricalRelativeNoise) {
  // 3 % relative noise, weighted least squares on V.
  for (bool given : {false, true})
    ExpectCalibrated(std::string("semi-empirical relative, sigma ") + (given ? "given" : "estimated"), 4000,
                     kLine, [&](std::mt19937_64& g) { return LineExperiment(g, NoiseModel::kRelative, 0.03, given); },
                     given);
}

// ---- inductance-gap, seed 003 eq 5: Table I, 25 gaps over 0.4–3.2 mm ---------------------

const double kLinf = 5.975e-3, kK1 = 3.04175e-5, kK2 = 0.9e-3, kXe = 1.4e-3;
// L_e = L(x_e), K_x = −k1/u², K_2x = 2 k1/u³ with u = x_e + k2 (seed 003, from eq 5).
const double kU = kXe + kK2;
const std::vector<Truth> kGap = {{"L_inf", kLinf}, {"k1", kK1}, {"k2", kK2}, {"L_e", kLinf + kK1 / kU},
                                 {"K_x", -kK1 / (kU * kU)}, {"K_2x", 2.0 * kK1 / (kU * kU * kU)}};

FitReport GapExperiment(std::mt19937_64& rng, NoiseModel m, double sigma, bool given) {
  CurveData c;
  c.source = "gap";
  for (int k = 0; k < 25; ++k) {
    const double x = 0.4e-3 + 2.8e-3 * k / 24.0;
    c.x.push_back(x);
    c.y.push_back(Noisy(kLinf + kK1 / (x + kK2), m, sigma, rng));
  }
  return FitInductanceGap(c, kXe, Options(m, given, sigma));
}

TEST(CurveFitCalibration, InductanceGapRelativeNoise) {
  // 0.1 % relative noise (as the existing recovery test), ν = 22.
  for (bool given : {false, true})
    ExpectCalibrated(std::string("inductance-gap relative, sigma ") + (given ? "given" : "estimated"), 1500,
                     kGap, [&](std::mt19937_64& g) { return GapExperiment(g, NoiseModel::kRelative, 1e-3, given); },
                     given);
}

TEST(CurveFitCalibration, InductanceGapAbsoluteNoise) {
  // 20 µH absolute noise (0.07 % of L at 0.4 mm, 0.15 % at 3.2 mm).
  for (bool given : {false, true})
    ExpectCalibrated(std::string("inductance-gap absolute, sigma ") + (given ? "given" : "estimated"), 1500,
                     kGap, [&](std::mt19937_64& g) { return GapExperiment(g, NoiseModel::kAbsolute, 2e-5, given); },
                     given);
}

}  // namespace
}  // namespace maglev::identify
