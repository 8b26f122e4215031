#include "identify/uncertainty.h"

#include <ceres/ceres.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace maglev::identify {
namespace {

// Right singular vectors and singular values (descending) of the column-scaled Jacobian.
struct ScaledSvd {
  Eigen::VectorXd column_norms;
  Eigen::VectorXd singular_values;
  Eigen::MatrixXd V;
};

ScaledSvd AnalyseJacobian(const Eigen::MatrixXd& J) {
  ScaledSvd out;
  const Eigen::Index P = J.cols();
  out.column_norms = J.colwise().norm().transpose();
  const double largest = out.column_norms.size() ? out.column_norms.maxCoeff() : 0.0;
  Eigen::MatrixXd Jn = J;
  for (Eigen::Index j = 0; j < P; ++j) {
    if (out.column_norms[j] > 1e-14 * largest) Jn.col(j) /= out.column_norms[j];
    else Jn.col(j).setZero();
  }
  // For tall Jacobians, the SVD of R from a QR has the same singular values and V.
  Eigen::MatrixXd R = Jn;
  if (Jn.rows() > P) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jn);
    R = qr.matrixQR().topRows(P).triangularView<Eigen::Upper>();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  out.singular_values = Eigen::VectorXd::Zero(P);
  out.singular_values.head(svd.singularValues().size()) = svd.singularValues();
  out.V = svd.matrixV();
  return out;
}

std::string Coordinate(const std::string& name, bool log) { return log ? "log(" + name + ")" : name; }

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (size_t k = 0; k < names.size(); ++k) s += (k ? (k + 1 == names.size() ? " and " : ", ") : "") + names[k];
  return s;
}


std::string Superscript(int n) {
  static const char* digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = n < 0 ? "⁻" : "";
  for (char c : std::to_string(std::abs(n))) s += digits[c - '0'];
  return s;
}

}  // namespace

std::string CombinationName(const std::vector<std::string>& names, const std::vector<double>& exponents) {
  std::string s;
  for (size_t j = 0; j < names.size() && j < exponents.size(); ++j) {
    const double e = exponents[j];
    if (e == 0.0) continue;
    s += (s.empty() ? "" : "·") + names[j];
    if (e == std::round(e)) {
      if (e != 1.0) s += Superscript(static_cast<int>(e));
    } else {
      std::ostringstream os;
      os << "^" << e;
      s += os.str();
    }
  }
  return s;
}

FitDirections AnalyseDirections(const Eigen::MatrixXd& jacobian, const std::vector<std::string>& names,
                                const std::vector<bool>& log_coordinate, const std::vector<double>& scale,
                                double residual_variance, int null_directions,
                                const UncertaintyOptions& options) {
  const Eigen::Index P = jacobian.cols();
  FitDirections out;
  out.parameters = names;
  out.scale.assign(static_cast<size_t>(P), 0.0);
  out.threshold = options.poor_direction;
  Eigen::MatrixXd Jphi = jacobian;
  for (Eigen::Index j = 0; j < P; ++j)
    if (!log_coordinate[static_cast<size_t>(j)]) {
      out.scale[static_cast<size_t>(j)] = scale[static_cast<size_t>(j)];
      Jphi.col(j) *= scale[static_cast<size_t>(j)];  // ∂r/∂(θ_j / scale_j)
    }
  Eigen::MatrixXd R = Jphi;
  if (Jphi.rows() > P) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jphi);
    R = qr.matrixQR().topRows(P).triangularView<Eigen::Upper>();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  Eigen::VectorXd sv = Eigen::VectorXd::Zero(P);
  sv.head(svd.singularValues().size()) = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  const double s = std::sqrt(residual_variance);
  // Covariance of φ, s² Σ v vᵀ / σ², over the determined directions (the pseudo-inverse).
  const Eigen::Index determined = std::max<Eigen::Index>(P - null_directions, 0);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(P, P);
  for (Eigen::Index i = 0; i < determined; ++i)
    C += residual_variance / (sv[i] * sv[i]) * V.col(i) * V.col(i).transpose();
  for (Eigen::Index i = P - 1; i >= 0; --i) {  // weakest first
    FitDirection d;
    Eigen::VectorXd v = V.col(i);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    const double vmax = std::fabs(v[largest]);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(P);
    for (Eigen::Index j = 0; j < P; ++j)
      if (std::fabs(v[j]) >= options.dominant * vmax) e[j] = std::round(4.0 * v[j] / vmax) / 4.0;
    Eigen::Index first = 0;
    while (first < P && e[first] == 0.0) ++first;
    if (first < P && e[first] < 0.0) {  // sign convention: the first named parameter's exponent > 0
      v = -v;
      e = -e;
    }
    d.components.assign(v.data(), v.data() + P);
    d.exponents.assign(e.data(), e.data() + P);
    for (double& x : d.exponents) x += 0.0;  // no -0
    d.combination = CombinationName(names, d.exponents);
    if (i < determined && sv[i] > 0.0) {
      d.std_error = s / sv[i];
      d.combination_std_error = std::sqrt(std::max(e.dot(C * e), 0.0));
    }
    d.poorly_determined = !d.std_error || *d.std_error > options.poor_direction;
    out.directions.push_back(std::move(d));
  }
  return out;
}


