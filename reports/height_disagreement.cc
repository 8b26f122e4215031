#include "reports/height_disagreement.h"

#include <cmath>

#include "reports/html.h"
#include "reports/series_data.h"

namespace maglev::reports {
namespace {

const ResultFile* FitOf(const std::vector<ResultFile>& results, const RingVariant& v) {
  for (const ResultFile& r : results)
    if (r.path == v.fitted_by) return &r;
  return nullptr;
}

std::string Mm(double metres, int digits = 3) { return FormatNumber(1e3 * metres, digits) + " mm"; }

double Rms(const std::vector<HeightPrediction>& predicted, const std::vector<double>& measured) {
  double sse = 0.0;
  for (size_t k = 0; k < measured.size(); ++k) sse += std::pow(predicted[k].z - measured[k], 2);
  return std::sqrt(sse / static_cast<double>(measured.size()));
}

// The sentence: the size of the disagreement against the uncertainties, and which to trust.
std::string Verdict(const HeightComparison& c, const ResultFile& fit_a, const ResultFile& fit_b,
                    const std::vector<std::string>& omitted) {
  const std::string both = c.a + " and " + c.b + " predict the equilibrium heights at the " +
                           std::to_string(c.V_rms.size()) + " measured voltages";
  std::string text;
  if (!c.worst) {
    const std::string& missing = !c.za.front().sigma ? c.a : c.b;
    text = both + ", but their difference cannot be weighed against their uncertainties: " + missing +
           " has no propagated standard error (no covariance of its fitted parameters, or no equilibrium near it).";
  } else {
    const size_t k = *c.worst;
    const double gap = std::fabs(c.za[k].z - c.zb[k].z), combined = std::hypot(*c.za[k].sigma, *c.zb[k].sigma);
    const std::string size = "at " + FormatNumber(c.V_rms[k], 4) + " V they differ by " + Mm(gap) +
                             " against a combined standard error of " + Mm(combined) + " (" + Mm(*c.za[k].sigma) +
                             " and " + Mm(*c.zb[k].sigma) + ", propagated from each fit's parameter covariance)";
    if (c.disagree) {
      const bool a_best = c.rms_a <= c.rms_b;
      const std::string& best = a_best ? c.a : c.b;
      const std::string& other = a_best ? c.b : c.a;
      const ResultFile& best_fit = a_best ? fit_a : fit_b;
      const ResultFile& other_fit = a_best ? fit_b : fit_a;
      std::string why = "its heights are closest to the measured ones (rms " + Mm(std::min(c.rms_a, c.rms_b)) +
                        " against " + Mm(std::max(c.rms_a, c.rms_b)) + ")";
      if (best_fit.kind == ResultKind::kFitSemiEmpirical && other_fit.kind == ResultKind::kIdentify)
        why += ": it was fitted to these heights, while the M(z) of " + other +
               " was fitted to switch-on transients, which need not pin it down at the equilibrium heights";
      else if (best_fit.kind == ResultKind::kIdentify && other_fit.kind == ResultKind::kFitSemiEmpirical)
        why += ", although it was not fitted to them";
      text = "The two disagree by " + FormatNumber(c.sigmas[k], 3) + " σ: " + both + ", and " + size +
             ". At least one model is wrong. Trust " + best + " for heights because " + why + ".";
    } else {
      text = "The two are consistent within their uncertainties: " + both + ", and the largest difference is " +
             FormatNumber(c.sigmas[k], 3) + " σ (" + size + ").";
    }
  }
  if (!omitted.empty()) {
    std::string list;
    for (const std::string& o : omitted) list += (list.empty() ? "" : ", ") + o;
    text += " Not counted in the standard errors (no σ̂ of their own): " + list + ".";
  }
  return text;
}

}  // namespace

MeasuredHeights ReadMeasuredHeights(const std::vector<ResultFile>& results) {
  MeasuredHeights m;
  for (const ResultFile& r : results) {
    if (r.kind != ResultKind::kFitSemiEmpirical) continue;
    const std::vector<const RecordedInput*> csv = r.InputsWithExtension(".csv");
    if (csv.empty() || csv.front()->resolved.empty()) continue;
    ColumnPairs(ReadCsv(csv.front()->resolved), "V_rms", "z", &m.V_rms, &m.z);
    m.source = csv.front()->recorded;
    // The fit is V = γ z + δ (eq 50) in V: its rms residual over γ is the heights' scatter in z.
    for (const ChannelStatistics& c : r.doc.fit.channels)
      for (const FitParameter& g : r.doc.fit.parameters)
        if (c.unit == "V" && g.name == "gamma" && g.value > 0.0) m.scatter = c.rms_residual / g.value;
    break;
  }
  return m;
}

std::vector<HeightComparison> CompareFittedHeights(const std::vector<ResultFile>& results, const RigSet& rigs,
                                                   const MeasuredHeights& measured) {
  std::vector<HeightComparison> out;
  if (measured.V_rms.empty()) return out;
  struct Fitted {
    const RingVariant* rig;
    const ResultFile* fit;
    std::vector<HeightPrediction> z;
    std::vector<std::string> omitted;
  };
  std::vector<Fitted> fitted;
  for (const RingVariant& rig : rigs.rings) {
    if (rig.from_file()) continue;
    const ResultFile* fit = FitOf(results, rig);
    // A validation (nothing fitted) carries the model it checked, not a fit of its own.
    if (!fit || fit->doc.fit.termination == "VALIDATION" || !fit->doc.fit.converged) continue;
    Fitted f{&rig, fit, {}, {}};
    const std::optional<RingFitCovariance> covariance = RingCovariance(*fit, rig.model);
    if (covariance)
      for (const std::string& name : covariance->omitted) f.omitted.push_back(name + " of " + rig.label);
    for (double v : measured.V_rms) f.z.push_back(PredictHeight(rig.model, covariance, v));
    fitted.push_back(std::move(f));
  }
  for (size_t i = 0; i < fitted.size(); ++i)
    for (size_t j = i + 1; j < fitted.size(); ++j) {
      const Fitted &a = fitted[i], &b = fitted[j];
      HeightComparison c{a.rig->label, b.rig->label, measured.V_rms, a.z, b.z, {}, std::nullopt, NAN, NAN, false, ""};
      for (size_t k = 0; k < c.V_rms.size(); ++k) {
        double s = NAN;
        if (c.za[k].sigma && c.zb[k].sigma && std::isfinite(c.za[k].z) && std::isfinite(c.zb[k].z))
          s = std::fabs(c.za[k].z - c.zb[k].z) / std::hypot(*c.za[k].sigma, *c.zb[k].sigma);
        c.sigmas.push_back(s);
        if (std::isfinite(s) && (!c.worst || s > c.sigmas[*c.worst])) c.worst = k;
      }
      c.rms_a = Rms(c.za, measured.z);
      c.rms_b = Rms(c.zb, measured.z);
      c.disagree = c.worst && c.sigmas[*c.worst] > kDisagreeSigmas;
      std::vector<std::string> omitted = a.omitted;
      omitted.insert(omitted.end(), b.omitted.begin(), b.omitted.end());
      c.verdict = Verdict(c, *a.fit, *b.fit, omitted);
      out.push_back(std::move(c));
    }
  return out;
}

}  // namespace maglev::reports
