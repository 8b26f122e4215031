#include "results/fit_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace maglev {

const FitParameter& FitReport::Parameter(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return p;
  throw std::out_of_range("no fitted parameter '" + name + "'");
}

std::string FitReport::NonFinite() const {
  auto name = [](const std::string& what, double v) {
    std::ostringstream os;
    os << what << " (" << v << ")";
    return os.str();
  };
  if (!std::isfinite(final_cost)) return name("final cost", final_cost);
  for (const FitParameter& p : parameters)
    if (!std::isfinite(p.value)) return name("parameter " + p.name, p.value);
  for (const DerivedQuantity& d : derived)
    if (!std::isfinite(d.value)) return name("derived quantity " + d.name, d.value);
  for (const ChannelStatistics& c : channels)
    if (!std::isfinite(c.rms_residual))
      return name("rms residual of " + c.source + " " + c.channel, c.rms_residual);
  return "";
}

const DerivedQuantity& FitReport::Derived(const std::string& name) const {
  for (const DerivedQuantity& d : derived)
    if (d.name == name) return d;
  throw std::out_of_range("no derived quantity '" + name + "'");
}

std::string FitReport::Summary() const {
  std::ostringstream os;
  os.precision(6);
  os << "termination: " << termination << " after " << iterations << " iterations (" << message
     << ")\n";
  os << "cost " << initial_cost << " -> " << final_cost << " over " << residuals
     << " residuals; residual variance " << residual_variance << "\n";
  os << "parameters:\n";
  for (const FitParameter& p : parameters) {
    os << "  " << std::left << std::setw(8) << p.name << std::right << std::setw(14) << p.value
       << " " << p.unit;
    if (p.fixed) os << "  (fixed)";
    else if (!p.at_bound.empty()) os << "  (on its " << p.at_bound << " bound: no two-sided interval)";
    else if (!p.identifiable) os << "  +- ? (not identifiable from these data)";
    else if (p.std_error) os << "  +- " << *p.std_error << " (" << std::setprecision(3)
                             << 100.0 * *p.std_error / std::fabs(p.value) << " %)"
                             << std::setprecision(6);
    os << "\n";
  }
  if (directions && !directions->directions.empty()) {
    os << "directions (eigenvectors of the scaled Fisher information, weakest first; relative "
          "standard error of the named combination):\n";
    for (const FitDirection& d : directions->directions) {
      size_t width = 0;  // in characters: the superscripts take several bytes
      for (unsigned char c : d.combination) width += (c & 0xC0) != 0x80;
      os << "  " << d.combination << std::string(width < 30 ? 30 - width : 3, ' ');
      if (d.combination_std_error) os << "  +- " << std::setprecision(3) << 100.0 * *d.combination_std_error << " %";
      else os << "  +- ? (a null direction)";
      if (d.poorly_determined) os << "  POORLY DETERMINED";
      os << std::setprecision(6) << "\n";
    }
  }
  for (const DerivedQuantity& d : derived) {
    os << "  " << std::left << std::setw(8) << d.name << std::right << std::setw(14) << d.value
       << " " << d.unit;
    if (d.std_error) os << "  +- " << *d.std_error;
    os << "  (derived)\n";
  }
  if (intervals) {
    const FitIntervals& iv = *intervals;
    os << std::setprecision(3) << 100.0 * iv.level << " % intervals (" << iv.distribution
       << " quantile " << iv.quantile << ", nu = N - P = " << iv.dof << "; " << iv.noise_model
       << " noise, sigma ";
    if (iv.sigma) os << "given, " << *iv.sigma << (iv.noise_model == "relative" ? " of |y|" : "");
    else os << "estimated from the residual variance";
    os << "):\n" << std::setprecision(6);
    for (const ConfidenceInterval& c : iv.intervals) {
      std::string unit;
      for (const FitParameter& p : parameters) if (p.name == c.name) unit = p.unit;
      for (const DerivedQuantity& d : derived) if (d.name == c.name) unit = d.unit;
      os << "  " << std::left << std::setw(8) << c.name << std::right << "  [" << c.lower << ", "
         << c.upper << "] " << unit << "\n";
    }
    if (iv.chi2)
      os << "  chi2 = " << *iv.chi2 << ", chi2/nu = " << *iv.chi2_per_dof << ", p = "
         << std::setprecision(3) << *iv.chi2_p_value << std::setprecision(6) << "\n";
  }
  if (!channels.empty()) os << "channels:\n";
  for (const ChannelStatistics& c : channels) {
    os << "  " << c.source << " " << c.channel << ": " << c.samples << " samples, rms residual "
       << c.rms_residual << " " << c.unit;
    if (std::isfinite(c.sigma))
      os << ", sigma " << c.sigma << " " << c.unit << (c.sigma_estimated ? " (estimated)" : "")
         << ", chi2/n " << c.chi2_per_sample;
    os << ", relative L2 " << 100.0 * c.relative_l2 << " %";
    if (c.fit_percent) os << ", NRMSE fit " << std::setprecision(4) << *c.fit_percent << " %" << std::setprecision(6);
    os << "\n";
    if (!c.goodness) continue;
    const ChannelGoodness& g = *c.goodness;
    os << "    goodness of fit: " << (g.misfit ? "MISFIT" : "consistent with the noise") << " (";
    if (g.chi2_p_value) os << "chi2 p = " << std::setprecision(3) << *g.chi2_p_value;
    if (g.noise_ratio) os << "rms/noise " << std::setprecision(4) << *g.noise_ratio << ", limit " << *g.noise_ratio_limit;
    os << std::setprecision(3) << "; whiteness p = " << g.whiteness_p << ", " << g.lags_outside_band << "/"
       << g.lags << " lags outside the 99 % band";
    if (g.input_p) os << "; input correlation p = " << *g.input_p;
    os << ")\n" << std::setprecision(6);
  }
  if (!profiles.parameters.empty()) {
    os << "profiles: " << 100.0 * profiles.level << " % likelihood-ratio intervals (Δ(2 cost) <= "
       << std::setprecision(4) << profiles.threshold << ", " << profiles.rule << "; Gaussian: +- "
       << "1.96 sigma on the fit coordinate)\n" << std::setprecision(6);
    auto end = [](const ProfileSide& s, const char* open) {
      std::ostringstream e;
      e.precision(6);
      if (s.end) e << *s.end;
      else e << open << " (" << s.termination << ")";
      return e.str();
    };
    for (const ParameterProfile& p : profiles.parameters) {
      os << "  " << std::left << std::setw(8) << p.name << std::right << " [" << end(p.lower, "-inf") << ", "
         << end(p.upper, "+inf") << "] " << p.unit;
      if (p.gaussian_lower && p.gaussian_upper)
        os << "; Gaussian [" << *p.gaussian_lower << ", " << *p.gaussian_upper << "]";
      os << "; " << p.verdict << " (" << p.points.size() << " points, " << p.solves << " solves)\n";
    }
  }
  for (const std::string& n : notes) os << "note: " << n << "\n";
  for (const IdentifiabilityWarning& w : identifiability) {
    const bool fit = w.kind == "misfit" || w.kind == "at_bound" || w.kind == "local_minima" ||
                     w.kind == "starts_disagree" || w.kind == "profile_better_optimum" ||
                     w.kind == "integration_error";
    os << (fit ? "fit warning (" : "identifiability warning (") << w.kind << "): " << w.message
       << "\n  remedy: " << w.remedy << "\n";
  }
  return os.str();
}

}  // namespace maglev
