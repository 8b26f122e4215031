// The curve fits' Ceres problems: one autodiff residual per data point.
#include "identify/curve_fits.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "common/errors.h"
#include "identify/goodness_of_fit.h"
#include "identify/solver_options.h"
#include "identify/uncertainty.h"

namespace maglev::identify {
namespace {

// ---- residuals ------------------------------------------------------------------------

// Every residual is (fit − y)/w with the point's weight w (Weights below).

// Eq 12 with θ = log(α1, α2, β1, β2).
struct ExponentialResidual {
  double z, m, w;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    using std::exp;
    const T fit = exp(theta[0] - exp(theta[2]) * z) + exp(theta[1] - exp(theta[3]) * z);
    r[0] = (fit - m) / w;
    return true;
  }
};

// Eq 50 with θ = (γ, δ).
struct LineResidual {
  double z, v, w;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    r[0] = (theta[0] * z + theta[1] - v) / w;
    return true;
  }
};

// Eq 5 of seed 003 with θ = log(L_inf, k1, k2).
struct GapResidual {
  double x, l, w;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    using std::exp;
    r[0] = (exp(theta[0]) + exp(theta[1]) / (x + exp(theta[2])) - l) / w;
    return true;
  }
};

// ---- noise model ----------------------------------------------------------------------

struct Noise {
  NoiseModel model = NoiseModel::kAbsolute;
  std::optional<double> sigma;
  bool is_default = true;  // the fit's own weighting, σ estimated
};

Noise ResolveNoise(const CurveFitOptions& o, NoiseModel fit_default) {
  Noise n;
  n.model = o.noise_model.value_or(fit_default);
  n.sigma = o.sigma;
  n.is_default = n.model == fit_default && !o.sigma;
  return n;
}

// w_k: relative |y_k|, absolute rms(y) (residuals of O(1) for the tolerances), each times σ
// when σ is given, so that the residuals are then standardised, r_k ~ N(0, 1).
std::vector<double> Weights(const CurveData& c, const Noise& n) {
  std::vector<double> w(c.y.size());
  double scale = 1.0;
  if (n.model == NoiseModel::kAbsolute && !n.sigma) {
    scale = 0.0;
    for (double v : c.y) scale += v * v;
    scale = std::sqrt(scale / static_cast<double>(c.y.size()));
  }
  for (size_t k = 0; k < w.size(); ++k) {
    w[k] = n.model == NoiseModel::kRelative ? std::fabs(c.y[k]) : scale;
    if (n.sigma) w[k] *= *n.sigma;
  }
  return w;
}

// ---- shared solve and report ----------------------------------------------------------

struct Spec {
  std::vector<std::string> names, units;
  std::vector<bool> log;  // θ_j = log p_j
};

double Physical(const Spec& s, const std::vector<double>& theta, size_t j) {
  return s.log[j] ? std::exp(theta[j]) : theta[j];
}

ceres::Solver::Summary Minimise(ceres::Problem* problem, const CurveFitOptions& o,
                                const std::string& what) {
  const ceres::Solver::Options so = DenseLevenbergMarquardt(
      o.max_iterations, o.function_tolerance, o.parameter_tolerance, o.gradient_tolerance);
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  if (summary.termination_type != ceres::CONVERGENCE)
    throw SolverError(what + " did not converge after " +
                      std::to_string(summary.iterations.size()) + " iterations: " +
                      summary.message);
  return summary;
}

FitReport Describe(ceres::Problem* problem, std::vector<double>& theta,
                   const std::vector<double>& start, const Spec& spec,
                   const ceres::Solver::Summary& summary, const RemedyFn& remedy) {
  FitReport r;
  r.converged = true;
  r.termination = "CONVERGENCE";
  r.message = summary.message;
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  for (size_t j = 0; j < theta.size(); ++j)
    r.parameters.push_back({spec.names[j], spec.units[j], Physical(spec, theta, j),
                            spec.log[j] ? std::exp(start[j]) : start[j], std::nullopt, false,
                            true, ""});
  ComputeUncertainty(problem, theta.data(), spec.log, remedy, UncertaintyOptions{}, &r);
  return r;
}

