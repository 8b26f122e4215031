// AnalyseDirections (identify/uncertainty.h) on Jacobians whose answer is known in closed form:
// a model in which only the product p1·p2 is identifiable, the same with the degeneracy broken
// weakly (against the 2×2 inverse by hand), a linear coordinate measured in units of its scale,
// and the names of combinations.
#include <gtest/gtest.h>

#include <cmath>

#include "identify/uncertainty.h"

namespace maglev::identify {
namespace {

// y_k = p1 p2 f(t_k) + eps p1 g(t_k) at p1 = 2, p2 = 3, σ = 1, on t_k = k/100, k < 200:
// ∂y/∂log p1 = a + b, ∂y/∂log p2 = a with a = p1 p2 f, b = eps p1 g.
struct ProductModel {
  Eigen::VectorXd a, b;
  explicit ProductModel(double eps) : a(200), b(200) {
    for (int k = 0; k < 200; ++k) {
      const double t = k / 100.0;
      a[k] = 6.0 * std::exp(-t) * std::sin(5.0 * t);
      b[k] = eps * 2.0 * t;
    }
  }
  Eigen::MatrixXd Jacobian() const {
    Eigen::MatrixXd J(200, 2);
    J.col(0) = a + b;
    J.col(1) = a;
    return J;
  }
};

const std::vector<std::string> kNames = {"p1", "p2"};

TEST(Directions, OnlyTheProductIsIdentifiable) {
  // eps = 0: y depends on p1 p2 only. The null direction is (1, -1)/√2 ("p1·p2⁻¹", no standard
  // error); the determined one (1, 1)/√2 ("p1·p2"), with std error s/(√2 |a|) along the unit
  // vector (J (1,1)/√2 = √2 a) and s/|a| for log(p1 p2) itself (y = q f with q = p1 p2:
  // ∂y/∂log q = a).
  const ProductModel m(0.0);
  const double s2 = 1.3;
  const FitDirections d = AnalyseDirections(m.Jacobian(), kNames, {true, true}, {0.0, 0.0}, s2, 1, {});
  ASSERT_EQ(d.directions.size(), 2u);
  const FitDirection& weak = d.directions[0];
  const FitDirection& strong = d.directions[1];
  EXPECT_EQ(weak.combination, "p1·p2⁻¹");
  EXPECT_FALSE(weak.std_error.has_value());
  EXPECT_TRUE(weak.poorly_determined);
  EXPECT_EQ(strong.combination, "p1·p2");
  EXPECT_EQ(strong.exponents, (std::vector<double>{1.0, 1.0}));
  EXPECT_NEAR(strong.components[0], M_SQRT1_2, 1e-12);
  EXPECT_NEAR(strong.components[1], M_SQRT1_2, 1e-12);
  ASSERT_TRUE(strong.std_error && strong.combination_std_error);
  EXPECT_NEAR(*strong.std_error, std::sqrt(s2) / (std::sqrt(2.0) * m.a.norm()), 1e-12 * *strong.std_error);
  EXPECT_NEAR(*strong.combination_std_error, std::sqrt(s2) / m.a.norm(), 1e-12 * *strong.combination_std_error);
  EXPECT_FALSE(strong.poorly_determined);  // ~1e-3 relative
}

TEST(Directions, AWeaklyBrokenDegeneracyNamesTheRatioWithItsStandardError) {
  // eps = 0.02: the ratio p1/p2 is determined only through b. Expected variance of
  // log p1 − log p2 from the 2×2 inverse of JᵀJ = [[A+2B+C, A+B], [A+B, A]] (A = a·a,
  // B = a·b, C = b·b) by hand: var = s² (1, -1) (JᵀJ)⁻¹ (1, -1)ᵀ.
  const ProductModel m(0.02);
  const double A = m.a.squaredNorm(), B = m.a.dot(m.b), C = m.b.squaredNorm();
  const double f11 = A + 2 * B + C, f12 = A + B, f22 = A, det = f11 * f22 - f12 * f12;
  const double var = (f22 + f11 + 2.0 * f12) / det;  // (1,-1) adj(F) (1,-1)ᵀ / det
  const FitDirections d = AnalyseDirections(m.Jacobian(), kNames, {true, true}, {0.0, 0.0}, 1.0, 0, {});
  const FitDirection& weak = d.directions[0];
  EXPECT_EQ(weak.combination, "p1·p2⁻¹");
  ASSERT_TRUE(weak.combination_std_error.has_value());
  EXPECT_NEAR(*weak.combination_std_error, std::sqrt(var), 1e-9 * std::sqrt(var));
  // The weak direction is the ratio up to O(b/a): cosine with (1, -1)/√2 above 0.99.
  EXPECT_GT(std::fabs(weak.components[0] - weak.components[1]) * M_SQRT1_2, 0.99);
  // Its std error is s/σ_min, with σ_min² the smaller eigenvalue of the 2×2 F (closed form).
  const double lmin = 0.5 * (f11 + f22) - std::sqrt(0.25 * (f11 - f22) * (f11 - f22) + f12 * f12);
  EXPECT_NEAR(*weak.std_error, 1.0 / std::sqrt(lmin), 1e-8 / std::sqrt(lmin));
  EXPECT_TRUE(weak.poorly_determined) << *weak.std_error;  // ~0.2 relative here
  EXPECT_FALSE(d.directions[1].poorly_determined);
}

TEST(Directions, ALinearCoordinateIsMeasuredInUnitsOfItsScale) {
  // One offset o (linear, scale 0.01) with ∂y/∂o = 1 at N = 400 samples and s = 1:
  // σ_o = s/√N = 0.05, so along o/scale the std error is 0.05/0.01 = 5.
  Eigen::MatrixXd J = Eigen::MatrixXd::Ones(400, 1);
  const FitDirections d = AnalyseDirections(J, {"o"}, {false}, {0.01}, 1.0, 0, {});
  ASSERT_EQ(d.directions.size(), 1u);
  EXPECT_EQ(d.scale, std::vector<double>{0.01});
  EXPECT_NEAR(*d.directions[0].std_error, (1.0 / 20.0) / 0.01, 1e-12);
  EXPECT_TRUE(d.directions[0].poorly_determined);  // 5 > 0.1
}

TEST(Directions, CombinationNames) {
  EXPECT_EQ(CombinationName({"R2", "l2", "alpha1", "beta"}, {1.0, -1.0, 0.5, 0.0}), "R2·l2⁻¹·alpha1^0.5");
  EXPECT_EQ(CombinationName({"a", "b"}, {2.0, -2.0}), "a²·b⁻²");
  EXPECT_EQ(CombinationName({"a", "b", "c"}, {1.0, -0.25, 12.0}), "a·b^-0.25·c¹²");
}

}  // namespace
}  // namespace maglev::identify
