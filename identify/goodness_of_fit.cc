#include "identify/goodness_of_fit.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace maglev::identify {
namespace {

double UpperTail(double x, double dof) {
  if (!(dof > 0.0)) return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), std::max(x, 0.0)));
}

// Autocorrelation of the demeaned `x` at lags 0..K (normalised by lag 0).
std::vector<double> Autocorrelation(const std::vector<double>& x, int K) {
  const size_t n = x.size();
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> c(static_cast<size_t>(K) + 1, 0.0);
  for (int k = 0; k <= K; ++k)
    for (size_t i = static_cast<size_t>(k); i < n; ++i) c[static_cast<size_t>(k)] += (x[i] - mean) * (x[i - static_cast<size_t>(k)] - mean);
  const double c0 = c[0];
  for (double& v : c) v = c0 > 0.0 ? v / c0 : 0.0;
  return c;
}

}  // namespace

ChannelGoodness AssessChannelFit(const std::vector<double>& residuals,
                                 const std::vector<double>& input, double parameter_share,
                                 bool sigma_estimated, double alpha) {
  ChannelGoodness g;
  g.alpha = alpha;
  const size_t n = residuals.size();
  const double N = static_cast<double>(n);
  g.dof = std::max(N - parameter_share, 1.0);
  std::vector<std::string> rejected;
  double chi2 = 0.0;
  for (double r : residuals) chi2 += r * r;
  if (!sigma_estimated) {
    g.chi2_p_value = UpperTail(chi2, g.dof);
    if (*g.chi2_p_value < alpha) {
      std::ostringstream os;
      os.precision(4);
      os << "chi2/dof = " << chi2 / g.dof << " (p = " << *g.chi2_p_value << ")";
      rejected.push_back(os.str());
    }
  } else {
    g.noise_ratio = std::sqrt(chi2 / g.dof);
    const double z = boost::math::quantile(boost::math::complement(boost::math::normal(), alpha));
    g.noise_ratio_limit = std::sqrt(1.0 + z * std::sqrt((2.0 + 5.26) / N));
    if (*g.noise_ratio > *g.noise_ratio_limit) {
      std::ostringstream os;
      os.precision(4);
      os << "rms residual / estimated noise = " << *g.noise_ratio << " (above " << *g.noise_ratio_limit << ")";
      rejected.push_back(os.str());
    }
  }

  g.lags = static_cast<int>(std::min<size_t>(20, n / 10));
  if (g.lags >= 1) {
    const std::vector<double> r = Autocorrelation(residuals, g.lags);
    g.band = 2.576 / std::sqrt(N);
    double q = 0.0;
    for (int k = 1; k <= g.lags; ++k) {
      const double rk = r[static_cast<size_t>(k)];
      g.autocorrelation.push_back(rk);
      g.max_autocorrelation = std::max(g.max_autocorrelation, std::fabs(rk));
      g.lags_outside_band += std::fabs(rk) > g.band;
      q += rk * rk / (N - k);
    }
    q *= N * (N + 2.0);
    g.whiteness_p = UpperTail(q, g.lags);
    if (g.whiteness_p < alpha) {
      std::ostringstream os;
      os.precision(3);
      os << "the residuals are not white: " << g.lags_outside_band << " of the first " << g.lags
         << " autocorrelations outside the 99 % band, max " << g.max_autocorrelation
         << " (Ljung-Box p = " << g.whiteness_p << ")";
      rejected.push_back(os.str());
    }
  }

  if (!input.empty() && g.lags >= 1) {
    const int K = g.lags;
    double mr = 0.0, mu = 0.0;
    for (size_t i = 0; i < n; ++i) {
      mr += residuals[i];
      mu += input[i];
    }
    mr /= N;
    mu /= N;
    double srr = 0.0, suu = 0.0;
    for (size_t i = 0; i < n; ++i) {
      srr += (residuals[i] - mr) * (residuals[i] - mr);
      suu += (input[i] - mu) * (input[i] - mu);
    }
    if (srr > 0.0 && suu > 0.0) {
      Eigen::VectorXd c(K + 1);
      for (int k = 0; k <= K; ++k) {
        double s = 0.0;
        for (size_t i = static_cast<size_t>(k); i < n; ++i) s += (residuals[i] - mr) * (input[i - static_cast<size_t>(k)] - mu);
        c(k) = s / std::sqrt(srr * suu);
      }
      g.input_max_correlation = c.cwiseAbs().maxCoeff();
      // Cov(c_a, c_b) = R(a, b)/N for white residuals, with the input's lagged products over
      // the same rows as the c's: R(a, b) = Σ_{i >= max(a,b)} ũ_{i−a} ũ_{i−b} / Σ ũ². (The
      // Toeplitz matrix of the autocorrelation differs at the window's ends and adds spurious
      // directions that make the test conservative: 2.7 % of p < 0.1 in 300 replicates.)
      Eigen::MatrixXd R(K + 1, K + 1);
      for (int a = 0; a <= K; ++a)
        for (int b = a; b <= K; ++b) {
          double sum = 0.0;
          for (size_t i = static_cast<size_t>(b); i < n; ++i)
            sum += (input[i - static_cast<size_t>(a)] - mu) * (input[i - static_cast<size_t>(b)] - mu);
          R(a, b) = R(b, a) = sum / suu;
        }
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(R);
      const double largest = eig.eigenvalues().maxCoeff();
      double t = 0.0;
      int rank = 0;
      for (int i = 0; i <= K; ++i) {
        const double lambda = eig.eigenvalues()(i);
        if (!(lambda > 1e-3 * largest)) continue;  // well-conditioned directions only
        const double proj = eig.eigenvectors().col(i).dot(c);
        t += proj * proj / lambda;
        ++rank;
      }
      g.input_p = UpperTail(N * t, rank);
      if (*g.input_p < alpha) {
        std::ostringstream os;
        os.precision(3);
        os << "the residuals follow the input: max cross-correlation " << *g.input_max_correlation
           << " (p = " << *g.input_p << ")";
        rejected.push_back(os.str());
      }
    }
  }
  g.misfit = !rejected.empty();
  for (const std::string& why : rejected) g.reason += (g.reason.empty() ? "" : "; ") + why;
  return g;
}

}  // namespace maglev::identify