std::string FixAtMeasuredValue(const FitReport& report, const std::vector<int>& involved) {
  std::string names;
  bool initial = false;  // a fitted initial state x0.<state>[k] comes from --initial-state
  for (int j : involved) {
    const std::string& name = report.parameters[static_cast<size_t>(j)].name;
    names += (names.empty() ? "" : ", ") + name;
    initial |= name.rfind("x0.", 0) == 0;
  }
  return "fix " + std::string(involved.size() > 1 ? "one of " : "") + names +
         " at an independently measured value (leave it out of --free" +
         (initial ? "; an initial state out of --initial-state fit:<states>" : "") + ")";
}

std::vector<Eigen::VectorXd> NullDirections(const Eigen::MatrixXd& jacobian,
                                            double rank_tolerance) {
  const ScaledSvd a = AnalyseJacobian(jacobian);
  std::vector<Eigen::VectorXd> out;
  const double largest = a.column_norms.size() ? a.column_norms.maxCoeff() : 0.0;
  const double smax = a.singular_values.size() ? a.singular_values[0] : 0.0;
  for (Eigen::Index j = 0; j < jacobian.cols(); ++j)
    if (!(a.column_norms[j] > 1e-14 * largest)) out.push_back(Eigen::VectorXd::Unit(jacobian.cols(), j));
  for (Eigen::Index i = 0; i < a.singular_values.size(); ++i) {
    if (a.singular_values[i] < rank_tolerance * smax) {
      const Eigen::VectorXd v = a.V.col(i);
      bool zero_column_only = false;  // already reported as a unit vector
      for (Eigen::Index j = 0; j < v.size(); ++j)
        if (std::fabs(v[j]) > 0.999 && !(a.column_norms[j] > 1e-14 * largest)) zero_column_only = true;
      if (!zero_column_only) out.push_back(v);
    }
  }
  return out;
}

