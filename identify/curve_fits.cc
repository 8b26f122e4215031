// The curve fits' Ceres problems: one autodiff residual per data point.
#include "identify/curve_fits.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "common/errors.h"
#include "identify/solver_options.h"
#include "identify/uncertainty.h"

namespace maglev::identify {
namespace {

// ---- residuals ------------------------------------------------------------------------

// Eq 12 with θ = log(α1, α2, β1, β2); residual (M_fit − M)/M.
struct ExponentialResidual {
  double z, m;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    using std::exp;
    const T fit = exp(theta[0] - exp(theta[2]) * z) + exp(theta[1] - exp(theta[3]) * z);
    r[0] = (fit - m) / m;
    return true;
  }
};

// Eq 50 with θ = (γ, δ); residual (γ z + δ − V)/scale.
struct LineResidual {
  double z, v, scale;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    r[0] = (theta[0] * z + theta[1] - v) / scale;
    return true;
  }
};

// Eq 5 of seed 003 with θ = log(L_inf, k1, k2); residual (L_fit − L)/scale.
struct GapResidual {
  double x, l, scale;
  template <typename T>
  bool operator()(const T* theta, T* r) const {
    using std::exp;
    r[0] = (exp(theta[0]) + exp(theta[1]) / (x + exp(theta[2])) - l) / scale;
    return true;
  }
};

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
                                  const std::string& unit, const std::vector<double>& fit) {
  ChannelStatistics s;
  s.source = c.source;
  s.channel = channel;
  s.unit = unit;
  s.samples = c.y.size();
  s.sigma = NAN;  // curves carry no noise level; the residual variance stands in for it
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

}  // namespace

std::string CurveFitOptions::Validate() const {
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

  ceres::Problem problem;
  for (size_t k = 0; k < curve.x.size(); ++k)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ExponentialResidual, 1, 4>(
            new ExponentialResidual{curve.x[k], curve.y[k]}),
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
  r.channels.push_back(CurveStatistics(curve, "M", "H", fit));
  r.derived.push_back({"max_relative_deviation", "1", max_rel, std::nullopt});
  r.notes.push_back("residuals are relative, (M_fit - M)/M; standard errors are scaled by their variance");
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
  double scale = 0.0;
  for (double v : heights.y) scale += v * v;
  scale = std::sqrt(scale / static_cast<double>(heights.y.size()));

  ceres::Problem problem;
  for (size_t k = 0; k < heights.x.size(); ++k)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(
                                 new LineResidual{heights.x[k], heights.y[k], scale}),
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
  r.channels.push_back(CurveStatistics(heights, "V_rms", "V", fit));
  r.derived.push_back({"relative_l2_error_percent", "%", 100.0 * std::sqrt(num / den), std::nullopt});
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
  double scale = 0.0;
  for (double l : curve.y) scale += l * l;
  scale = std::sqrt(scale / static_cast<double>(curve.y.size()));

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

  ceres::Problem problem;
  for (size_t k = 0; k < curve.x.size(); ++k)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GapResidual, 1, 3>(
                                 new GapResidual{curve.x[k], curve.y[k], scale}),
                             nullptr, theta.data());
  const ceres::Solver::Summary summary = Minimise(&problem, options, "the inductance-gap fit");
  const Spec spec{{"L_inf", "k1", "k2"}, {"H", "H m", "m"}, {true, true, true}};
  FitReport r = Describe(&problem, theta, start, spec, summary, [](const std::vector<int>&) {
    return std::string("measure L over a wider range of gaps, including small ones");
  });
  const double L_inf = r.parameters[0].value, k1 = r.parameters[1].value, k2 = r.parameters[2].value;
  std::vector<double> fit(curve.x.size());
  for (size_t k = 0; k < fit.size(); ++k) fit[k] = L_inf + k1 / (curve.x[k] + k2);
  r.channels.push_back(CurveStatistics(curve, "L", "H", fit));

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
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace maglev::identify