void RequirePoints(const CurveData& c, size_t min_points, size_t num_parameters) {
  if (c.x.size() != c.y.size()) throw std::logic_error("curve columns differ in length");
  if (c.x.size() < min_points) {
    std::ostringstream os;
    os << c.source << ": " << c.x.size() << " points are too few to fit " << num_parameters
       << " parameters with an uncertainty (need at least " << min_points << ")";
    throw InputError(os.str());
  }
  for (size_t k = 0; k < c.x.size(); ++k) {
    if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k])) {
      std::ostringstream os;
      os << c.source;
      if (k < c.lines.size()) os << ":" << c.lines[k];
      os << ": value is not finite";
      throw InputError(os.str());
    }
  }
}

std::string PointWhere(const CurveData& c, size_t k) {
  return c.source + (k < c.lines.size() ? ":" + std::to_string(c.lines[k]) : std::string());
}

// Least-squares line y = a + b x; returns false if x has no spread.
bool FitLine(const std::vector<double>& x, const std::vector<double>& y, double* a, double* b) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return false;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) return false;
  *b = sxy / sxx;
  *a = my - *b * mx;
  return true;
}

ChannelStatistics CurveStatistics(const CurveData& c, const std::string& channel,
                                  const std::string& unit, const std::vector<double>& fit,
                                  const Noise& noise) {
  ChannelStatistics s;
  s.source = c.source;
  s.channel = channel;
  s.unit = unit;
  s.samples = c.y.size();
  // σ in y's unit when given for absolute noise; otherwise none (relative noise has one per
  // point, and an estimated σ is the residual variance, reported as such).
  s.sigma = noise.sigma && noise.model == NoiseModel::kAbsolute ? *noise.sigma : NAN;
  double sse = 0.0, sy = 0.0;
  for (size_t k = 0; k < c.y.size(); ++k) {
    sse += (fit[k] - c.y[k]) * (fit[k] - c.y[k]);
    sy += c.y[k] * c.y[k];
  }
  s.rms_residual = std::sqrt(sse / static_cast<double>(c.y.size()));
  s.chi2_per_sample = NAN;
  s.relative_l2 = std::sqrt(sse / sy);
  return s;
}

// With σ given the residuals are standardised and the covariance of θ is (JᵀJ)⁻¹ itself, not
// s² (JᵀJ)⁻¹ as ComputeUncertainty scales it: the standard errors are recomputed from the
// pseudo-inverse over the directions it kept (the identifiable parameters); correlations are
// unchanged. Adds the χ² test of the residuals (sorted by x) against χ²(ν).
void UseGivenSigma(ceres::Problem* problem, double* theta, const Spec& spec, const CurveData& c,
                   const std::vector<double>& fit, const std::vector<double>& w, FitReport* r) {
  const size_t P = spec.names.size();
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = {theta};
  double cost = 0.0;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(eval, &cost, nullptr, nullptr, &crs))
    throw SolverError("the curve model could not be evaluated at the optimum");
  std::vector<int> keep;  // identifiable parameters
  for (size_t j = 0; j < P; ++j)
    if (r->parameters[j].identifiable && r->parameters[j].std_error) keep.push_back(static_cast<int>(j));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, static_cast<Eigen::Index>(keep.size()));
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[static_cast<size_t>(row)]; k < crs.rows[static_cast<size_t>(row) + 1]; ++k)
      for (size_t q = 0; q < keep.size(); ++q)
        if (crs.cols[static_cast<size_t>(k)] == keep[q])
          J(row, static_cast<Eigen::Index>(q)) = crs.values[static_cast<size_t>(k)];
  if (!keep.empty()) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    const Eigen::VectorXd& sv = svd.singularValues();
    if (!(sv[sv.size() - 1] > 0.0))
      throw SolverError("the curve fit's Jacobian lost rank at the optimum; no standard errors");
    const Eigen::MatrixXd V = svd.matrixV();
    const Eigen::MatrixXd C = V * sv.cwiseInverse().cwiseAbs2().asDiagonal() * V.transpose();
    for (size_t q = 0; q < keep.size(); ++q) {
      FitParameter& p = r->parameters[static_cast<size_t>(keep[q])];
      const double dp = spec.log[static_cast<size_t>(keep[q])] ? std::fabs(p.value) : 1.0;
      p.std_error = dp * std::sqrt(C(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q)));
    }
  }
  std::vector<size_t> order(c.x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return c.x[a] < c.x[b]; });
  std::vector<double> res;
  for (size_t k : order) res.push_back((fit[k] - c.y[k]) / w[k]);
  ChannelStatistics& ch = r->channels.back();
  ch.goodness = AssessChannelFit(res, {}, static_cast<double>(P), false);
  double chi2 = 0.0;
  for (double v : res) chi2 += v * v;
  ch.chi2_per_sample = chi2 / static_cast<double>(res.size());
}

