// Calibration audit of the curve fits (bench/README.md, "Calibration"): for each fit, each
// noise in the data (relative, absolute) and each noise model of the fit (correct and
// mis-specified, σ estimated; correct with σ given), N seeded experiments from a known truth.
// Prints a Markdown table: σ_emp/σ̂ per quantity (σ_emp the scatter of the estimates, σ̂ the rms
// of the reported standard errors; 1 when calibrated) and the coverage of the reported 95 %
// interval, with the normal-quantile coverage beside it for σ estimated, and the 99.9 % bounds
// for that N (χ² or F for the ratio, binomial for the coverage; as in
// tests/identify/curve_fits_calibration_test.cc).
//   curve_fits_calibration [N]   (default 2000)
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "identify/curve_fits.h"

using maglev::FitReport;
using maglev::identify::CurveData;
using maglev::identify::CurveFitOptions;
using maglev::identify::NoiseModel;
using maglev::identify::NoiseModelName;

namespace {

struct Truth {
  std::string name;
  double value;
};

// A curve y(x) with its truth: makes the noise-free curve and fits one.
struct Problem {
  std::string fit;
  std::vector<double> x, y;
  std::vector<Truth> truths;
  double sigma_relative, sigma_absolute;  // noise levels of the two data cases
  std::function<FitReport(const CurveData&, const CurveFitOptions&)> run;
};

std::vector<Problem> Problems() {
  std::vector<Problem> out;
  {  // eq 12, Table 1 of seed 000, 61 points over [0, 0.3] m
    Problem p{"exponential", {}, {}, {{"alpha1", 464e-6}, {"alpha2", 88e-6}, {"beta1", 4.77562}, {"beta2", 22.74612}},
              0.005, 1e-6, [](const CurveData& c, const CurveFitOptions& o) { return maglev::identify::FitExponentialMz(c, o); }};
    for (int k = 0; k <= 60; ++k) {
      p.x.push_back(0.005 * k);
      p.y.push_back(464e-6 * std::exp(-4.77562 * p.x.back()) + 88e-6 * std::exp(-22.74612 * p.x.back()));
    }
    out.push_back(p);
  }
  {  // eq 50, §5.2 of seed 000: 10 heights, 4.3 V or 3 %
    Problem p{"semi-empirical", {}, {}, {{"gamma", 1377.91}, {"delta", 41.04}}, 0.03, 4.3,
              [](const CurveData& c, const CurveFitOptions& o) { return maglev::identify::FitSemiEmpirical(c, o); }};
    for (int k = 0; k < 10; ++k) {
      p.x.push_back((120.0 + 60.0 * k / 9.0 - 41.04) / 1377.91);
      p.y.push_back(1377.91 * p.x.back() + 41.04);
    }
    out.push_back(p);
  }
  {  // eq 5 of seed 003, Table I: 25 gaps over 0.4–3.2 mm; L_e, K_x, K_2x at 1.4 mm
    const double L_inf = 5.975e-3, k1 = 3.04175e-5, k2 = 0.9e-3, x_e = 1.4e-3, u = x_e + k2;
    Problem p{"inductance-gap", {}, {},
              {{"L_inf", L_inf}, {"k1", k1}, {"k2", k2}, {"L_e", L_inf + k1 / u}, {"K_x", -k1 / (u * u)},
               {"K_2x", 2.0 * k1 / (u * u * u)}},
              1e-3, 2e-5,
              [x_e](const CurveData& c, const CurveFitOptions& o) { return maglev::identify::FitInductanceGap(c, x_e, o); }};
    for (int k = 0; k < 25; ++k) {
      p.x.push_back(0.4e-3 + 2.8e-3 * k / 24.0);
      p.y.push_back(L_inf + k1 / (p.x.back() + k2));
    }
    out.push_back(p);
  }
  return out;
}

double Value(const FitReport& r, const std::string& name, double* se) {
  for (const maglev::FitParameter& p : r.parameters)
    if (p.name == name) return *se = p.std_error.value_or(NAN), p.value;
  const maglev::DerivedQuantity& d = r.Derived(name);
  *se = d.std_error.value_or(NAN);
  return d.value;
}

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

// One row: `n` experiments of `p` with data noise `data`, fitted with `model` (σ given or not).
void Row(const Problem& p, NoiseModel data, NoiseModel model, bool given, int n) {
  const double sigma = data == NoiseModel::kRelative ? p.sigma_relative : p.sigma_absolute;
  CurveFitOptions o;
  o.noise_model = model;
  if (given) o.sigma = sigma;
  const size_t Q = p.truths.size();
  std::vector<std::vector<double>> est(Q), var(Q);
  std::vector<int> cov(Q, 0), cov_normal(Q, 0);
  int failed = 0;
  double dof = 0.0;
  for (int k = 0; k < n; ++k) {
    std::mt19937_64 rng(1000 + static_cast<uint64_t>(k));
    std::normal_distribution<double> e(0.0, 1.0);
    CurveData c;
    c.source = p.fit;
    c.x = p.x;
    for (double y : p.y) c.y.push_back(data == NoiseModel::kRelative ? y * (1.0 + sigma * e(rng)) : y + sigma * e(rng));
    FitReport r;
    try {
      r = p.run(c, o);
    } catch (const std::exception&) {
      ++failed;  // counted and shown; the statistics are over the fits that converged
      continue;
    }
    dof = r.intervals->dof;
    for (size_t q = 0; q < Q; ++q) {
      double se = NAN;
      const double v = Value(r, p.truths[q].name, &se);
      const double t = p.truths[q].value;
      est[q].push_back(v);
      var[q].push_back(se * se);
      cov[q] += std::fabs(v - t) <= r.intervals->quantile * se;
      cov_normal[q] += std::fabs(v - t) <= 1.959963984540054 * se;
    }
  }
  const double N = static_cast<double>(n - failed);
  double lo = 0, hi = 0;
  if (given) {
    const boost::math::chi_squared chi(N - 1.0);
    lo = std::sqrt(boost::math::quantile(chi, 0.0005) / (N - 1.0));
    hi = std::sqrt(boost::math::quantile(boost::math::complement(chi, 0.0005)) / (N - 1.0));
  } else {
    const boost::math::fisher_f f(N - 1.0, N * dof);
    lo = std::sqrt(boost::math::quantile(f, 0.0005));
    hi = std::sqrt(boost::math::quantile(boost::math::complement(f, 0.0005)));
  }
  const boost::math::binomial bin(N, 0.95);
  const double c_lo = boost::math::quantile(bin, 0.0005) / N, c_hi = boost::math::quantile(boost::math::complement(bin, 0.0005)) / N;
  std::ostringstream ratios, coverage;
  for (size_t q = 0; q < Q; ++q) {
    double mean = 0, v = 0, s2 = 0;
    for (double x : est[q]) mean += x / N;
    for (double x : est[q]) v += (x - mean) * (x - mean) / (N - 1.0);
    for (double x : var[q]) s2 += x / N;
    const double ratio = std::sqrt(v / s2);
    const double c = cov[q] / N;
    const bool bad_ratio = ratio < lo || ratio > hi, bad_cov = c < c_lo || c > c_hi;
    ratios << (q ? ", " : "") << p.truths[q].name << " " << (bad_ratio ? "**" : "") << Fixed(ratio, 2) << (bad_ratio ? "**" : "");
    coverage << (q ? ", " : "") << p.truths[q].name << " " << (bad_cov ? "**" : "") << Fixed(100 * c, 1) << (bad_cov ? "**" : "");
    if (!given) coverage << " (" << Fixed(100.0 * cov_normal[q] / N, 1) << ")";
  }
  const bool correct = data == model;
  std::ostringstream sig;
  if (!given) sig << "estimated";
  else if (data == NoiseModel::kRelative) sig << "given, " << 100 * sigma << " %";
  else sig << "given, " << sigma;
  std::cout << "| " << p.fit << " | " << NoiseModelName(data) << " | " << NoiseModelName(model)
            << (correct ? "" : " (mis-specified)") << " | " << sig.str() << " | " << n - failed;
  if (failed) std::cout << " (" << failed << " failed)";
  std::cout << " | " << dof << " | " << ratios.str() << " [" << Fixed(lo, 2) << ", " << Fixed(hi, 2) << "] | "
            << coverage.str() << " [" << Fixed(100 * c_lo, 1) << ", " << Fixed(100 * c_hi, 1) << "] |\n";
  std::cout.flush();
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 2000;
  if (n < 10) {
    std::cerr << "usage: curve_fits_calibration [N >= 10]\n";
    return 2;
  }
  std::cout << "| fit | data noise | fit noise model | sigma | N | nu | sigma_emp/sigma_hat [99.9 % bounds] | "
               "coverage of the 95 % interval, % (normal quantile) [99.9 % bounds] |\n"
               "|---|---|---|---|---|---|---|---|\n";
  for (const Problem& p : Problems())
    for (NoiseModel data : {NoiseModel::kRelative, NoiseModel::kAbsolute}) {
      for (NoiseModel model : {NoiseModel::kRelative, NoiseModel::kAbsolute}) Row(p, data, model, false, n);
      Row(p, data, data, true, n);
    }
  return 0;
}