namespace {

// The weighted Jacobian J (N×P) of `problem` by θ at θ, reduced to its triangular factor R
// (J = Q R), with the cost and N.
struct JacobianFactor {
  Eigen::MatrixXd R;  // P×P, upper triangular
  double cost = 0.0;
  size_t residuals = 0;
};

// Evaluates the residual blocks in chunks of at least kChunkRows rows (each by the problem, so
// a loss function is applied as in the fit) and folds each chunk's rows into R by a Householder
// QR of [R; J_chunk]: the memory is that of one chunk, not of J. The residuals are evaluated
// once over all blocks first (on 2 threads), so that cost functions that cache their last
// evaluation answer the chunks from the cache.
JacobianFactor FactorJacobian(ceres::Problem* problem, double* theta, int P) {
  constexpr int kChunkRows = 4096;
  JacobianFactor out;
  ceres::Problem::EvaluateOptions all;
  all.parameter_blocks = {theta};
  all.num_threads = 2;
  std::vector<double> residuals;
  if (!problem->Evaluate(all, &out.cost, &residuals, nullptr, nullptr))
    throw SolverError("the model could not be evaluated at the optimum");
  out.residuals = residuals.size();
  residuals = {};
  std::vector<ceres::ResidualBlockId> blocks;
  problem->GetResidualBlocks(&blocks);
  out.R = Eigen::MatrixXd::Zero(P, P);
  for (size_t first = 0; first < blocks.size();) {
    ceres::Problem::EvaluateOptions chunk;
    chunk.parameter_blocks = {theta};
    int rows = 0;
    for (; first < blocks.size() && rows < kChunkRows; ++first) {
      chunk.residual_blocks.push_back(blocks[first]);
      rows += problem->GetCostFunctionForResidualBlock(blocks[first])->num_residuals();
    }
    double cost = 0.0;
    ceres::CRSMatrix crs;
    if (!problem->Evaluate(chunk, &cost, nullptr, nullptr, &crs))
      throw SolverError("the model could not be evaluated at the optimum");
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P + crs.num_rows, P);
    A.topRows(P) = out.R;
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[static_cast<size_t>(r)]; k < crs.rows[static_cast<size_t>(r) + 1]; ++k)
        A(P + r, crs.cols[static_cast<size_t>(k)]) = crs.values[static_cast<size_t>(k)];
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
    out.R = qr.matrixQR().topRows(P).triangularView<Eigen::Upper>();
  }
  return out;
}

// (JᵀJ)⁺ from the SVD of R (the singular values and right singular vectors of J), truncated
// where σ_i < σ_max √min_reciprocal_condition_number: what ceres::Covariance computes with
// DENSE_SVD and null_space_rank −1 (a Jacobi SVD of J, whose QR preconditioner reduces J to
// R first). False if J is zero or the result is not finite.
bool PseudoInverseOfNormalMatrix(const Eigen::MatrixXd& R, double min_reciprocal_condition_number,
                                 Eigen::MatrixXd* C) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  *C = Eigen::MatrixXd::Zero(R.cols(), R.cols());
  if (sv.size() == 0 || !(sv[0] > 0.0)) return false;
  const double ratio = std::sqrt(min_reciprocal_condition_number);
  for (Eigen::Index i = 0; i < sv.size() && sv[i] / sv[0] >= ratio; ++i)
    *C += svd.matrixV().col(i) * svd.matrixV().col(i).transpose() / (sv[i] * sv[i]);
  return C->allFinite();
}

}  // namespace

