// Uncertainty at the optimum of a least-squares fit, and the identifiability analysis.
//   * covariance: the pseudo-inverse (JᵀJ)⁺ of the fit coordinates θ from the SVD of J, as
//     ceres::Covariance's DENSE_SVD computes it, scaled by the residual variance
//     s² = 2 cost / (N − P); standard errors of the physical parameters by the delta method,
//     σ_p = |dp/dθ| σ_θ (p σ_θ for a log parametrisation).
//   * J (N×P) is never held whole: a row-block Householder QR over the residual blocks gives
//     its P×P factor R (J = Q R, JᵀJ = RᵀR), which has J's column norms, singular values and
//     right singular vectors; every analysis below runs on R.
//   * identifiability: from the SVD of the column-scaled Jacobian J D⁻¹ (D = column norms):
//     a zero column is a parameter the data do not depend on; a singular value below
//     rank_tolerance × the largest is a null direction, and every parameter with a component
//     in it is unidentifiable (no standard error is reported for it); relative standard errors
//     above poorly_determined are warned.
//   * directions: the eigenvectors of the scaled Fisher information J_φᵀ J_φ (φ = log p, a
//     linear parameter over its scale), named as products of powers of the parameters, with
//     the standard error s/√λ along each; above poor_direction: warned "poor_direction". The
//     pairwise correlations are reported, not warned: a |ρ| near 1 says nothing of how well
//     the combinations are determined, and its verdict at a fixed threshold flips between
//     replicates of one experiment.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "results/fit_report.h"

namespace ceres {
class Problem;
}

namespace maglev::identify {

struct UncertaintyOptions {
  // A direction v of the column-scaled Jacobian with σ_v < rank_tolerance σ_max is a null
  // direction: the parameters whose relative change along it exceeds participation × the
  // largest are not identifiable.
  double rank_tolerance = 1e-7;
  double participation = 0.1;
  double poorly_determined = 0.5;  // σ_p / |p| above this: warn "poorly_determined"
  // A direction of φ whose standard error s/√λ exceeds this is warned "poor_direction".
  double poor_direction = 0.1;
  // The dominant parameters of a direction, named in its combination: |v_j| ≥ this × max |v|.
  double dominant = 0.2;
};

// What would resolve a problem among the free parameters `involved` (indices into the
// report's first P parameters); supplied by the caller, who knows the measurements.
using RemedyFn = std::function<std::string(const std::vector<int>& involved)>;

// The first remedy of every trace fit: "fix [one of] R1, l1 at an independently measured value
// (leave it out of --free)", naming report.parameters[involved].
std::string FixAtMeasuredValue(const FitReport& report, const std::vector<int>& involved);

// Fills, for the P free parameters report->parameters[0..P-1] held in the parameter block
// `theta` of `problem`: std_error and identifiable, correlation_names / correlation,
// residual_variance, directions, and the identifiability warnings. log_coordinate[j]:
// θ_j = log p_j (else θ_j = p_j). linear_scale[j] (if given): the divisor of a linear
// coordinate in the direction analysis (default |p_j|, or 1 if p_j = 0).
void ComputeUncertainty(ceres::Problem* problem, double* theta,
                        const std::vector<bool>& log_coordinate, const RemedyFn& remedy,
                        const UncertaintyOptions& options, FitReport* report,
                        const std::vector<double>& linear_scale = {});

// The directions of a weighted Jacobian J (N×P, columns in the fit coordinates θ): the right
// singular vectors of J_φ = J diag(d) (d_j = 1 for a log coordinate, scale[j] for a linear one),
// weakest first, with std_error s/√λ (s² = residual_variance, λ = singular value²). The last
// `null_directions` (the rank deficiency found on the column-scaled J) get no standard error.
FitDirections AnalyseDirections(const Eigen::MatrixXd& jacobian, const std::vector<std::string>& names,
                                const std::vector<bool>& log_coordinate, const std::vector<double>& scale,
                                double residual_variance, int null_directions,
                                const UncertaintyOptions& options);

// "R2·l2⁻¹·alpha1^0.5": the product of names[j]^exponents[j] over the non-zero exponents;
// integer exponents as superscripts.
std::string CombinationName(const std::vector<std::string>& names, const std::vector<double>& exponents);

// Null directions of a dense Jacobian (N×P) after column scaling: the right singular vectors
// with σ < rank_tolerance σ_max, plus unit vectors for zero columns. Used to test whether an
// extra measurement would resolve them.
std::vector<Eigen::VectorXd> NullDirections(const Eigen::MatrixXd& jacobian,
                                            double rank_tolerance);

}  // namespace maglev::identify