// The intervals block: value ± q σ_p for every parameter and derived quantity with a standard
// error; q from Student's t with ν = N − P when σ is estimated, the normal law when given.
void AddIntervals(const Noise& n, const CurveFitOptions& o, size_t num_parameters, FitReport* r) {
  FitIntervals iv;
  iv.noise_model = NoiseModelName(n.model);
  iv.sigma = n.sigma;
  const size_t N = r->channels.back().samples;
  iv.dof = static_cast<double>(N - num_parameters);
  iv.level = o.level;
  const double tail = 0.5 * (1.0 - o.level);
  if (n.sigma) {
    iv.distribution = "normal";
    iv.quantile = boost::math::quantile(boost::math::complement(boost::math::normal(), tail));
    const ChannelGoodness& g = *r->channels.back().goodness;
    iv.chi2 = r->channels.back().chi2_per_sample * static_cast<double>(N);
    iv.chi2_per_dof = *iv.chi2 / iv.dof;
    iv.chi2_p_value = g.chi2_p_value;
  } else {
    iv.distribution = "student_t";
    iv.quantile = boost::math::quantile(boost::math::complement(boost::math::students_t(iv.dof), tail));
  }
  for (const FitParameter& p : r->parameters)
    if (p.std_error) iv.intervals.push_back({p.name, p.value - iv.quantile * *p.std_error, p.value + iv.quantile * *p.std_error});
  for (const DerivedQuantity& d : r->derived)
    if (d.std_error) iv.intervals.push_back({d.name, d.value - iv.quantile * *d.std_error, d.value + iv.quantile * *d.std_error});
  r->intervals = iv;
}

// How the residuals were weighted, for the report (none for a fit's own default).
void NoteNoise(const Noise& n, const std::string& y, FitReport* r) {
  if (n.is_default) return;
  std::ostringstream os;
  os.precision(6);
  if (n.model == NoiseModel::kRelative) os << "residuals are relative, (" << y << "_fit - " << y << ")/" << y;
  else os << "residuals are absolute, " << y << "_fit - " << y;
  if (n.sigma)
    os << "; standard errors from the given sigma = " << *n.sigma
       << (n.model == NoiseModel::kRelative ? " (fraction of |" + y + "|)" : std::string());
  else os << "; standard errors are scaled by the residual variance";
  r->notes.push_back(os.str());
}

}  // namespace

const char* NoiseModelName(NoiseModel m) { return m == NoiseModel::kRelative ? "relative" : "absolute"; }

std::string CurveFitOptions::Validate() const {
  if (sigma && !(std::isfinite(*sigma) && *sigma > 0.0)) return "sigma must be a finite number > 0";
  if (!(level > 0.0 && level < 1.0)) return "level must lie in (0, 1)";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(function_tolerance > 0.0) || !(parameter_tolerance > 0.0) || !(gradient_tolerance > 0.0))
    return "tolerances must be > 0";
  return "";
}

