// The design's fast path: the split degree-7 true polynomial (true_characteristic.h) and the
// allocation-free root finder (SmallPolynomialRoots), against the full modal analysis and
// against Eigen's general eigensolver.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "tests/tuned_lc/test_util.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/polynomial.h"
#include "tuned_lc/static_state.h"
#include "tuned_lc/true_characteristic.h"

namespace maglev {
namespace {

using Complex = std::complex<double>;

// Random gains in the default design box (K_p in [0, 20], T log-uniform in [1e-4, 1] s, n in 2..20).
TunedLcGains RandomGains(std::mt19937_64& rng, int sign) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TunedLcGains g;
  g.Kp = 20.0 * unit(rng);
  g.T = std::pow(10.0, -4.0 + 4.0 * unit(rng));
  g.n = 2 + static_cast<int>(19.0 * unit(rng)) % 19;
  g.sign = sign;
  return g;
}

std::vector<TunedLcParameters> Rigs() {
  const TunedLcParameters spring = testing::JinHiguchi().nominal;
  TunedLcParameters gravity = spring;
  gravity.restoring = TunedLcRestoring::kGravity;
  gravity.E *= std::sqrt(gravity.m * gravity.g / ComputeTunedLcStatic(gravity).F_e);  // eqs 10-11: F_e = m g
  TunedLcParameters heavy = spring;
  heavy.m *= 1.2;
  return {spring, gravity, heavy};
}

TEST(TunedLcTrueCharacteristic, TimesDcIsBuildCharacteristicsAlpha) {
  // Eq 1 of true_characteristic.h: D_c (D_c P + N_c Q) must reproduce alpha of
  // BuildCharacteristic (an independent product of the full rows). Each coefficient agrees to
  // 1e-12 of the largest |term| summed into it (rounding of two orderings of the same sums;
  // measured worst 3.5e-14).
  std::mt19937_64 rng(11);
  for (const TunedLcParameters& p : Rigs())
    for (int sign : {-1, 1})
      for (int trial = 0; trial < 50; ++trial) {
        const TunedLcGains g = RandomGains(rng, sign);
        const std::array<double, 8> t = TrueCharacteristic(SplitTrueCharacteristic(p, sign), g);
        const Polynomial alpha = BuildCharacteristic(p, ComputeTunedLcStatic(p), g).alpha;
        ASSERT_EQ(alpha.size(), 9u);
        for (size_t k = 0; k < 9; ++k) {
          const double lo = k < 8 ? t[k] : 0.0, hi = k > 0 ? g.T * t[k - 1] : 0.0;
          const double scale = std::max({std::abs(lo), std::abs(hi), std::abs(alpha[k])});
          EXPECT_NEAR(lo + hi, alpha[k], 1e-12 * scale) << "s^" << k << " sign " << sign << " trial " << trial;
        }
      }
}

TEST(TunedLcTrueCharacteristic, StabilityMatchesAnalyseModes) {
  // The design's objective (TrueStability) against the reported one (AnalyseModes: 8 roots, the
  // nearest to -1/T removed), on 3 rigs x 2 signs x 300 random gains of the design box and the
  // two designed optima. Where no true root is near -1/T, both are the same roots of the same
  // polynomial to rounding: abscissa within 1e-12 of max(1 1/s, |root|) (the roots' size sets
  // their rounding; measured worst 2.8e-15), damping within 1e-12 (measured 2.6e-15).
  std::mt19937_64 rng(5);
  int compared = 0;
  for (const TunedLcParameters& p : Rigs())
    for (int sign : {-1, 1}) {
      const TunedLcTrueSplit split = SplitTrueCharacteristic(p, sign);
      std::vector<TunedLcGains> gains = {{20.0, 1.0, 20, sign}, {0.0, 0.006989312301092054, 4, sign}};
      for (int trial = 0; trial < 300; ++trial) gains.push_back(RandomGains(rng, sign));
      for (const TunedLcGains& g : gains) {
        const TunedLcModes full = AnalyseModes(p, g);
        // Skip the (rare) gains with a true root within 1e-3 relative of -1/T: there the full
        // analysis may remove the true root in place of the spurious one.
        const double spurious = -1.0 / g.T;
        bool near = false;
        for (const Complex& r : full.roots)
          if (r != full.spurious_roots[0] && std::abs(r - spurious) < 1e-3 * std::abs(spurious)) near = true;
        if (near) continue;
        double size = 1.0;
        for (const Complex& r : full.true_roots)
          if (r.real() == full.spectral_abscissa) size = std::max(size, std::abs(r));
        const TunedLcStability fast = TrueStability(split, g);
        EXPECT_NEAR(fast.spectral_abscissa, full.spectral_abscissa, 1e-12 * size)
            << "Kp " << g.Kp << " T " << g.T << " n " << g.n << " sign " << sign;
        EXPECT_NEAR(fast.min_slow_damping, full.min_slow_damping, 1e-12);
        ++compared;
      }
    }
  EXPECT_GT(compared, 1700);  // of 1812 (measured: none skipped)
}

TEST(TunedLcTrueCharacteristic, RejectsAMismatchedSign) {
  const TunedLcTrueSplit split = SplitTrueCharacteristic(testing::JinHiguchi().nominal, 1);
  EXPECT_THROW(TrueCharacteristic(split, TunedLcGains{1.0, 0.01, 4, -1}), std::logic_error);
  EXPECT_THROW(SplitTrueCharacteristic(testing::JinHiguchi().nominal, 0), std::logic_error);
}

// Ascending coefficients of prod (s - r) over `roots` (complex pairs listed both ways).
std::vector<double> FromRoots(const std::vector<Complex>& roots) {
  std::vector<Complex> c = {1.0};
  for (const Complex& r : roots) {
    c.insert(c.begin(), 0.0);
    for (size_t k = 0; k + 1 < c.size(); ++k) c[k] -= r * c[k + 1];
  }
  std::vector<double> out;
  for (const Complex& x : c) out.push_back(x.real());
  return out;
}

// The largest distance from an expected root to the nearest computed one, over |expected|.
double WorstRelativeMiss(const std::vector<Complex>& expected, const std::vector<Complex>& got) {
  double worst = 0.0;
  for (const Complex& e : expected) {
    double best = HUGE_VAL;
    for (const Complex& r : got) best = std::min(best, std::abs(r - e));
    worst = std::max(worst, best / std::abs(e));
  }
  return worst;
}

std::vector<Complex> Small(const std::vector<double>& a) {
  std::vector<Complex> roots(a.size() - 1);
  SmallPolynomialRoots(a.data(), static_cast<int>(a.size()) - 1, roots.data());
  return roots;
}

// The former PolynomialRoots (before SmallPolynomialRoots): Eigen::EigenSolver on the scaled
// companion matrix, then the same Newton polish, kept here as the reference.
std::vector<Complex> EigenSolverRoots(const std::vector<double>& a) {
  const int N = static_cast<int>(a.size()) - 1;
  const double S = std::pow(std::abs(a[0] / a.back()), 1.0 / N);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(N, N);
  for (int k = 0; k < N; ++k) companion(0, N - 1 - k) = -a[static_cast<size_t>(k)] * std::pow(S, k - N) / a.back();
  for (int k = 1; k < N; ++k) companion(k, k - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
  EXPECT_EQ(solver.info(), Eigen::Success);
  auto evaluate = [&](Complex s, Complex* value, Complex* slope) {
    Complex v = a.back(), d = 0.0;
    for (size_t k = a.size() - 1; k-- > 0;) {
      d = d * s + v;
      v = v * s + a[k];
    }
    *value = v;
    *slope = d;
  };
  std::vector<Complex> roots;
  for (int k = 0; k < N; ++k) {
    Complex s = solver.eigenvalues()[k] * S, value, slope, next_value, next_slope;
    evaluate(s, &value, &slope);
    double residual = std::norm(value);
    for (int it = 0; it < 8 && residual > 0.0 && slope != 0.0; ++it) {
      const Complex next = s - value / slope;
      evaluate(next, &next_value, &next_slope);
      if (!(std::norm(next_value) < residual)) break;
      s = next;
      residual = std::norm(next_value);
      value = next_value;
      slope = next_slope;
    }
    if (std::abs(s.imag()) <= 1e-12 * std::abs(s)) s = s.real();
    roots.push_back(s);
  }
  return roots;
}

TEST(SmallPolynomialRoots, SameAsTheEigenSolverPath) {
  // The real Schur form started from the companion matrix (already Hessenberg: Eigen's reduction
  // of it is the identity) must give the former path's roots, in the same order, to 1e-14
  // relative (the same arithmetic; measured: bit for bit on all 800), on 600 random polynomials
  // of degree 1..12 with coefficients spanning ~20 decades and 200 of the design's degree 7.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<double>> polynomials;
  for (int trial = 0; trial < 600; ++trial) {
    std::vector<double> a(static_cast<size_t>(1 + trial % kMaxSmallDegree) + 1);
    for (double& x : a) x = normal(rng) * std::pow(10.0, 3.0 * normal(rng));
    polynomials.push_back(a);
  }
  const TunedLcParameters p = testing::JinHiguchi().nominal;
  for (int sign : {-1, 1})
    for (int trial = 0; trial < 100; ++trial) {
      const std::array<double, 8> t = TrueCharacteristic(SplitTrueCharacteristic(p, sign), RandomGains(rng, sign));
      polynomials.emplace_back(t.begin(), t.end());
    }
  for (const std::vector<double>& a : polynomials) {
    const std::vector<Complex> expected = EigenSolverRoots(a), got = Small(a);
    ASSERT_EQ(got.size(), expected.size());
    for (size_t k = 0; k < got.size(); ++k)
      EXPECT_LE(std::abs(got[k] - expected[k]), 1e-14 * std::abs(expected[k])) << "degree " << a.size() - 1;
  }
}

TEST(SmallPolynomialRoots, KnownRootsIncludingClusteredAndNearImaginary) {
  // Polynomials built from known roots; the expected accuracy follows the roots' conditioning:
  // simple separated roots 1e-12 relative, a double root eps^(1/2) ~ 1e-8, a triple root
  // eps^(1/3) ~ 6e-6 (times a small constant: 1e-7 and 3e-5 allowed; measured 3e-16, 1.3e-8,
  // 1.3e-5).
  struct Case {
    std::vector<Complex> roots;
    double tolerance;
  };
  const Complex j(0.0, 1.0);
  const std::vector<Case> cases = {
      // The designed sign +1 optimum's shape: two pairs at equal real part, a fast pair, reals.
      {{-21.83 + 126.0 * j, -21.83 - 126.0 * j, -21.83 + 198.0 * j, -21.83 - 198.0 * j, -427.0 + 4811.0 * j,
        -427.0 - 4811.0 * j, -143.0},
       1e-12},
      // Near-imaginary pairs (|Re| / |s| = 1e-9) and real roots spanning 6 decades.
      {{1e-7 + 100.0 * j, 1e-7 - 100.0 * j, -2e-7 + 3000.0 * j, -2e-7 - 3000.0 * j, -1e-2, -1e4}, 1e-12},
      // A double real root and a double complex pair.
      {{-5.0, -5.0, -1.0 + 2.0 * j, -1.0 - 2.0 * j, -1.0 + 2.0 * j, -1.0 - 2.0 * j, -50.0}, 1e-7},
      // A cluster 1e-6 apart and a triple root.
      {{-3.0, -3.0 + 3e-6, -3.0 - 3e-6, -7.0, -7.0, -7.0, 2.0}, 3e-5},
  };
  for (const Case& c : cases) {
    const std::vector<double> a = FromRoots(c.roots);
    EXPECT_LT(WorstRelativeMiss(c.roots, Small(a)), c.tolerance);
    EXPECT_LT(WorstRelativeMiss(c.roots, PolynomialRoots(a)), c.tolerance);
  }
  // The near-imaginary pairs' real parts themselves, the abscissa's sign: absolute error within
  // 1e-12 |s| = 1e-10 at |s| = 100 (the pair's real part is 1e-7).
  const std::vector<Complex> r = Small(FromRoots(cases[1].roots));
  double abscissa = -HUGE_VAL;
  for (const Complex& x : r) abscissa = std::max(abscissa, x.real());
  EXPECT_NEAR(abscissa, 1e-7, 1e-10);
}

TEST(SmallPolynomialRoots, ExactZeroRootsAndBadInput) {
  // s^2 (s + 2)(s - 3) = s^4 - s^3 - 6 s^2: two exact zeros, then -2 and 3 to 1e-14 relative.
  const std::vector<Complex> r = Small({0.0, 0.0, -6.0, -1.0, 1.0});
  EXPECT_EQ(std::count(r.begin(), r.end(), Complex(0.0)), 2);
  EXPECT_LT(WorstRelativeMiss({-2.0, 3.0}, r), 1e-14);
  std::vector<Complex> out(20);
  const double zero_lead[] = {1.0, 2.0, 0.0};
  EXPECT_THROW(SmallPolynomialRoots(zero_lead, 2, out.data()), std::logic_error);
  const std::vector<double> too_long(kMaxSmallDegree + 2, 1.0);
  EXPECT_THROW(SmallPolynomialRoots(too_long.data(), kMaxSmallDegree + 1, out.data()), std::logic_error);
}

}  // namespace
}  // namespace maglev
