// Curve fits: recover known parameters from noisy synthetic curves, each within 4 reported
// standard errors; agree with an independent closed form; reject bad data with messages.
#include "identify/curve_fits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"

namespace maglev::identify {
namespace {

// |value − truth| <= 4 σ, with σ the fit's own standard error (which must exist).
void ExpectWithin4Sigma(const FitParameter& p, double truth) {
  ASSERT_TRUE(p.std_error.has_value()) << p.name << " has no standard error";
  EXPECT_LE(std::fabs(p.value - truth), 4.0 * *p.std_error)
      << p.name << " = " << p.value << " +- " << *p.std_error << ", truth " << truth;
  EXPECT_GT(*p.std_error, 0.0) << p.name;
}

double Eq12(double z) { return 464e-6 * std::exp(-4.77562 * z) + 88e-6 * std::exp(-22.74612 * z); }

TEST(FitExponential, RecoversTable1FromANoisyCurve) {
  // Table 1's α, β on z in [0, 0.3] m with 0.5 % relative noise: the truth must lie within
  // 4σ and the residuals must match the noise (max relative deviation a few times 0.5 %).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.005);
  CurveData c;
  c.source = "synthetic";
  for (int k = 0; k <= 60; ++k) {
    c.x.push_back(0.005 * k);
    c.y.push_back(Eq12(c.x.back()) * (1.0 + noise(rng)));
  }
  const FitReport r = FitExponentialMz(c);
  EXPECT_TRUE(r.converged);
  ExpectWithin4Sigma(r.Parameter("alpha1"), 464e-6);
  ExpectWithin4Sigma(r.Parameter("alpha2"), 88e-6);
  ExpectWithin4Sigma(r.Parameter("beta1"), 4.77562);
  ExpectWithin4Sigma(r.Parameter("beta2"), 22.74612);
  EXPECT_NEAR(std::sqrt(r.residual_variance), 0.005, 0.0015);
  const double max_dev = r.Derived("max_relative_deviation").value;
  EXPECT_GT(max_dev, 0.005);
  EXPECT_LT(max_dev, 0.025);
}

TEST(FitExponential, ExactCurveGivesExactParametersFromTheAutomaticStart) {
  // No noise: the peeled start must lead to the generating values (1e-6 relative).
  CurveData c;
  c.source = "exact";
  for (int k = 0; k <= 40; ++k) {
    c.x.push_back(0.0075 * k);
    c.y.push_back(Eq12(c.x.back()));
  }
  const FitReport r = FitExponentialMz(c);
  EXPECT_NEAR(r.Parameter("alpha1").value / 464e-6, 1.0, 1e-6);
  EXPECT_NEAR(r.Parameter("alpha2").value / 88e-6, 1.0, 1e-6);
  EXPECT_NEAR(r.Parameter("beta1").value / 4.77562, 1.0, 1e-6);
  EXPECT_NEAR(r.Parameter("beta2").value / 22.74612, 1.0, 1e-6);
  EXPECT_LT(r.Derived("max_relative_deviation").value, 1e-8);
}

TEST(FitExponential, RejectsTooFewPointsAndNonPositiveM) {
  CurveData c;
  c.source = "few.csv";
  for (int k = 0; k < 4; ++k) {
    c.x.push_back(0.01 * k);
    c.y.push_back(Eq12(c.x.back()));
  }
  try {
    FitExponentialMz(c);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("few.csv: 4 points are too few"), std::string::npos) << e.what();
  }
  for (int k = 4; k < 10; ++k) {
    c.x.push_back(0.01 * k);
    c.y.push_back(Eq12(c.x.back()));
  }
  c.y[7] = -1e-6;
  c.lines.assign(c.x.size(), 0);
  for (size_t k = 0; k < c.lines.size(); ++k) c.lines[k] = static_cast<int>(k) + 2;
  try {
    FitExponentialMz(c);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("few.csv:9: M must be > 0"), std::string::npos) << e.what();
  }
}

// The paper's §5.2 setting: 10 heights for V_rms 120–180 V on the line of Table 1
// (γ = 1377.91 V/m, δ = 41.04 V) with 4.3 V of noise in V (≈ its 2.87 % error).
CurveData Heights(uint64_t seed, double sd) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sd);
  CurveData c;
  c.source = "heights";
  for (int k = 0; k < 10; ++k) {
    const double z = (120.0 + 60.0 * k / 9.0 - 41.04) / 1377.91;
    c.x.push_back(z);
    c.y.push_back(1377.91 * z + 41.04 + noise(rng));
  }
  return c;
}