void ComputeUncertainty(ceres::Problem* problem, double* theta,
                        const std::vector<bool>& log_coordinate, const RemedyFn& remedy,
                        const UncertaintyOptions& options, FitReport* report,
                        const std::vector<double>& linear_scale) {
  const int P = static_cast<int>(log_coordinate.size());
  std::vector<FitParameter>& params = report->parameters;
  // The weighted Jacobian at the optimum as its factor R, which stands in for J below (the
  // analyses depend on J only through JᵀJ = RᵀR).
  const JacobianFactor factor = FactorJacobian(problem, theta, P);
  const Eigen::MatrixXd& J = factor.R;
  const double cost = factor.cost;
  const size_t N = factor.residuals;
  report->residuals = N;
  report->residual_variance = N > static_cast<size_t>(P) ? 2.0 * cost / static_cast<double>(N - static_cast<size_t>(P)) : NAN;
  const double s2 = report->residual_variance;

  report->correlation_names.clear();
  for (int j = 0; j < P; ++j) report->correlation_names.push_back(params[static_cast<size_t>(j)].name);
  report->correlation = Eigen::MatrixXd::Constant(P, P, NAN);
  auto name = [&](int j) { return params[static_cast<size_t>(j)].name; };
  auto involved_names = [&](const std::vector<int>& idx) {
    std::vector<std::string> n;
    for (int j : idx) n.push_back(name(j));
    return n;
  };

  // Identifiability from the column-scaled SVD.
  const ScaledSvd a = AnalyseJacobian(J);
  const double largest = a.column_norms.size() ? a.column_norms.maxCoeff() : 0.0;
  const double smax = a.singular_values.size() ? a.singular_values[0] : 0.0;
  std::vector<bool> identifiable(static_cast<size_t>(P), std::isfinite(s2));
  for (int j = 0; j < P; ++j) {
    if (a.column_norms[j] > 1e-14 * largest) continue;
    identifiable[static_cast<size_t>(j)] = false;
    report->identifiability.push_back(
        {"no_effect", {name(j)},
         "the data do not depend on " + name(j) + " at all (its column of the Jacobian is zero)",
         remedy({j})});
  }
  for (int i = 0; i < P; ++i) {
    if (!(a.singular_values[i] < options.rank_tolerance * smax)) continue;
    // The null direction in fit coordinates is u = D⁻¹ v (J u = 0). Participation is judged
    // on the relative parameter changes it implies (u_j for log coordinates, u_j / |p_j|
    // otherwise), normalised to a largest of 1.
    std::vector<int> idx;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(P), rel = Eigen::VectorXd::Zero(P);
    for (int j = 0; j < P; ++j) {
      if (!(a.column_norms[j] > 1e-14 * largest)) continue;
      u[j] = a.V(j, i) / a.column_norms[j];
      const double pj = std::fabs(params[static_cast<size_t>(j)].value);
      rel[j] = log_coordinate[static_cast<size_t>(j)] ? u[j] : (pj > 0.0 ? u[j] / pj : u[j]);
    }
    const double rmax = rel.cwiseAbs().maxCoeff();
    for (int j = 0; j < P; ++j)
      if (rmax > 0.0 && std::fabs(rel[j]) > options.participation * rmax) idx.push_back(j);
    const double umax = rmax;
    u = rel;
    std::ostringstream dir;
    dir.precision(3);
    for (int j : idx)
      dir << (u[j] >= 0 ? " +" : " -") << std::fabs(u[j]) / umax << " "
          << Coordinate(name(j), log_coordinate[static_cast<size_t>(j)]);
    if (idx.empty()) continue;  // a zero column, reported above
    for (int j : idx) identifiable[static_cast<size_t>(j)] = false;
    std::ostringstream msg;
    msg.precision(2);
    msg << "the Jacobian is rank-deficient (singular value ratio " << a.singular_values[i] / smax
        << "): moving " << JoinNames(involved_names(idx)) << " together along" << dir.str()
        << " leaves every residual unchanged, so the data determine only combinations across "
           "this direction; no standard errors are given for them";
    report->identifiability.push_back({"rank_deficient", involved_names(idx), msg.str(), remedy(idx)});
  }

  // Covariance of θ, the pseudo-inverse (null directions are reported, not inverted), scaled
  // by the residual variance.
  Eigen::MatrixXd C;
  const bool have_cov = PseudoInverseOfNormalMatrix(J, options.rank_tolerance * options.rank_tolerance, &C);
  if (!have_cov) {
    for (int j = 0; j < P; ++j) identifiable[static_cast<size_t>(j)] = false;
    report->notes.push_back("the covariance could not be computed (a zero or non-finite Jacobian); "
                            "no standard errors are reported");
  }
  if (have_cov) C *= s2;
  for (int j = 0; j < P; ++j) {
    FitParameter& p = params[static_cast<size_t>(j)];
    p.identifiable = identifiable[static_cast<size_t>(j)];
    p.std_error.reset();
    if (!p.identifiable) continue;
    const double dp = log_coordinate[static_cast<size_t>(j)] ? std::fabs(p.value) : 1.0;
    p.std_error = dp * std::sqrt(std::max(C(j, j), 0.0));
  }
  for (int j = 0; j < P; ++j)
    for (int k = 0; k < P; ++k)
      if (identifiable[static_cast<size_t>(j)] && identifiable[static_cast<size_t>(k)])
        report->correlation(j, k) = C(j, k) / std::sqrt(C(j, j) * C(k, k));

  // Directions of the scaled Fisher information (weakest first) and their warnings.
  int null_directions = 0;
  for (int i = 0; i < P; ++i) null_directions += a.singular_values[i] < options.rank_tolerance * smax;
  std::vector<double> scale(static_cast<size_t>(P), 0.0);
  std::vector<std::string> names;
  for (int j = 0; j < P; ++j) {
    names.push_back(name(j));
    if (log_coordinate[static_cast<size_t>(j)]) continue;
    const double pj = std::fabs(params[static_cast<size_t>(j)].value);
    scale[static_cast<size_t>(j)] =
        static_cast<size_t>(j) < linear_scale.size() && linear_scale[static_cast<size_t>(j)] > 0.0
            ? linear_scale[static_cast<size_t>(j)]
            : (pj > 0.0 ? pj : 1.0);
  }
  if (std::isfinite(s2)) {
    report->directions = AnalyseDirections(J, names, log_coordinate, scale, s2, null_directions, options);
    const std::vector<std::string> single_poor = [&] {
      std::vector<std::string> n;  // parameters warned poorly_determined below
      for (const FitParameter& p : params)
        if (p.std_error && *p.std_error > options.poorly_determined * std::fabs(p.value)) n.push_back(p.name);
      return n;
    }();
    for (const FitDirection& d : report->directions->directions) {
      if (!d.poorly_determined || !d.std_error || !d.combination_std_error) continue;  // null: rank_deficient
      std::vector<int> idx;
      for (int j = 0; j < P; ++j)
        if (d.exponents[static_cast<size_t>(j)] != 0.0) idx.push_back(j);
      if (idx.size() == 1 && std::count(single_poor.begin(), single_poor.end(), name(idx[0])))
        continue;  // the same statement as its poorly_determined warning
      std::ostringstream msg, dir;
      dir.precision(2);
      dir << std::fixed;
      for (int j = 0; j < P; ++j) {
        const double v = d.components[static_cast<size_t>(j)];
        if (std::fabs(v) < 0.005) continue;
        dir << (v >= 0 ? " +" : " -") << std::fabs(v) << " "
            << (log_coordinate[static_cast<size_t>(j)] ? "log " + name(j) : name(j) + "/scale");
      }
      msg.precision(2);
      msg << (idx.size() > 1 ? JoinNames(involved_names(idx)) + " are fixed only together: the combination "
                             : "the parameter ")
          << d.combination << " has a relative standard error of " << 100.0 * *d.combination_std_error
          << " % (the unit direction" << dir.str() << " has " << 100.0 * *d.std_error << " %, above "
          << 100.0 * options.poor_direction << " %), while the combinations across it are better determined";
      report->identifiability.push_back({"poor_direction", involved_names(idx), msg.str(), remedy(idx)});
    }
  }
  for (int j = 0; j < P; ++j) {
    const FitParameter& p = params[static_cast<size_t>(j)];
    if (!p.std_error || !(*p.std_error > options.poorly_determined * std::fabs(p.value))) continue;
    std::ostringstream msg;
    msg.precision(3);
    msg << p.name << " is poorly determined: relative standard error "
        << 100.0 * *p.std_error / std::fabs(p.value) << " %";
    report->identifiability.push_back({"poorly_determined", {p.name}, msg.str(), remedy({j})});
  }
}

}  // namespace maglev::identify
