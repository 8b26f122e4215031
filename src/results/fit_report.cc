#include "results/fit_report.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "common/errors.h"
#include "io/provenance.h"

namespace maglev {
namespace {

nlohmann::json NumberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

}  // namespace

const FitParameter& FitReport::Parameter(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return p;
  throw std::out_of_range("no fitted parameter '" + name + "'");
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
    else if (!p.identifiable) os << "  +- ? (not identifiable from these data)";
    else if (p.std_error) os << "  +- " << *p.std_error << " (" << std::setprecision(3)
                             << 100.0 * *p.std_error / std::fabs(p.value) << " %)"
                             << std::setprecision(6);
    os << "\n";
  }
  for (const DerivedQuantity& d : derived) {
    os << "  " << std::left << std::setw(8) << d.name << std::right << std::setw(14) << d.value
       << " " << d.unit;
    if (d.std_error) os << "  +- " << *d.std_error;
    os << "  (derived)\n";
  }
  if (!channels.empty()) os << "channels:\n";
  for (const ChannelStatistics& c : channels) {
    os << "  " << c.source << " " << c.channel << ": " << c.samples << " samples, rms residual "
       << c.rms_residual << " " << c.unit;
    if (std::isfinite(c.sigma))
      os << ", sigma " << c.sigma << " " << c.unit << (c.sigma_estimated ? " (estimated)" : "")
         << ", chi2/n " << c.chi2_per_sample;
    os << ", relative L2 " << 100.0 * c.relative_l2 << " %\n";
  }
  for (const std::string& n : notes) os << "note: " << n << "\n";
  for (const IdentifiabilityWarning& w : identifiability)
    os << "identifiability warning (" << w.kind << "): " << w.message << "\n  remedy: " << w.remedy
       << "\n";
  return os.str();
}

nlohmann::json ToJson(const FitReport& r) {
  using nlohmann::json;
  json j = Provenance(r.command, r.inputs);
  json params = json::object();
  for (const FitParameter& p : r.parameters) {
    params[p.name] = {{"value", p.value},
                      {"start", p.start},
                      {"std_error", p.std_error ? NumberOrNull(*p.std_error) : json(nullptr)},
                      {"unit", p.unit},
                      {"fixed", p.fixed},
                      {"identifiable", p.identifiable}};
  }
  j["parameters"] = params;
  json derived = json::object();
  for (const DerivedQuantity& d : r.derived)
    derived[d.name] = {{"value", d.value},
                       {"std_error", d.std_error ? NumberOrNull(*d.std_error) : json(nullptr)},
                       {"unit", d.unit}};
  j["derived"] = derived;
  json matrix = json::array();
  for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < r.correlation.cols(); ++b)
      row.push_back(NumberOrNull(r.correlation(a, b)));
    matrix.push_back(row);
  }
  j["correlation"] = {{"parameters", r.correlation_names}, {"matrix", matrix}};
  json channels = json::array();
  for (const ChannelStatistics& c : r.channels) {
    channels.push_back({{"source", c.source},
                        {"channel", c.channel},
                        {"unit", c.unit},
                        {"samples", c.samples},
                        {"sigma", NumberOrNull(c.sigma)},
                        {"sigma_estimated", c.sigma_estimated},
                        {"rms_residual", c.rms_residual},
                        {"chi2_per_sample", c.chi2_per_sample},
                        {"relative_l2", c.relative_l2}});
  }
  j["statistics"] = {{"initial_cost", r.initial_cost},
                     {"final_cost", r.final_cost},
                     {"residuals", r.residuals},
                     {"residual_variance", NumberOrNull(r.residual_variance)},
                     {"seconds", r.seconds},
                     {"channels", channels}};
  j["termination"] = {{"type", r.termination},
                      {"converged", r.converged},
                      {"message", r.message},
                      {"iterations", r.iterations}};
  json warnings = json::array();
  for (const IdentifiabilityWarning& w : r.identifiability)
    warnings.push_back({{"kind", w.kind},
                        {"parameters", w.parameters},
                        {"message", w.message},
                        {"remedy", w.remedy}});
  j["identifiability"] = warnings;
  j["notes"] = r.notes;
  if (!r.starts.empty()) {
    json list = json::array();
    for (const StartOutcome& s : r.starts)
      list.push_back({{"start", s.start},
                      {"final", s.final},
                      {"initial_cost", s.initial_cost},
                      {"final_cost", s.final_cost},
                      {"termination", s.termination},
                      {"iterations", s.iterations}});
    j["starts"] = list;
  }
  return j;
}

}  // namespace maglev