TEST(FitSemiEmpirical, RecoversGammaDeltaAndTheRelativeL2Error) {
  const CurveData c = Heights(5, 4.3);
  const FitReport r = FitSemiEmpirical(c);
  ExpectWithin4Sigma(r.Parameter("gamma"), 1377.91);
  ExpectWithin4Sigma(r.Parameter("delta"), 41.04);
  // Independent check: closed-form least squares and the §5.2 formula.
  double sz = 0, sv = 0, szz = 0, szv = 0;
  const double n = static_cast<double>(c.x.size());
  for (size_t k = 0; k < c.x.size(); ++k) {
    sz += c.x[k];
    sv += c.y[k];
    szz += c.x[k] * c.x[k];
    szv += c.x[k] * c.y[k];
  }
  const double gamma = (n * szv - sz * sv) / (n * szz - sz * sz);
  const double delta = (sv - gamma * sz) / n;
  EXPECT_NEAR(r.Parameter("gamma").value, gamma, 1e-8 * gamma);
  EXPECT_NEAR(r.Parameter("delta").value, delta, 1e-7 * std::fabs(delta));
  double num = 0, den = 0;
  for (size_t k = 0; k < c.x.size(); ++k) {
    num += std::pow(c.y[k] - gamma * c.x[k] - delta, 2);
    den += c.y[k] * c.y[k];
  }
  EXPECT_NEAR(r.Derived("relative_l2_error_percent").value, 100.0 * std::sqrt(num / den), 1e-9);
  EXPECT_GT(r.Derived("relative_l2_error_percent").value, 1.0);
  EXPECT_LT(r.Derived("relative_l2_error_percent").value, 5.0);
}

TEST(FitSemiEmpirical, GivenSigmaGivesTheTextbookStandardErrorsAndChi2) {
  // Ordinary least squares with known σ: σ_γ = σ/√Sxx, σ_δ = σ √(1/n + z̄²/Sxx), Sxx = Σ(z − z̄)²,
  // χ² = Σ (V − γ z − δ)²/σ², ν = n − 2; the interval uses the normal quantile 1.95996.
  const CurveData c = Heights(5, 4.3);
  CurveFitOptions o;
  o.sigma = 4.3;
  const FitReport r = FitSemiEmpirical(c, o);
  const double n = static_cast<double>(c.x.size());
  double zbar = 0.0, sxx = 0.0, chi2 = 0.0;
  for (double z : c.x) zbar += z / n;
  for (double z : c.x) sxx += (z - zbar) * (z - zbar);
  const double g = r.Parameter("gamma").value, d = r.Parameter("delta").value;
  for (size_t k = 0; k < c.x.size(); ++k) chi2 += std::pow((c.y[k] - g * c.x[k] - d) / 4.3, 2);
  EXPECT_NEAR(*r.Parameter("gamma").std_error, 4.3 / std::sqrt(sxx), 1e-9 * 4.3 / std::sqrt(sxx));
  const double sd = 4.3 * std::sqrt(1.0 / n + zbar * zbar / sxx);
  EXPECT_NEAR(*r.Parameter("delta").std_error, sd, 1e-9 * sd);
  ASSERT_TRUE(r.intervals.has_value());
  EXPECT_EQ(r.intervals->dof, n - 2.0);
  EXPECT_EQ(r.intervals->distribution, "normal");
  EXPECT_NEAR(r.intervals->quantile, 1.959963984540054, 1e-12);
  EXPECT_NEAR(*r.intervals->chi2, chi2, 1e-9 * chi2);
  // Without σ the same line, with s² = χ² σ²/ν in place of σ² and Student's t_{8,0.975} = 2.306004.
  const FitReport e = FitSemiEmpirical(c);
  EXPECT_NEAR(*e.Parameter("gamma").std_error, std::sqrt(chi2 / (n - 2.0)) * 4.3 / std::sqrt(sxx),
              1e-9 * *e.Parameter("gamma").std_error);
  EXPECT_NEAR(e.intervals->quantile, 2.306004135, 1e-8);
  EXPECT_EQ(e.intervals->distribution, "student_t");
  o.sigma = 0.0;
  EXPECT_THROW(FitSemiEmpirical(c, o), InputError);
}

TEST(FitInductanceGap, RecoversTableIAndItsLocalDescription) {
  // Table I of seed 003: L_e = 19.2 mH, K_x = -5.75 H/m, K_2x = 5000 H/m² at x_e = 1.4 mm,
  // i.e. L_inf = 5.975 mH, k1 = 3.04175e-5 H m, k2 = 0.9 mm; 25 gaps 0.4–3.2 mm, 0.1 % noise.
  const double L_inf = 5.975e-3, k1 = 3.04175e-5, k2 = 0.9e-3;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-3);
  CurveData c;
  c.source = "gap";
  for (int k = 0; k < 25; ++k) {
    const double x = 0.4e-3 + 2.8e-3 * k / 24.0;
    c.x.push_back(x);
    c.y.push_back((L_inf + k1 / (x + k2)) * (1.0 + noise(rng)));
  }
  const FitReport r = FitInductanceGap(c, 1.4e-3);
  ExpectWithin4Sigma(r.Parameter("L_inf"), L_inf);
  ExpectWithin4Sigma(r.Parameter("k1"), k1);
  ExpectWithin4Sigma(r.Parameter("k2"), k2);
  for (auto [name, truth] : {std::pair{"L_e", 19.2e-3}, {"K_x", -5.75}, {"K_2x", 5000.0}}) {
    const DerivedQuantity& d = r.Derived(name);
    ASSERT_TRUE(d.std_error.has_value()) << name;
    EXPECT_LE(std::fabs(d.value - truth), 4.0 * *d.std_error) << name << " = " << d.value
                                                              << " +- " << *d.std_error;
  }
}

}  // namespace
}  // namespace maglev::identify