FitReport FitExponentialMz(const CurveData& curve, const CurveFitOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  RequirePoints(curve, 6, 4);
  for (size_t k = 0; k < curve.y.size(); ++k)
    if (!(curve.y[k] > 0.0)) throw InputError(PointWhere(curve, k) + ": M must be > 0");
  const auto t0 = std::chrono::steady_clock::now();

  // Start by peeling: the upper half of the z range is dominated by the slow exponential
  // (log M linear in z gives α1, β1); what it leaves on the lower half gives α2, β2.
  std::vector<size_t> order(curve.x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return curve.x[a] < curve.x[b]; });
  std::vector<double> zs, logm;
  for (size_t k = order.size() / 2; k < order.size(); ++k) {
    zs.push_back(curve.x[order[k]]);
    logm.push_back(std::log(curve.y[order[k]]));
  }
  double a = 0.0, b = 0.0;
  if (!FitLine(zs, logm, &a, &b) || !(b < 0.0))
    throw InputError(curve.source + ": M(z) does not decrease with z; eq 12 cannot describe it");
  double alpha1 = std::exp(a), beta1 = -b;
  zs.clear();
  logm.clear();
  for (size_t k = 0; k < order.size() / 2; ++k) {
    const size_t i = order[k];
    const double rest = curve.y[i] - alpha1 * std::exp(-beta1 * curve.x[i]);
    if (rest > 0.0) {
      zs.push_back(curve.x[i]);
      logm.push_back(std::log(rest));
    }
  }
  double alpha2 = 0.1 * alpha1, beta2 = 4.0 * beta1;  // fallback when nothing is left over
  if (FitLine(zs, logm, &a, &b) && -b > beta1) {
    alpha2 = std::exp(a);
    beta2 = -b;
  }
  std::vector<double> theta = {std::log(alpha1), std::log(alpha2), std::log(beta1), std::log(beta2)};
  const std::vector<double> start = theta;
  const Noise noise = ResolveNoise(options, NoiseModel::kRelative);
  const std::vector<double> w = Weights(curve, noise);

  ceres::Problem problem;
  for (size_t k = 0; k < curve.x.size(); ++k)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ExponentialResidual, 1, 4>(
            new ExponentialResidual{curve.x[k], curve.y[k], w[k]}),
        nullptr, theta.data());
  const ceres::Solver::Summary summary = Minimise(&problem, options, "the exponential M(z) fit");
  if (theta[2] > theta[3]) {  // label the slower exponential 1 (β1 < β2)
    std::swap(theta[0], theta[1]);
    std::swap(theta[2], theta[3]);
  }
  const Spec spec{{"alpha1", "alpha2", "beta1", "beta2"}, {"H", "H", "1/m", "1/m"}, {true, true, true, true}};
  FitReport r = Describe(&problem, theta, start, spec, summary, [&](const std::vector<int>&) {
    return "extend the z range of the curve (both exponentials must be visible), or fit a "
           "single exponential by fixing alpha2 = 0 in the model file";
  });
  std::vector<double> fit(curve.x.size());
  double max_rel = 0.0;
  for (size_t k = 0; k < curve.x.size(); ++k) {
    fit[k] = r.parameters[0].value * std::exp(-r.parameters[2].value * curve.x[k]) +
             r.parameters[1].value * std::exp(-r.parameters[3].value * curve.x[k]);
    max_rel = std::max(max_rel, std::fabs(fit[k] - curve.y[k]) / curve.y[k]);
  }
  r.channels.push_back(CurveStatistics(curve, "M", "H", fit, noise));
  if (noise.sigma) UseGivenSigma(&problem, theta.data(), spec, curve, fit, w, &r);
  r.derived.push_back({"max_relative_deviation", "1", max_rel, std::nullopt});
  if (noise.is_default)
    r.notes.push_back("residuals are relative, (M_fit - M)/M; standard errors are scaled by their variance");
  NoteNoise(noise, "M", &r);
  AddIntervals(noise, options, 4, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

FitReport FitSemiEmpirical(const CurveData& heights, const CurveFitOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  RequirePoints(heights, 3, 2);
  for (size_t k = 0; k < heights.x.size(); ++k) {
    if (!(heights.x[k] > 0.0))
      throw InputError(PointWhere(heights, k) + ": equilibrium height z must be > 0");
    if (!(heights.y[k] > 0.0)) throw InputError(PointWhere(heights, k) + ": V_rms must be > 0");
  }
  const auto t0 = std::chrono::steady_clock::now();
  // Start: the line through the lowest and the highest point.
  const auto [lo, hi] = std::minmax_element(heights.x.begin(), heights.x.end());
  const size_t ilo = static_cast<size_t>(lo - heights.x.begin());
  const size_t ihi = static_cast<size_t>(hi - heights.x.begin());
  if (!(heights.x[ihi] > heights.x[ilo]))
    throw InputError(heights.source + ": all heights are equal; eq 50 needs a spread of z");
  const double g0 = (heights.y[ihi] - heights.y[ilo]) / (heights.x[ihi] - heights.x[ilo]);
  std::vector<double> theta = {g0, heights.y[ilo] - g0 * heights.x[ilo]};
  const std::vector<double> start = theta;
  const Noise noise = ResolveNoise(options, NoiseModel::kAbsolute);
  const std::vector<double> w = Weights(heights, noise);

  ceres::Problem problem;
  for (size_t k = 0; k < heights.x.size(); ++k)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(
                                 new LineResidual{heights.x[k], heights.y[k], w[k]}),
                             nullptr, theta.data());
  const ceres::Solver::Summary summary = Minimise(&problem, options, "the semi-empirical fit");
  const Spec spec{{"gamma", "delta"}, {"V/m", "V"}, {false, false}};
  FitReport r = Describe(&problem, theta, start, spec, summary, [](const std::vector<int>&) {
    return std::string("measure equilibrium heights over a wider range of V_rms");
  });
  if (!(theta[0] > 0.0) || !(theta[1] > 0.0)) {
    std::ostringstream os;
    os << heights.source << ": the fitted line V_rms = " << theta[0] << " z + " << theta[1]
       << " needs gamma > 0 and delta > 0 for the M(z) of eq 52";
    throw InputError(os.str());
  }
  std::vector<double> fit(heights.x.size());
  double num = 0.0, den = 0.0;
  for (size_t k = 0; k < heights.x.size(); ++k) {
    fit[k] = theta[0] * heights.x[k] + theta[1];
    num += (heights.y[k] - fit[k]) * (heights.y[k] - fit[k]);
    den += heights.y[k] * heights.y[k];
  }
  r.channels.push_back(CurveStatistics(heights, "V_rms", "V", fit, noise));
  if (noise.sigma) UseGivenSigma(&problem, theta.data(), spec, heights, fit, w, &r);
  r.derived.push_back({"relative_l2_error_percent", "%", 100.0 * std::sqrt(num / den), std::nullopt});
  NoteNoise(noise, "V_rms", &r);
  AddIntervals(noise, options, 2, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

FitReport FitInductanceGap(const CurveData& curve, double x_e, const CurveFitOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  RequirePoints(curve, 5, 3);
  for (size_t k = 0; k < curve.x.size(); ++k) {
    if (!(curve.x[k] >= 0.0)) throw InputError(PointWhere(curve, k) + ": gap x must be >= 0");
    if (!(curve.y[k] > 0.0)) throw InputError(PointWhere(curve, k) + ": L must be > 0");
  }
  if (!(x_e >= 0.0) || !std::isfinite(x_e)) throw InputError("--x-e must be a gap >= 0");
  const auto t0 = std::chrono::steady_clock::now();

  // Start: for fixed k2 the model is linear in (L_inf, k1); scan k2 on a log grid over
  // 1e-3 to 1e3 times the x span and keep the best admissible (L_inf, k1 > 0) line.
  const auto [xmin, xmax] = std::minmax_element(curve.x.begin(), curve.x.end());
  const double span = *xmax - *xmin;
  if (!(span > 0.0)) throw InputError(curve.source + ": all gaps are equal");
  double best = INFINITY;
  std::vector<double> theta(3, 0.0);
  for (int s = 0; s <= 120; ++s) {
    const double k2 = span * std::pow(10.0, -3.0 + 6.0 * s / 120.0);
    std::vector<double> u(curve.x.size());
    for (size_t k = 0; k < u.size(); ++k) u[k] = 1.0 / (curve.x[k] + k2);
    double l_inf = 0.0, k1 = 0.0;
    if (!FitLine(u, curve.y, &l_inf, &k1) || !(k1 > 0.0) || !(l_inf > 0.0)) continue;
    double sse = 0.0;
    for (size_t k = 0; k < u.size(); ++k) sse += std::pow(l_inf + k1 * u[k] - curve.y[k], 2);
    if (sse < best) {
      best = sse;
      theta = {std::log(l_inf), std::log(k1), std::log(k2)};
    }
  }
  if (!std::isfinite(best))
    throw InputError(curve.source + ": L(x) does not fall with x like L_inf + k1/(x + k2) "
                     "with L_inf, k1, k2 > 0");
  const std::vector<double> start = theta;
  const Noise noise = ResolveNoise(options, NoiseModel::kAbsolute);
  const std::vector<double> w = Weights(curve, noise);

  ceres::Problem problem;
  for (size_t k = 0; k < curve.x.size(); ++k)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GapResidual, 1, 3>(
                                 new GapResidual{curve.x[k], curve.y[k], w[k]}),
                             nullptr, theta.data());
  const ceres::Solver::Summary summary = Minimise(&problem, options, "the inductance-gap fit");
  const Spec spec{{"L_inf", "k1", "k2"}, {"H", "H m", "m"}, {true, true, true}};
  FitReport r = Describe(&problem, theta, start, spec, summary, [](const std::vector<int>&) {
    return std::string("measure L over a wider range of gaps, including small ones");
  });
  const double L_inf = r.parameters[0].value, k1 = r.parameters[1].value, k2 = r.parameters[2].value;
  std::vector<double> fit(curve.x.size());
  for (size_t k = 0; k < fit.size(); ++k) fit[k] = L_inf + k1 / (curve.x[k] + k2);
  r.channels.push_back(CurveStatistics(curve, "L", "H", fit, noise));
  if (noise.sigma) UseGivenSigma(&problem, theta.data(), spec, curve, fit, w, &r);

  // L_e, K_x, K_2x at x_e with standard errors by the delta method: var = gᵀ Σ g with the
  // covariance Σ of (L_inf, k1, k2) rebuilt from the standard errors and correlations.
  const double u = x_e + k2;
  const double values[3] = {L_inf + k1 / u, -k1 / (u * u), 2.0 * k1 / (u * u * u)};
  const double grads[3][3] = {{1.0, 1.0 / u, -k1 / (u * u)},
                              {0.0, -1.0 / (u * u), 2.0 * k1 / (u * u * u)},
                              {0.0, 2.0 / (u * u * u), -6.0 * k1 / (u * u * u * u)}};
  const char* names[3] = {"L_e", "K_x", "K_2x"};
  const char* units[3] = {"H", "H/m", "H/m^2"};
  const bool all_known = r.parameters[0].std_error && r.parameters[1].std_error && r.parameters[2].std_error;
  for (int q = 0; q < 3; ++q) {
    DerivedQuantity d{names[q], units[q], values[q], std::nullopt};
    if (all_known) {
      double var = 0.0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          var += grads[q][a] * grads[q][b] * r.correlation(a, b) *
                 *r.parameters[static_cast<size_t>(a)].std_error *
                 *r.parameters[static_cast<size_t>(b)].std_error;
      d.std_error = std::sqrt(std::max(var, 0.0));
    }
    r.derived.push_back(d);
  }
  r.derived.push_back({"x_e", "m", x_e, std::nullopt});
  NoteNoise(noise, "L", &r);
  AddIntervals(noise, options, 3, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace maglev::identify
