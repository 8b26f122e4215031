// The only file that knows nlohmann::json: every results file is written and read here.
#include "results/results_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/errors.h"
#include "io/file_hash.h"

namespace maglev {
namespace {

using nlohmann::json;
using cd = std::complex<double>;

// ---------------------------------------------------------------------------------------
// Writing

json NumberOrNull(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json NumberOrNull(const std::optional<double>& x) { return x ? NumberOrNull(*x) : json(nullptr); }
json Pair(cd r) { return json::array({r.real(), r.imag()}); }
// A figure that may be unbounded (a margin with no limit in its direction): "inf" / "-inf",
// null for NaN (not computed or not measured).
json Extended(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

json MarginsJson(const LoopMargins& m) {
  json j = {{"break_point", m.break_point}, {"noise_unit", m.noise_unit}, {"max_rad_s", NumberOrNull(m.max_rad_s)}};
  if (!m.problem.empty()) {
    j["problem"] = m.problem;
    return j;
  }
  j.update({{"gain_margin_db", Extended(m.gain_margin_db)},
            {"gain_margin_up_db", Extended(m.gain_margin_up_db)},
            {"gain_margin_down_db", Extended(m.gain_margin_down_db)},
            {"gain_margin_up_rad_s", NumberOrNull(m.gain_margin_up_rad_s)},
            {"gain_margin_down_rad_s", NumberOrNull(m.gain_margin_down_rad_s)},
            {"phase_margin_deg", Extended(m.phase_margin_deg)},
            {"crossover_rad_s", NumberOrNull(m.crossover_rad_s)},
            {"delay_margin_s", Extended(m.delay_margin_s)},
            {"delay_margin_samples", Extended(m.delay_margin_samples)},
            {"delay_crossover_rad_s", NumberOrNull(m.delay_crossover_rad_s)},
            {"Ms", Extended(m.Ms)},
            {"Ms_rad_s", NumberOrNull(m.Ms_rad_s)},
            {"noise_peak", Extended(m.noise_peak)},
            {"noise_peak_rad_s", NumberOrNull(m.noise_peak_rad_s)},
            {"noise_rms", NumberOrNull(m.noise_rms)}});
  return j;
}

json GoalChecksJson(const std::vector<GoalCheck>& rows) {
  json j = json::array();
  for (const GoalCheck& g : rows)
    j.push_back({{"name", g.name}, {"unit", g.unit}, {"sense", g.sense}, {"bound", Extended(g.bound)},
                 {"predicted", Extended(g.predicted)}, {"measured", Extended(g.measured)}, {"passes", g.passes}});
  return j;
}


// command, version, hash_algorithm and inputs [{path, fnv1a64}], hashed now.
json Provenance(const std::string& command, const std::vector<std::string>& inputs) {
  json j;
  j["command"] = command;
  j["version"] = MAGLEV_VERSION;
  j["hash_algorithm"] = "FNV-1a 64-bit of the file bytes";
  json files = json::array();
  for (const std::string& path : inputs) {
    const auto hash = HashFile(path);
    if (!hash) throw InputError(path + ": cannot be read");
    files.push_back({{"path", path}, {"fnv1a64", *hash}});
  }
  j["inputs"] = files;
  return j;
}

std::string Text(const json& j) { return j.dump(2) + "\n"; }

json GainsJson(const TunedLcGains& g) {
  return {{"Kp", g.Kp}, {"T", g.T}, {"n", g.n}, {"sign", g.sign}};
}

// {"roots": [[re, im], ...] (true roots), "spectral_abscissa", "stable", "dominant_pair":
//  {re, im, frequency_hz, damping_ratio} | null, "min_slow_damping", "spurious_roots":
//  [{root, expected, origin}], "all_roots"}
json ModesJson(const TunedLcModes& m, const std::optional<TunedLcGains>& gains) {
  json j;
  j["roots"] = json::array();
  for (const cd& r : m.true_roots) j["roots"].push_back(Pair(r));
  j["spectral_abscissa"] = m.spectral_abscissa;
  j["stable"] = m.spectral_abscissa < 0.0;
  if (m.dominant_pair) {
    const cd r = *m.dominant_pair;
    j["dominant_pair"] = {{"re", r.real()},
                          {"im", r.imag()},
                          {"frequency_hz", r.imag() / (2.0 * M_PI)},
                          {"damping_ratio", -r.real() / std::abs(r)}};
  } else {
    j["dominant_pair"] = nullptr;
  }
  j["min_slow_damping"] = m.min_slow_damping;
  j["spurious_roots"] = json::array();
  for (const cd& r : m.spurious_roots) {
    j["spurious_roots"].push_back(
        {{"root", Pair(r)},
         {"expected", Pair({-1.0 / gains->T, 0.0})},
         {"origin", "zero of 1 + T s, multiplied into eq 20 to clear the lead filter's denominator"}});
  }
  j["all_roots"] = json::array();
  for (const cd& r : m.roots) j["all_roots"].push_back(Pair(r));
  return j;
}

// The modes at the nominal parameters plus the gains and the worst case over the sets.
json SignJson(const SignDesign& d) {
  json j = ModesJson(d.modes, d.gains);
  j["nominal_spectral_abscissa"] = j["spectral_abscissa"];
  j["spectral_abscissa"] = d.spectral_abscissa;  // worst over the parameter sets
  j["worst_min_slow_damping"] = d.min_slow_damping;
  j["feasible"] = d.feasible;
  j.update(GainsJson(d.gains));
  j["sign"] = d.sign;
  j["evaluations"] = d.evaluations;
  j["margins"] = MarginsJson(d.margins);
  j["worst_margins"] = MarginsJson(d.worst_margins);
  return j;
}

json VerificationJson(const Verification& v) {
  return {{"predicted_decay_rate", v.predicted_rate},
          {"predicted_frequency_hz", v.predicted_omega / (2.0 * M_PI)},
          {"spectral_abscissa", v.spectral_abscissa},
          {"measured_decay_rate", v.measured.rate},
          {"measured_frequency_hz", v.measured.omega / (2.0 * M_PI)},
          {"measured_oscillatory", v.measured.oscillatory},
          {"fit_relative_rms", v.measured.fit_rms},
          {"duration", v.duration},
          {"decays", v.decays},
          {"note", "rates are Re s [1/s] of the dominant complex pair; negative means decay"}};
}

json EquilibriumJson(const RingEquilibrium& eq) {
  json j;
  j["V_rms"] = eq.V_rms;
  j["weight"] = eq.weight;
  j["z0_perturbation"] = eq.z0_perturbation ? json(*eq.z0_perturbation) : json(nullptr);
  j["z0_periodic"] = eq.z0_periodic ? json(*eq.z0_periodic) : json(nullptr);
  if (!eq.perturbation_note.empty()) j["perturbation_note"] = eq.perturbation_note;
  if (!eq.periodic_note.empty()) j["periodic_note"] = eq.periodic_note;
  j["i1_rms"] = eq.i1_rms;
  j["i2_rms"] = eq.i2_rms;
  j["i1_rms_exact"] = eq.i1_rms_exact;
  j["i2_rms_exact"] = eq.i2_rms_exact;
  j["mean_force"] = eq.mean_force;
  j["mean_force_exact"] = eq.mean_force_exact;
  j["ripple_amplitude"] = eq.ripple_amplitude;
  return j;
}

// The `profiles` block of a trace fit: self-contained (threshold, rule, and per parameter its
// optimum, Gaussian interval, points and likelihood-ratio interval).
json ProfileSideJson(const ProfileSide& s) {
  return {{"end", NumberOrNull(s.end)}, {"termination", s.termination}, {"max_delta", NumberOrNull(s.max_delta)},
          {"message", s.message}};
}

json ProfilesJson(const LikelihoodProfiles& p) {
  json list = json::array();
  for (const ParameterProfile& q : p.parameters) {
    json points = json::array();
    for (const ProfilePoint& x : q.points) points.push_back({NumberOrNull(x.value), NumberOrNull(x.delta)});
    list.push_back({{"name", q.name},
                    {"unit", q.unit},
                    {"coordinate", q.log_coordinate ? "log" : "linear"},
                    {"value", NumberOrNull(q.value)},
                    {"std_error", NumberOrNull(q.std_error)},
                    {"gaussian_interval", {NumberOrNull(q.gaussian_lower), NumberOrNull(q.gaussian_upper)}},
                    {"interval", {NumberOrNull(q.lower.end), NumberOrNull(q.upper.end)}},
                    {"lower", ProfileSideJson(q.lower)},
                    {"upper", ProfileSideJson(q.upper)},
                    {"verdict", q.verdict},
                    {"solves", q.solves},
                    {"resolved", q.resolved},
                    {"points", points}});
  }
  return {{"level", p.level}, {"threshold", p.threshold}, {"rule", p.rule}, {"seconds", p.seconds},
          {"parameters", list}};
}

// {name, description, d_score, a_score, e_score, parameters: [{name, unit, value, std_error,
//  relative_std_error, determined, achieved_sd, relative_achieved_sd, profile}], correlation}
json PlannedCandidateJson(const PlannedCandidate& c) {
  json params = json::array();
  for (const PlannedParameter& p : c.parameters) {
    json j = {{"name", p.name},
              {"unit", p.unit},
              {"value", p.value},
              {"std_error", NumberOrNull(p.std_error)},
              {"relative_std_error", NumberOrNull(PlannedParameter::Relative(p.std_error, p.value))},
              {"determined", p.std_error.has_value()},
              {"achieved_sd", NumberOrNull(p.achieved)},
              {"relative_achieved_sd", NumberOrNull(PlannedParameter::Relative(p.achieved, p.value))}};
    if (p.profile) {
      const PredictedInterval& i = *p.profile;
      j["profile"] = {{"lower", NumberOrNull(i.lower)},
                      {"upper", NumberOrNull(i.upper)},
                      {"width", NumberOrNull(i.width())},
                      {"lower_termination", i.lower_termination},
                      {"upper_termination", i.upper_termination}};
    }
    params.push_back(j);
  }
  json corr = json::array();
  for (const auto& row : c.correlation) {
    json r = json::array();
    for (const auto& v : row) r.push_back(NumberOrNull(v));
    corr.push_back(r);
  }
  return {{"name", c.name},          {"description", c.description}, {"d_score", NumberOrNull(c.d_score)},
          {"a_score", NumberOrNull(c.a_score)}, {"e_score", NumberOrNull(c.e_score)}, {"parameters", params},
          {"correlation", corr},     {"replicates", c.replicates},   {"failed_replicates", c.failed}};
}

// ---------------------------------------------------------------------------------------
// Reading: a node of the document with its key path, for errors naming file and key.

class Node {
 public:
  Node(const json& j, std::string key, const std::string& file) : j_(j), key_(std::move(key)), file_(file) {}

  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(file_ + ": " + (key_.empty() ? "" : key_ + ": ") + why);
  }
  const json& raw() const { return j_; }
  bool Has(const char* k) const { return j_.is_object() && j_.contains(k); }
  Node At(const std::string& k) const {
    if (!j_.is_object()) Fail("expected an object, got " + std::string(j_.type_name()));
    if (!j_.contains(k)) Node(j_, Child(k), file_).Fail("missing");
    return Node(j_[k], Child(k), file_);
  }
  std::vector<Node> Elements() const {
    if (!j_.is_array()) Fail("expected an array, got " + std::string(j_.type_name()));
    std::vector<Node> out;
    for (size_t i = 0; i < j_.size(); ++i) out.emplace_back(j_[i], key_ + "[" + std::to_string(i) + "]", file_);
    return out;
  }
  std::vector<std::pair<std::string, Node>> Members() const {
    if (!j_.is_object()) Fail("expected an object, got " + std::string(j_.type_name()));
    std::vector<std::pair<std::string, Node>> out;
    for (const auto& [k, v] : j_.items()) out.emplace_back(k, Node(v, Child(k), file_));
    return out;
  }
  double Num() const {
    if (!j_.is_number()) Fail("expected a number, got " + std::string(j_.type_name()));
    return j_.get<double>();
  }
  double NumOrNaN() const { return j_.is_null() ? NAN : Num(); }  // null: written for NaN/inf
  double Extended() const {  // Extended(x) read back
    if (j_.is_string()) {
      if (j_ == "inf") return HUGE_VAL;
      if (j_ == "-inf") return -HUGE_VAL;
      Fail("expected a number, \"inf\", \"-inf\" or null, got \"" + j_.get<std::string>() + "\"");
    }
    return NumOrNaN();
  }
  std::optional<double> OptNum() const {
    if (j_.is_null()) return std::nullopt;
    return Num();
  }
  long Int() const {
    const double v = Num();
    if (v != std::floor(v)) Fail("expected an integer");
    return j_.is_number_integer() ? j_.get<long>() : static_cast<long>(v);
  }
  uint64_t Unsigned() const {
    if (!j_.is_number_unsigned()) Fail("expected a non-negative integer, got " + std::string(j_.type_name()));
    return j_.get<uint64_t>();
  }
  bool Bool() const {
    if (!j_.is_boolean()) Fail("expected true or false, got " + std::string(j_.type_name()));
    return j_.get<bool>();
  }
  std::string Str() const {
    if (!j_.is_string()) Fail("expected a string, got " + std::string(j_.type_name()));
    return j_.get<std::string>();
  }
  std::vector<std::string> Strings() const {
    std::vector<std::string> out;
    for (const Node& e : Elements()) out.push_back(e.Str());
    return out;
  }
  std::vector<double> Numbers() const {
    std::vector<double> out;
    for (const Node& e : Elements()) out.push_back(e.NumOrNaN());
    return out;
  }
  cd Complex() const {
    const std::vector<Node> e = Elements();
    if (e.size() != 2) Fail("expected [re, im]");
    return {e[0].Num(), e[1].Num()};
  }
  std::vector<cd> Complexes() const {
    std::vector<cd> out;
    for (const Node& e : Elements()) out.push_back(e.Complex());
    return out;
  }
  // Member `k` if present, else `otherwise`.
  double NumOr(const char* k, double otherwise) const { return Has(k) ? At(k).NumOrNaN() : otherwise; }
  bool BoolOr(const char* k, bool otherwise) const { return Has(k) ? At(k).Bool() : otherwise; }
  std::string StrOr(const char* k, const std::string& otherwise) const { return Has(k) ? At(k).Str() : otherwise; }

 private:
  std::string Child(const std::string& k) const { return key_.empty() ? k : key_ + "." + k; }
  const json& j_;
  std::string key_;
  const std::string& file_;
};

json ParseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read (missing file or no permission)");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number beyond ±1.8e308
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::vector<RecordedFile> ReadInputs(const Node& root) {
  std::vector<RecordedFile> inputs;
  if (root.Has("inputs")) {
    for (const Node& e : root.At("inputs").Elements()) {
      RecordedFile f{e.At("path").Str(), std::nullopt};
      if (e.Has("fnv1a64")) f.fnv1a64 = e.At("fnv1a64").Str();
      inputs.push_back(std::move(f));
    }
  } else if (root.Has("model") && root.raw()["model"].is_string()) {  // without provenance keys
    inputs.push_back({root.At("model").Str(), std::nullopt});
  }
  return inputs;
}

// The command, model and input paths every command result records.
template <typename Result>
void ReadRun(const Node& root, const std::vector<RecordedFile>& inputs, Result* r) {
  r->command = root.StrOr("command", "");
  r->model = root.StrOr("model", "");
  for (const RecordedFile& f : inputs) r->inputs.push_back(f.path);
}

TunedLcGains ReadGains(const Node& g) {
  TunedLcGains out;
  out.Kp = g.At("Kp").Num();
  out.T = g.At("T").Num();
  out.n = static_cast<int>(g.At("n").Int());
  out.sign = static_cast<int>(g.At("sign").Int());
  return out;
}

// ModesJson read back; `abscissa` names the key holding the modes' own spectral abscissa.
TunedLcModes ReadModes(const Node& m, const char* abscissa = "spectral_abscissa") {
  TunedLcModes out;
  out.true_roots = m.At("roots").Complexes();
  out.roots = m.Has("all_roots") ? m.At("all_roots").Complexes() : out.true_roots;
  if (m.Has("spurious_roots"))
    for (const Node& s : m.At("spurious_roots").Elements()) out.spurious_roots.push_back(s.At("root").Complex());
  out.spectral_abscissa = m.At(abscissa).NumOrNaN();
  if (m.Has("dominant_pair") && !m.At("dominant_pair").raw().is_null()) {
    const Node p = m.At("dominant_pair");
    out.dominant_pair = cd(p.At("re").Num(), p.At("im").Num());
  }
  out.min_slow_damping = m.NumOr("min_slow_damping", 1.0);
  return out;
}

ProfileSide ReadProfileSide(const Node& n) {
  ProfileSide s;
  s.end = n.At("end").OptNum();
  s.termination = n.At("termination").Str();
  static const char* const kinds[] = {"threshold", "bound", "step_limit", "optimum_on_bound", "solver_failure"};
  if (std::find(std::begin(kinds), std::end(kinds), s.termination) == std::end(kinds))
    n.At("termination").Fail("expected threshold, bound, step_limit, optimum_on_bound or solver_failure");
  s.max_delta = n.At("max_delta").NumOrNaN();
  s.message = n.StrOr("message", "");
  return s;
}

// ProfilesJson read back.
LikelihoodProfiles ReadProfiles(const Node& n) {
  LikelihoodProfiles p;
  p.level = n.At("level").Num();
  p.threshold = n.At("threshold").Num();
  p.rule = n.At("rule").Str();
  p.seconds = n.NumOr("seconds", NAN);
  for (const Node& e : n.At("parameters").Elements()) {
    ParameterProfile q;
    q.name = e.At("name").Str();
    q.unit = e.StrOr("unit", "");
    const std::string coordinate = e.At("coordinate").Str();
    if (coordinate != "log" && coordinate != "linear") e.At("coordinate").Fail("expected \"log\" or \"linear\"");
    q.log_coordinate = coordinate == "log";
    q.value = e.At("value").Num();
    q.std_error = e.At("std_error").OptNum();
    const std::vector<Node> gaussian = e.At("gaussian_interval").Elements();
    const std::vector<Node> interval = e.At("interval").Elements();
    if (gaussian.size() != 2) e.At("gaussian_interval").Fail("expected [lower, upper]");
    if (interval.size() != 2) e.At("interval").Fail("expected [lower, upper]");
    q.gaussian_lower = gaussian[0].OptNum();
    q.gaussian_upper = gaussian[1].OptNum();
    q.lower = ReadProfileSide(e.At("lower"));
    q.upper = ReadProfileSide(e.At("upper"));
    if (interval[0].OptNum() != q.lower.end || interval[1].OptNum() != q.upper.end)
      e.At("interval").Fail("disagrees with lower.end and upper.end");
    q.verdict = e.At("verdict").Str();
    static const char* const verdicts[] = {"identifiable", "practically_non_identifiable", "one_sided", "incomplete"};
    if (std::find(std::begin(verdicts), std::end(verdicts), q.verdict) == std::end(verdicts))
      e.At("verdict").Fail("expected identifiable, practically_non_identifiable, one_sided or incomplete");
    q.solves = static_cast<int>(e.At("solves").Int());
    q.resolved = static_cast<int>(e.At("resolved").Int());
    for (const Node& x : e.At("points").Elements()) {
      const std::vector<double> pair = x.Numbers();
      if (pair.size() != 2) x.Fail("expected [value, delta]");
      q.points.push_back({pair[0], pair[1]});
    }
    p.parameters.push_back(std::move(q));
  }
  return p;
}

FitReport ReadFit(const Node& root, const std::vector<RecordedFile>& inputs, FitSections* sections) {
  FitReport r;
  r.command = root.StrOr("command", "");
  for (const RecordedFile& f : inputs) r.inputs.push_back(f.path);
  const Node params = root.At("parameters");
  const auto members = params.Members();
  if (members.empty()) params.Fail("no parameter");
  for (const auto& [name, p] : members) {
    FitParameter fp;
    fp.name = name;
    fp.value = p.At("value").Num();
    fp.start = p.NumOr("start", NAN);
    if (p.Has("std_error")) fp.std_error = p.At("std_error").OptNum();
    fp.unit = p.StrOr("unit", "");
    fp.fixed = p.BoolOr("fixed", false);
    fp.identifiable = p.BoolOr("identifiable", true);
    fp.at_bound = p.StrOr("at_bound", "");
    if (!fp.at_bound.empty() && fp.at_bound != "lower" && fp.at_bound != "upper")
      p.At("at_bound").Fail("expected \"lower\" or \"upper\"");
    r.parameters.push_back(std::move(fp));
  }
  if (root.Has("derived")) {
    for (const auto& [name, d] : root.At("derived").Members()) {
      DerivedQuantity q;
      q.name = name;
      q.value = d.At("value").NumOrNaN();
      if (d.Has("std_error")) q.std_error = d.At("std_error").OptNum();
      q.unit = d.StrOr("unit", "");
      r.derived.push_back(std::move(q));
    }
  }
  if (root.Has("correlation")) {
    const Node c = root.At("correlation");
    r.correlation_names = c.At("parameters").Strings();
    const auto n = static_cast<Eigen::Index>(r.correlation_names.size());
    const std::vector<Node> rows = c.At("matrix").Elements();
    if (static_cast<Eigen::Index>(rows.size()) != n)
      c.At("matrix").Fail("expected " + std::to_string(n) + " rows, one per name in correlation.parameters");
    r.correlation.resize(n, n);
    for (Eigen::Index a = 0; a < n; ++a) {
      const std::vector<double> row = rows[static_cast<size_t>(a)].Numbers();
      if (static_cast<Eigen::Index>(row.size()) != n)
        rows[static_cast<size_t>(a)].Fail("expected " + std::to_string(n) + " entries");
      for (Eigen::Index b = 0; b < n; ++b) r.correlation(a, b) = row[static_cast<size_t>(b)];
    }
  }
  if (root.Has("statistics")) {
    sections->statistics = true;
    const Node s = root.At("statistics");
    r.initial_cost = s.NumOr("initial_cost", NAN);
    r.final_cost = s.NumOr("final_cost", NAN);
    r.residuals = s.Has("residuals") ? static_cast<size_t>(s.At("residuals").Int()) : 0;
    r.residual_variance = s.NumOr("residual_variance", NAN);
    r.seconds = s.NumOr("seconds", NAN);
    if (s.Has("integration_shift")) r.integration_shift = s.At("integration_shift").Num();
    if (s.Has("channels")) {
      for (const Node& ch : s.At("channels").Elements()) {
        ChannelStatistics c;
        c.source = ch.StrOr("source", "");
        c.channel = ch.StrOr("channel", "");
        c.unit = ch.StrOr("unit", "");
        c.samples = ch.Has("samples") ? static_cast<size_t>(ch.At("samples").Int()) : 0;
        c.sigma = ch.NumOr("sigma", NAN);
        c.sigma_estimated = ch.BoolOr("sigma_estimated", false);
        c.rms_residual = ch.NumOr("rms_residual", NAN);
        c.chi2_per_sample = ch.NumOr("chi2_per_sample", NAN);
        c.relative_l2 = ch.NumOr("relative_l2", NAN);
        if (ch.Has("fit_percent")) c.fit_percent = ch.At("fit_percent").OptNum();
        if (ch.Has("goodness")) {
          const Node g = ch.At("goodness");
          ChannelGoodness& q = c.goodness.emplace();
          q.alpha = g.NumOr("alpha", 1e-3);
          q.dof = g.NumOr("dof", NAN);
          if (g.Has("chi2_p_value")) q.chi2_p_value = g.At("chi2_p_value").OptNum();
          if (g.Has("noise_ratio")) q.noise_ratio = g.At("noise_ratio").OptNum();
          if (g.Has("noise_ratio_limit")) q.noise_ratio_limit = g.At("noise_ratio_limit").OptNum();
          q.lags = g.Has("lags") ? static_cast<int>(g.At("lags").Int()) : 0;
          q.band = g.NumOr("band", NAN);
          q.max_autocorrelation = g.NumOr("max_autocorrelation", NAN);
          if (g.Has("autocorrelation")) q.autocorrelation = g.At("autocorrelation").Numbers();
          q.lags_outside_band = g.Has("lags_outside_band") ? static_cast<int>(g.At("lags_outside_band").Int()) : 0;
          q.whiteness_p = g.NumOr("whiteness_p", NAN);
          if (g.Has("input_max_correlation")) q.input_max_correlation = g.At("input_max_correlation").OptNum();
          if (g.Has("input_p")) q.input_p = g.At("input_p").OptNum();
          q.misfit = g.BoolOr("misfit", false);
          q.reason = g.StrOr("reason", "");
        }
        r.channels.push_back(std::move(c));
      }
    }
  }
  if (root.Has("termination")) {
    sections->termination = true;
    const Node t = root.At("termination");
    r.termination = t.StrOr("type", "");
    r.converged = t.BoolOr("converged", false);
    r.message = t.StrOr("message", "");
    r.iterations = t.Has("iterations") ? static_cast<int>(t.At("iterations").Int()) : 0;
  }
  if (root.Has("identifiability")) {
    sections->identifiability = true;
    for (const Node& w : root.At("identifiability").Elements())
      r.identifiability.push_back({w.StrOr("kind", ""),
                                   w.Has("parameters") ? w.At("parameters").Strings() : std::vector<std::string>{},
                                   w.StrOr("message", ""), w.StrOr("remedy", "")});
  }
  if (root.Has("directions")) {
    const Node d = root.At("directions");
    FitDirections& out = r.directions.emplace();
    out.parameters = d.At("parameters").Strings();
    out.scale = d.At("scale").Numbers();
    out.threshold = d.At("threshold").Num();
    if (out.scale.size() != out.parameters.size())
      d.At("scale").Fail("expected " + std::to_string(out.parameters.size()) + " entries, one per parameter");
    for (const Node& v : d.At("list").Elements()) {
      FitDirection f;
      f.combination = v.At("combination").Str();
      f.components = v.At("components").Numbers();
      f.exponents = v.At("exponents").Numbers();
      if (f.components.size() != out.parameters.size())
        v.At("components").Fail("expected " + std::to_string(out.parameters.size()) + " entries, one per parameter");
      if (f.exponents.size() != out.parameters.size())
        v.At("exponents").Fail("expected " + std::to_string(out.parameters.size()) + " entries, one per parameter");
      f.std_error = v.At("std_error").OptNum();
      f.combination_std_error = v.At("combination_std_error").OptNum();
      f.poorly_determined = v.At("poorly_determined").Bool();
      out.directions.push_back(std::move(f));
    }
  }
  if (root.Has("notes")) r.notes = root.At("notes").Strings();
  if (root.Has("intervals")) {
    const Node n = root.At("intervals");
    FitIntervals& iv = r.intervals.emplace();
    iv.noise_model = n.StrOr("noise_model", "");
    if (n.Has("sigma")) iv.sigma = n.At("sigma").OptNum();
    iv.dof = n.NumOr("dof", NAN);
    iv.level = n.NumOr("level", NAN);
    iv.distribution = n.StrOr("distribution", "");
    iv.quantile = n.NumOr("quantile", NAN);
    if (n.Has("chi2")) iv.chi2 = n.At("chi2").OptNum();
    if (n.Has("chi2_per_dof")) iv.chi2_per_dof = n.At("chi2_per_dof").OptNum();
    if (n.Has("chi2_p_value")) iv.chi2_p_value = n.At("chi2_p_value").OptNum();
    if (n.Has("bounds"))
      for (const auto& [name, b] : n.At("bounds").Members()) {
        const std::vector<double> lu = b.Numbers();
        if (lu.size() != 2) b.Fail("expected [lower, upper]");
        iv.intervals.push_back({name, lu[0], lu[1]});
      }
  }
  if (root.Has("starts")) {
    for (const Node& s : root.At("starts").Elements()) {
      StartOutcome o;
      o.start = s.At("start").Numbers();
      o.final = s.At("final").Numbers();
      o.initial_cost = s.At("initial_cost").NumOrNaN();
      o.final_cost = s.At("final_cost").NumOrNaN();
      o.termination = s.At("termination").Str();
      o.converged = o.termination == "CONVERGENCE";  // `converged` and `message` are not recorded
      o.message = "";
      o.iterations = static_cast<int>(s.At("iterations").Int());
      r.starts.push_back(std::move(o));
    }
  }
  if (root.Has("profiles")) r.profiles = ReadProfiles(root.At("profiles"));
  if (root.Has("fitted_traces"))
    for (const auto& [measured, fitted] : root.At("fitted_traces").Members())
      r.fitted_traces.emplace_back(measured, fitted.Str());
  return r;
}

RingEquilibrium ReadEquilibrium(const Node& e) {
  RingEquilibrium eq;
  eq.V_rms = e.At("V_rms").Num();
  eq.weight = e.At("weight").Num();
  eq.z0_perturbation = e.At("z0_perturbation").OptNum();
  eq.z0_periodic = e.At("z0_periodic").OptNum();
  eq.perturbation_note = e.StrOr("perturbation_note", "");
  eq.periodic_note = e.StrOr("periodic_note", "");
  eq.i1_rms = e.At("i1_rms").NumOrNaN();
  eq.i2_rms = e.At("i2_rms").NumOrNaN();
  eq.i1_rms_exact = e.At("i1_rms_exact").NumOrNaN();
  eq.i2_rms_exact = e.At("i2_rms_exact").NumOrNaN();
  eq.mean_force = e.At("mean_force").NumOrNaN();
  eq.mean_force_exact = e.At("mean_force_exact").NumOrNaN();
  eq.ripple_amplitude = e.At("ripple_amplitude").NumOrNaN();
  return eq;
}

LoopMargins ReadMargins(const Node& m) {
  LoopMargins out;
  out.problem = m.StrOr("problem", "");
  out.break_point = m.At("break_point").Str();
  out.noise_unit = m.At("noise_unit").Str();
  out.max_rad_s = m.At("max_rad_s").NumOrNaN();
  if (!out.problem.empty()) return out;
  out.gain_margin_db = m.At("gain_margin_db").Extended();
  out.gain_margin_up_db = m.At("gain_margin_up_db").Extended();
  out.gain_margin_down_db = m.At("gain_margin_down_db").Extended();
  out.gain_margin_up_rad_s = m.At("gain_margin_up_rad_s").NumOrNaN();
  out.gain_margin_down_rad_s = m.At("gain_margin_down_rad_s").NumOrNaN();
  out.phase_margin_deg = m.At("phase_margin_deg").Extended();
  out.crossover_rad_s = m.At("crossover_rad_s").NumOrNaN();
  out.delay_margin_s = m.At("delay_margin_s").Extended();
  out.delay_margin_samples = m.At("delay_margin_samples").Extended();
  out.delay_crossover_rad_s = m.At("delay_crossover_rad_s").NumOrNaN();
  out.Ms = m.At("Ms").Extended();
  out.Ms_rad_s = m.At("Ms_rad_s").NumOrNaN();
  out.noise_peak = m.At("noise_peak").Extended();
  out.noise_peak_rad_s = m.At("noise_peak_rad_s").NumOrNaN();
  out.noise_rms = m.At("noise_rms").NumOrNaN();
  return out;
}

std::vector<GoalCheck> ReadGoalChecks(const Node& rows) {
  std::vector<GoalCheck> out;
  for (const Node& g : rows.Elements()) {
    GoalCheck c;
    c.name = g.At("name").Str();
    c.unit = g.At("unit").Str();
    c.sense = g.At("sense").Str();
    if (c.sense != "max" && c.sense != "min" && c.sense != "match" && !c.sense.empty())
      g.At("sense").Fail("expected \"max\", \"min\", \"match\" or \"\"");
    c.bound = g.At("bound").Extended();
    c.predicted = g.At("predicted").Extended();
    c.measured = g.At("measured").Extended();
    c.passes = g.At("passes").Bool();
    out.push_back(c);
  }
  return out;
}

SignDesign ReadSign(const Node& d) {
  SignDesign s;
  s.sign = static_cast<int>(d.At("sign").Int());
  s.feasible = d.At("feasible").Bool();
  s.gains = ReadGains(d);
  s.spectral_abscissa = d.At("spectral_abscissa").NumOrNaN();
  s.min_slow_damping = d.At("worst_min_slow_damping").NumOrNaN();
  s.modes = ReadModes(d, "nominal_spectral_abscissa");
  s.evaluations = d.At("evaluations").Int();
  s.margins = ReadMargins(d.At("margins"));
  s.worst_margins = ReadMargins(d.At("worst_margins"));
  return s;
}

Verification ReadVerification(const Node& v) {
  Verification out;
  out.predicted_rate = v.At("predicted_decay_rate").NumOrNaN();
  out.predicted_omega = 2.0 * M_PI * v.At("predicted_frequency_hz").NumOrNaN();
  out.spectral_abscissa = v.At("spectral_abscissa").NumOrNaN();
  out.measured.rate = v.At("measured_decay_rate").NumOrNaN();
  out.measured.omega = 2.0 * M_PI * v.At("measured_frequency_hz").NumOrNaN();
  out.measured.oscillatory = v.At("measured_oscillatory").Bool();
  out.measured.fit_rms = v.At("fit_relative_rms").NumOrNaN();
  out.duration = v.At("duration").Num();
  out.decays = v.At("decays").Bool();
  return out;
}

DesignResult ReadDesign(const Node& root, const std::vector<RecordedFile>& inputs) {
  DesignResult r;
  ReadRun(root, inputs, &r);
  r.seed = root.At("seed").Unsigned();
  if (root.StrOr("status", "ok") == "failed") r.failure = root.At("failure").Str();
  for (const Node& d : root.At("by_sign").Elements()) r.search.by_sign.push_back(ReadSign(d));
  if (r.search.by_sign.empty()) root.At("by_sign").Fail("no sign designed");
  const long best = root.At("sign").Int();  // the top level repeats the best sign's design
  for (size_t k = 0; k < r.search.by_sign.size(); ++k)
    if (r.search.by_sign[k].sign == best) r.search.best = k;
  r.search.parameter_sets = static_cast<size_t>(root.At("parameter_sets").Int());
  r.search.seconds = root.NumOr("seconds", NAN);
  const Node nominal = root.At("nominal_gains");
  r.nominal_gains = ReadGains(nominal);
  r.nominal_modes = ReadModes(nominal);
  if (root.Has("robust_from")) {
    const Node rf = root.At("robust_from");
    RobustDraws draws;
    draws.results = rf.At("results").Str();
    draws.samples = static_cast<int>(rf.At("samples").Int());
    for (const Node& set : rf.At("sets").Elements()) {
      std::vector<std::string> names;
      std::vector<double> values;
      for (const auto& [name, v] : set.Members()) {
        names.push_back(name);
        values.push_back(v.Num());
      }
      if (draws.sets.empty()) draws.names = names;
      else if (names != draws.names) set.Fail("the drawn sets name different parameters");
      draws.sets.push_back(std::move(values));
    }
    r.robust_from = std::move(draws);
  }
  if (root.Has("verify")) r.verify = ReadVerification(root.At("verify"));
  r.model_sign = static_cast<int>(root.At("model_sign").Int());
  const Node g = root.At("goals");
  r.goals.max_Ms = g.At("max_Ms").Extended();
  r.goals.min_gain_margin_db = g.At("min_gain_margin_db").Extended();
  r.goals.min_phase_margin_deg = g.At("min_phase_margin_deg").Extended();
  r.goals.max_noise_gain = g.At("max_noise_gain").Extended();
  r.checks = ReadGoalChecks(root.At("checks"));
  return r;
}

PlanResult ReadPlan(const Node& root, const std::vector<RecordedFile>& inputs) {
  PlanResult r;
  ReadRun(root, inputs, &r);
  r.from = root.StrOr("from", "");
  r.free = root.At("free").Strings();
  r.verify = static_cast<int>(root.At("verify").Int());
  r.seed = root.At("seed").Unsigned();
  for (const Node& c : root.At("candidates").Elements()) {
    PlannedCandidate pc;
    pc.name = c.At("name").Str();
    pc.description = c.StrOr("description", "");
    pc.d_score = c.At("d_score").OptNum().value_or(-HUGE_VAL);
    pc.a_score = c.At("a_score").OptNum().value_or(HUGE_VAL);
    pc.e_score = c.At("e_score").NumOrNaN();
    for (const Node& p : c.At("parameters").Elements()) {
      PlannedParameter pp;
      pp.name = p.At("name").Str();
      pp.unit = p.At("unit").Str();
      pp.value = p.At("value").Num();
      pp.std_error = p.At("std_error").OptNum();
      pp.achieved = p.Has("achieved_sd") ? p.At("achieved_sd").OptNum() : std::nullopt;
      if (p.Has("profile")) {
        const Node i = p.At("profile");
        PredictedInterval pi;
        pi.lower = i.At("lower").OptNum();
        pi.upper = i.At("upper").OptNum();
        pi.lower_termination = i.StrOr("lower_termination", "");
        pi.upper_termination = i.StrOr("upper_termination", "");
        pp.profile = pi;
      }
      pc.parameters.push_back(std::move(pp));
    }
    if (c.Has("correlation"))
      for (const Node& row : c.At("correlation").Elements()) {
        std::vector<std::optional<double>> values;
        for (const Node& v : row.Elements()) values.push_back(v.OptNum());
        if (values.size() != pc.parameters.size()) row.Fail("expected one correlation per parameter");
        pc.correlation.push_back(std::move(values));
      }
    pc.replicates = static_cast<int>(c.NumOr("replicates", 0));
    pc.failed = static_cast<int>(c.NumOr("failed_replicates", 0));
    r.candidates.push_back(std::move(pc));
  }
  if (r.candidates.empty()) root.At("candidates").Fail("no candidate");
  if (root.Has("search")) {
    const Node s = root.At("search");
    PlanSearch ps;
    ps.criterion = s.At("criterion").Str();
    ps.method = s.StrOr("method", "");
    ps.evaluations = s.At("evaluations").Int();
    ps.choices = static_cast<int>(s.At("choices").Int());
    ps.chosen = static_cast<size_t>(s.At("chosen").Int());
    if (ps.chosen >= r.candidates.size()) s.At("chosen").Fail("not a candidate's index");
    ps.peak_current = s.At("peak_current").NumOrNaN();
    ps.peak_height = s.At("peak_height").NumOrNaN();
    if (s.Has("min_gap")) ps.min_gap = s.At("min_gap").NumOrNaN();
    if (s.Has("max_gap")) ps.max_gap = s.At("max_gap").NumOrNaN();
    ps.candidate_toml = s.StrOr("candidate_toml", "");
    r.search = ps;
  }
  return r;
}

BallGains ReadBallGains(const Node& g) {
  BallGains out;
  out.Kp = g.At("Kp").Num();
  out.Ki = g.At("Ki").Num();
  out.Kd = g.At("Kd").Num();
  out.Tf = g.At("Tf").Num();
  out.Tr = g.NumOr("Tr", 0.0);  // absent before the prefilter existed
  return out;
}

// BallPolesJson read back; no `problem` key means the linearisation existed ("").
BallPoleSummary ReadBallPoles(const Node& p) {
  BallPoleSummary out;
  out.spectral_radius = p.At("spectral_radius").NumOrNaN();
  out.min_damping = p.At("min_damping").NumOrNaN();
  out.dominant = p.At("dominant").Complex();
  out.dominant_abs_s = p.At("dominant_abs_s").NumOrNaN();
  out.poles = p.At("poles_z").Complexes();
  out.problem = p.StrOr("problem", "");
  return out;
}

BallStepPrediction ReadBallPrediction(const Node& p) {
  BallStepPrediction out;
  out.overshoot = p.At("overshoot").Extended();
  out.settling_time = p.At("settling_time").Extended();
  out.u_min = p.At("u_min").Extended();
  out.u_max = p.At("u_max").Extended();
  out.peak_drive = p.At("peak_drive").Extended();
  return out;
}

BallStepCheck ReadBallStep(const Node& k) {
  BallStepCheck out;
  out.r_from = k.At("r_from").Num();
  out.r_to = k.At("r_to").Num();
  out.t_step = k.At("t_step").Num();
  out.window = k.At("window").Num();
  out.u_min = k.At("u_min").NumOrNaN();
  out.u_max = k.At("u_max").NumOrNaN();
  out.peak_drive = k.At("peak_drive").NumOrNaN();
  out.within_limits = k.At("within_limits").Bool();
  out.overshoot = k.At("overshoot").Extended();
  out.settling_time = k.At("settling_time").Extended();
  out.predicted = ReadBallPrediction(k.At("predicted"));
  out.problem = k.StrOr("problem", "");
  return out;
}

// ToJsonText(const BallDesignResult&) read back. The robust sets' names come back in the
// JSON's (alphabetical) key order, each set's values in the same order.
BallDesignResult ReadBallDesign(const Node& root, const std::vector<RecordedFile>& inputs) {
  BallDesignResult r;
  ReadRun(root, inputs, &r);
  r.seed = root.At("seed").Unsigned();
  r.failure = root.StrOr("status", "ok") == "failed" ? root.At("failure").Str() : "";
  r.gains = ReadBallGains(root.At("gains"));
  r.poles = ReadBallPoles(root.At("design_poles"));
  r.worst_radius = root.At("worst_spectral_radius").NumOrNaN();
  r.worst_damping = root.At("worst_damping").NumOrNaN();
  r.model_gains = ReadBallGains(root.At("model_gains"));
  r.model_poles = ReadBallPoles(root.At("model_poles"));
  r.model_worst_radius = root.At("model_worst_spectral_radius").NumOrNaN();
  r.model_margins = ReadMargins(root.At("model_margins"));
  r.margins = ReadMargins(root.At("margins"));
  r.worst_margins = ReadMargins(root.At("worst_margins"));
  const Node g = root.At("goals");
  r.goals.max_overshoot = g.At("max_overshoot").Extended();
  r.goals.max_Ms = g.At("max_Ms").Extended();
  r.goals.min_gain_margin_db = g.At("min_gain_margin_db").Extended();
  r.goals.min_phase_margin_deg = g.At("min_phase_margin_deg").Extended();
  r.goals.max_noise_gain = g.At("max_noise_gain").Extended();
  r.goals.min_damping = g.At("min_damping").Extended();
  r.goals.bandwidth_fraction = g.At("bandwidth_fraction").Extended();
  const Node c = root.At("constraints");
  r.origin_radius = c.At("origin_radius").Num();
  r.bandwidth_limit = c.At("bandwidth_limit").Extended();
  r.operating_gap = c.At("operating_gap").Num();
  r.Ts = c.At("Ts").Num();
  r.overshoot_target = c.At("overshoot_target").Extended();
  r.tightenings = static_cast<int>(c.At("tightenings").Int());
  r.worst_overshoot = root.At("worst_step_overshoot").Extended();
  r.predicted_overshoot = root.At("predicted_step_overshoot").Extended();
  for (const Node& k : root.At("steps").Elements()) r.steps.push_back(ReadBallStep(k));
  r.checks = ReadGoalChecks(root.At("checks"));
  if (root.Has("verify")) {
    const Node v = root.At("verify");
    BallVerification& out = r.verify.emplace();
    for (const Node& k : v.At("steps").Elements()) out.steps.push_back(ReadBallStep(k));
    if (out.steps.empty()) v.At("steps").Fail("no steps");
    out.step = out.steps.front();
    out.overshoot = v.At("overshoot").Extended();
    out.settling_time = v.At("settling_time").Extended();
    out.measured_decay = v.At("measured_decay_per_sample").Extended();
    out.predicted_decay = v.At("predicted_decay_per_sample").Extended();
    out.fit_samples = static_cast<int>(v.At("fit_samples").Int());
    out.decay_tolerance = v.At("decay_tolerance").Num();
    out.measured_margins = ReadMargins(v.At("measured_margins"));
    out.checks = ReadGoalChecks(v.At("checks"));
    out.passes = v.At("passes").Bool();
  }
  r.parameter_sets = static_cast<size_t>(root.At("parameter_sets").Int());
  if (root.Has("robust_from")) {
    const Node rf = root.At("robust_from");
    r.robust_from = rf.At("results").Str();
    for (const Node& set : rf.At("sets").Elements()) {
      std::vector<std::string> names;
      std::vector<double> values;
      for (const auto& [name, v] : set.Members()) {
        names.push_back(name);
        values.push_back(v.Num());
      }
      if (r.robust_sets.empty()) r.robust_names = names;
      else if (names != r.robust_names) set.Fail("the drawn sets name different parameters");
      r.robust_sets.push_back(std::move(values));
    }
    if (static_cast<size_t>(rf.At("samples").Int()) != r.robust_sets.size())
      rf.At("samples").Fail("disagrees with the number of sets");
  }
  r.evaluations = root.At("evaluations").Int();
  r.seconds = root.NumOr("seconds", NAN);
  // `feasible` is not written: the design succeeded, or failed only in --verify, which runs
  // only for a feasible design (cli/cmd_design.cc).
  r.feasible = r.failure.empty() || r.verify.has_value();
  return r;
}

bool IsEquilibriumArray(const json& j) {
  if (!j.is_array() || j.empty()) return false;
  for (const auto& e : j)
    if (!e.is_object() || !e.contains("V_rms") || !e.contains("z0_perturbation")) return false;
  return true;
}

// The parameters of the curve each curve-fit kind describes (eqs 12, 50 and 5).
std::vector<const char*> CurveParameters(ResultKind kind) {
  switch (kind) {
    case ResultKind::kFitExponential: return {"alpha1", "alpha2", "beta1", "beta2"};
    case ResultKind::kFitSemiEmpirical: return {"gamma", "delta"};
    case ResultKind::kFitInductanceGap: return {"L_inf", "k1", "k2"};
    default: return {};
  }
}

// Which command wrote `j` (the keys each writer above always writes).
ResultKind Classify(const std::string& path, const json& j) {
  if (IsEquilibriumArray(j) || (j.is_object() && j.contains("equilibria"))) return ResultKind::kRingEquilibrium;
  if (!j.is_object())
    throw UnknownResultKind(path + ": unknown result kind: expected a JSON object or the array of "
                            "`maglev equilibrium --json`");
  const std::string command = j.contains("command") && j["command"].is_string() ? j["command"].get<std::string>() : "";
  // Every maglev command writes "maglev <command> ..."; a fit of another tool (with a
  // `parameters` table) may name its own command, anything else must be maglev's.
  if (j.contains("command") && (!j.contains("parameters") || StartsWith(command, "maglev"))) {
    bool known = false;
    for (const char* name : {"simulate", "equilibrium", "roots", "design", "inductance", "fit", "identify",
                             "validate", "report", "plan"})
      known = known || StartsWith(command, std::string("maglev ") + name + " ") ||
              command == std::string("maglev ") + name;
    if (!known)
      throw InputError(path + ": key 'command': " + j["command"].dump() +
                       " is not the command line of a maglev command (\"maglev <command> ...\")");
  }
  if (StartsWith(command, "maglev design") && j.contains("by_sign")) return ResultKind::kDesign;
  if (StartsWith(command, "maglev design") &&
      ((j.contains("system") && j["system"] == "ball_levitator") || j.contains("design_poles")))
    return ResultKind::kBallDesign;
  if (StartsWith(command, "maglev plan") && j.contains("candidates")) return ResultKind::kPlan;
  if (j.contains("parameters")) {
    if (StartsWith(command, "maglev fit exponential")) return ResultKind::kFitExponential;
    if (StartsWith(command, "maglev fit semi-empirical")) return ResultKind::kFitSemiEmpirical;
    if (StartsWith(command, "maglev fit inductance-gap")) return ResultKind::kFitInductanceGap;
    if (StartsWith(command, "maglev identify")) return ResultKind::kIdentify;
    return ResultKind::kFit;
  }
  if (StartsWith(command, "maglev roots ") ||
      (j.contains("roots") && j.contains("spectral_abscissa") && j.contains("gains")))
    return ResultKind::kRoots;  // by its command, so that a missing key is named when read
  if (j.contains("A_e") && j.contains("B_e") && j.contains("rho") && j.contains("units"))
    return ResultKind::kLcStatic;
  throw UnknownResultKind(path + ": unknown result kind: not the JSON of maglev equilibrium, roots, "
                          "design, fit or identify, and no `parameters` table");
}

}  // namespace

// ---------------------------------------------------------------------------------------

std::string ToJsonText(const FitReport& r) {
  json j = Provenance(r.command, r.inputs);
  json params = json::object();
  for (const FitParameter& p : r.parameters) {
    params[p.name] = {{"value", p.value},
                      {"start", p.start},
                      {"std_error", NumberOrNull(p.std_error)},
                      {"unit", p.unit},
                      {"fixed", p.fixed},
                      {"identifiable", p.identifiable}};
    if (!p.at_bound.empty()) params[p.name]["at_bound"] = p.at_bound;
  }
  j["parameters"] = params;
  json derived = json::object();
  for (const DerivedQuantity& d : r.derived)
    derived[d.name] = {{"value", d.value}, {"std_error", NumberOrNull(d.std_error)}, {"unit", d.unit}};
  j["derived"] = derived;
  json matrix = json::array();
  for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < r.correlation.cols(); ++b) row.push_back(NumberOrNull(r.correlation(a, b)));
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
    if (c.fit_percent) channels.back()["fit_percent"] = *c.fit_percent;
    if (c.goodness) {
      const ChannelGoodness& g = *c.goodness;
      channels.back()["goodness"] = {{"alpha", g.alpha},
                                     {"dof", g.dof},
                                     {"chi2_p_value", NumberOrNull(g.chi2_p_value)},
                                     {"noise_ratio", NumberOrNull(g.noise_ratio)},
                                     {"noise_ratio_limit", NumberOrNull(g.noise_ratio_limit)},
                                     {"lags", g.lags},
                                     {"band", g.band},
                                     {"max_autocorrelation", g.max_autocorrelation},
                                     {"autocorrelation", g.autocorrelation},
                                     {"lags_outside_band", g.lags_outside_band},
                                     {"whiteness_p", g.whiteness_p},
                                     {"input_max_correlation", NumberOrNull(g.input_max_correlation)},
                                     {"input_p", NumberOrNull(g.input_p)},
                                     {"misfit", g.misfit},
                                     {"reason", g.reason}};
    }
  }
  j["statistics"] = {{"initial_cost", r.initial_cost},
                     {"final_cost", r.final_cost},
                     {"residuals", r.residuals},
                     {"residual_variance", NumberOrNull(r.residual_variance)},
                     {"seconds", r.seconds},
                     {"channels", channels}};
  if (r.integration_shift) j["statistics"]["integration_shift"] = *r.integration_shift;
  j["termination"] = {{"type", r.termination},
                      {"converged", r.converged},
                      {"message", r.message},
                      {"iterations", r.iterations}};
  json warnings = json::array();
  for (const IdentifiabilityWarning& w : r.identifiability)
    warnings.push_back({{"kind", w.kind}, {"parameters", w.parameters}, {"message", w.message}, {"remedy", w.remedy}});
  j["identifiability"] = warnings;
  if (r.directions) {
    const FitDirections& d = *r.directions;
    json list = json::array();
    for (const FitDirection& v : d.directions)
      list.push_back({{"combination", v.combination},
                      {"components", v.components},
                      {"exponents", v.exponents},
                      {"std_error", NumberOrNull(v.std_error)},
                      {"combination_std_error", NumberOrNull(v.combination_std_error)},
                      {"poorly_determined", v.poorly_determined}});
    j["directions"] = {{"parameters", d.parameters}, {"scale", d.scale}, {"threshold", d.threshold}, {"list", list}};
  }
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
  if (r.intervals) {
    const FitIntervals& iv = *r.intervals;
    json list = json::object();
    for (const ConfidenceInterval& c : iv.intervals) list[c.name] = {c.lower, c.upper};
    j["intervals"] = {{"noise_model", iv.noise_model},
                      {"sigma", NumberOrNull(iv.sigma)},
                      {"dof", iv.dof},
                      {"level", iv.level},
                      {"distribution", iv.distribution},
                      {"quantile", iv.quantile},
                      {"chi2", NumberOrNull(iv.chi2)},
                      {"chi2_per_dof", NumberOrNull(iv.chi2_per_dof)},
                      {"chi2_p_value", NumberOrNull(iv.chi2_p_value)},
                      {"bounds", list}};
  }
  if (!r.profiles.parameters.empty()) j["profiles"] = ProfilesJson(r.profiles);
  if (!r.fitted_traces.empty()) {
    json traces = json::object();
    for (const auto& [measured, fitted] : r.fitted_traces) traces[measured] = fitted;
    j["fitted_traces"] = traces;
  }
  return Text(j);
}

std::string ToJsonText(const RingEquilibriumResult& r) {
  json all = json::array();
  for (const RingEquilibrium& eq : r.equilibria) all.push_back(EquilibriumJson(eq));
  json j = {{"equilibria", all}, {"model", r.model}};
  j.update(Provenance(r.command, r.inputs));
  return Text(j);
}

std::string ToJsonText(const TunedLcStaticResult& r) {
  json j, units;
  for (const StaticStateMember& m : StaticStateMembers()) {
    j[m.name] = r.state.*m.field;
    units[m.name] = m.unit;
  }
  j["units"] = units;
  j["model"] = r.model;
  j.update(Provenance(r.command, r.inputs));
  return Text(j);
}

std::string ToJsonText(const RootsResult& r) {
  json j = ModesJson(r.modes, r.gains);
  j["gains"] = r.gains ? GainsJson(*r.gains) : json(nullptr);
  j["model"] = r.model;
  j.update(Provenance(r.command, r.inputs));
  return Text(j);
}

std::string ToJsonText(const DesignResult& r) {
  const GainDesignResult& s = r.search;
  json j = SignJson(s.by_sign.at(s.best));
  j["by_sign"] = json::array();
  for (const SignDesign& d : s.by_sign) j["by_sign"].push_back(SignJson(d));
  j["parameter_sets"] = s.parameter_sets;
  j["seconds"] = s.seconds;
  j["model"] = r.model;
  if (r.robust_from) {
    json sets = json::array();
    for (const std::vector<double>& set : r.robust_from->sets) {
      json values;
      for (size_t k = 0; k < r.robust_from->names.size(); ++k) values[r.robust_from->names[k]] = set.at(k);
      sets.push_back(values);
    }
    j["robust_from"] = {{"results", r.robust_from->results}, {"samples", r.robust_from->samples}, {"sets", sets}};
  }
  j.update(Provenance(r.command, r.inputs));
  j["seed"] = r.seed;
  j["nominal_gains"] = ModesJson(r.nominal_modes, r.nominal_gains);
  j["nominal_gains"].update(GainsJson(r.nominal_gains));
  if (r.verify) j["verify"] = VerificationJson(*r.verify);
  j["model_sign"] = r.model_sign;
  j["goals"] = {{"max_Ms", Extended(r.goals.max_Ms)}, {"min_gain_margin_db", Extended(r.goals.min_gain_margin_db)},
                {"min_phase_margin_deg", Extended(r.goals.min_phase_margin_deg)},
                {"max_noise_gain", Extended(r.goals.max_noise_gain)}};
  j["checks"] = GoalChecksJson(r.checks);
  j["status"] = r.failure.empty() ? "ok" : "failed";
  if (!r.failure.empty()) j["failure"] = r.failure;
  return Text(j);
}

namespace {

json BallGainsJson(const BallGains& g) { return {{"Kp", g.Kp}, {"Ki", g.Ki}, {"Kd", g.Kd}, {"Tf", g.Tf}, {"Tr", g.Tr}}; }

json BallPolesJson(const BallPoleSummary& p) {
  json j = {{"spectral_radius", NumberOrNull(p.spectral_radius)},
            {"min_damping", NumberOrNull(p.min_damping)},
            {"dominant", Pair(p.dominant)},
            {"dominant_abs_s", NumberOrNull(p.dominant_abs_s)}};
  json z = json::array();
  for (const cd& pole : p.poles) z.push_back(Pair(pole));
  j["poles_z"] = z;
  if (!p.problem.empty()) j["problem"] = p.problem;
  return j;
}

json BallPredictionJson(const BallStepPrediction& p) {
  return {{"overshoot", Extended(p.overshoot)}, {"settling_time", Extended(p.settling_time)},
          {"u_min", Extended(p.u_min)}, {"u_max", Extended(p.u_max)}, {"peak_drive", Extended(p.peak_drive)}};
}

json BallStepJson(const BallStepCheck& k) {
  json j = {{"r_from", k.r_from}, {"r_to", k.r_to}, {"t_step", k.t_step}, {"window", k.window},
            {"u_min", NumberOrNull(k.u_min)}, {"u_max", NumberOrNull(k.u_max)},
            {"peak_drive", NumberOrNull(k.peak_drive)}, {"within_limits", k.within_limits},
            {"overshoot", Extended(k.overshoot)}, {"settling_time", Extended(k.settling_time)},
            {"predicted", BallPredictionJson(k.predicted)}};
  if (!k.problem.empty()) j["problem"] = k.problem;
  return j;
}

}  // namespace

std::string ToJsonText(const BallDesignResult& r) {
  json j;
  j["system"] = "ball_levitator";
  j["model"] = r.model;
  j["gains"] = BallGainsJson(r.gains);
  j["design_poles"] = BallPolesJson(r.poles);
  j["worst_spectral_radius"] = NumberOrNull(r.worst_radius);
  j["worst_damping"] = NumberOrNull(r.worst_damping);
  j["model_gains"] = BallGainsJson(r.model_gains);
  j["model_poles"] = BallPolesJson(r.model_poles);
  j["model_worst_spectral_radius"] = NumberOrNull(r.model_worst_radius);
  j["model_margins"] = MarginsJson(r.model_margins);
  j["margins"] = MarginsJson(r.margins);
  j["worst_margins"] = MarginsJson(r.worst_margins);
  const BallGoals& g = r.goals;
  j["goals"] = {{"max_overshoot", Extended(g.max_overshoot)}, {"max_Ms", Extended(g.max_Ms)},
                {"min_gain_margin_db", Extended(g.min_gain_margin_db)},
                {"min_phase_margin_deg", Extended(g.min_phase_margin_deg)},
                {"max_noise_gain", Extended(g.max_noise_gain)}, {"min_damping", Extended(g.min_damping)},
                {"bandwidth_fraction", Extended(g.bandwidth_fraction)}};
  j["constraints"] = {{"origin_radius", r.origin_radius}, {"bandwidth_limit", Extended(r.bandwidth_limit)},
                      {"operating_gap", r.operating_gap}, {"Ts", r.Ts},
                      {"overshoot_target", Extended(r.overshoot_target)}, {"tightenings", r.tightenings}};
  j["worst_step_overshoot"] = Extended(r.worst_overshoot);
  j["predicted_step_overshoot"] = Extended(r.predicted_overshoot);
  j["steps"] = json::array();
  for (const BallStepCheck& k : r.steps) j["steps"].push_back(BallStepJson(k));
  j["checks"] = GoalChecksJson(r.checks);
  if (r.verify) {
    const BallVerification& v = *r.verify;
    json steps = json::array();
    for (const BallStepCheck& k : v.steps) steps.push_back(BallStepJson(k));
    j["verify"] = {{"steps", steps},
                   {"overshoot", Extended(v.overshoot)},
                   {"settling_time", Extended(v.settling_time)},
                   {"measured_decay_per_sample", Extended(v.measured_decay)},
                   {"predicted_decay_per_sample", Extended(v.predicted_decay)},
                   {"fit_samples", v.fit_samples},
                   {"decay_tolerance", v.decay_tolerance},
                   {"measured_margins", MarginsJson(v.measured_margins)},
                   {"checks", GoalChecksJson(v.checks)},
                   {"passes", v.passes}};
  }
  j["parameter_sets"] = r.parameter_sets;
  if (!r.robust_from.empty()) {
    json sets = json::array();
    for (const std::vector<double>& set : r.robust_sets) {
      json values;
      for (size_t k = 0; k < r.robust_names.size(); ++k) values[r.robust_names[k]] = set.at(k);
      sets.push_back(values);
    }
    j["robust_from"] = {{"results", r.robust_from}, {"samples", r.robust_sets.size()}, {"sets", sets}};
  }
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j.update(Provenance(r.command, r.inputs));
  j["seed"] = r.seed;
  j["status"] = r.failure.empty() ? "ok" : "failed";
  if (!r.failure.empty()) j["failure"] = r.failure;
  return Text(j);
}

std::string ToJsonText(const PlanResult& r) {
  json j;
  j["model"] = r.model;
  j["from"] = r.from;
  j["free"] = r.free;
  j["verify"] = r.verify;
  j["seed"] = r.seed;
  j["candidates"] = json::array();
  for (const PlannedCandidate& c : r.candidates) j["candidates"].push_back(PlannedCandidateJson(c));
  j["best"] = {{"D", r.candidates.at(r.Best("D")).name},
               {"A", r.candidates.at(r.Best("A")).name},
               {"E", r.candidates.at(r.Best("E")).name}};
  if (r.search) {
    const PlanSearch& s = *r.search;
    j["search"] = {{"criterion", s.criterion},       {"method", s.method},
                   {"evaluations", s.evaluations},   {"choices", s.choices},
                   {"chosen", s.chosen},             {"peak_current", NumberOrNull(s.peak_current)},
                   {"peak_height", NumberOrNull(s.peak_height)}, {"candidate_toml", s.candidate_toml}};
    if (std::isfinite(s.min_gap)) j["search"]["min_gap"] = s.min_gap, j["search"]["max_gap"] = s.max_gap;
  }
  j.update(Provenance(r.command, r.inputs));
  return Text(j);
}

const char* KindName(ResultKind kind) {
  switch (kind) {
    case ResultKind::kRingEquilibrium: return "ring_equilibrium";
    case ResultKind::kLcStatic: return "lc_static";
    case ResultKind::kRoots: return "roots";
    case ResultKind::kDesign: return "design";
    case ResultKind::kBallDesign: return "ball_design";
    case ResultKind::kFitExponential: return "fit_exponential";
    case ResultKind::kFitSemiEmpirical: return "fit_semi_empirical";
    case ResultKind::kFitInductanceGap: return "fit_inductance_gap";
    case ResultKind::kIdentify: return "identify";
    case ResultKind::kPlan: return "plan";
    case ResultKind::kFit: return "fit";
  }
  return "unknown";
}

bool IsFitKind(ResultKind kind) {
  return kind == ResultKind::kFitExponential || kind == ResultKind::kFitSemiEmpirical ||
         kind == ResultKind::kFitInductanceGap || kind == ResultKind::kIdentify || kind == ResultKind::kFit;
}

ResultsDocument ReadResults(const std::string& path) {
  const json j = ParseFile(path);
  ResultsDocument doc;
  doc.path = path;
  doc.kind = Classify(path, j);
  const Node root(j, "", path);
  if (j.is_object()) {
    doc.command = root.StrOr("command", "");
    doc.version = root.StrOr("version", "");
    doc.inputs = ReadInputs(root);
  }
  switch (doc.kind) {
    case ResultKind::kRingEquilibrium: {
      // {command, ..., equilibria: [...]}, or the bare array of maglev before 2026-12-12.
      RingEquilibriumResult& r = doc.ring_equilibrium;
      if (j.is_object()) ReadRun(root, doc.inputs, &r);
      for (const Node& e : (j.is_array() ? root : root.At("equilibria")).Elements())
        r.equilibria.push_back(ReadEquilibrium(e));
      break;
    }
    case ResultKind::kLcStatic: {
      ReadRun(root, doc.inputs, &doc.lc_static);
      TunedLcStatic& s = doc.lc_static.state;
      for (const StaticStateMember& m : StaticStateMembers()) s.*m.field = root.At(m.name).Num();
      break;
    }
    case ResultKind::kRoots: {
      ReadRun(root, doc.inputs, &doc.roots);
      if (!root.At("gains").raw().is_null()) doc.roots.gains = ReadGains(root.At("gains"));
      doc.roots.modes = ReadModes(root);
      break;
    }
    case ResultKind::kDesign: doc.design = ReadDesign(root, doc.inputs); break;
    case ResultKind::kBallDesign: doc.ball_design = ReadBallDesign(root, doc.inputs); break;
    case ResultKind::kPlan: doc.plan = ReadPlan(root, doc.inputs); break;
    default: {
      doc.fit = ReadFit(root, doc.inputs, &doc.fit_sections);
      // The curve a curve fit describes needs all of its parameters.
      for (const char* name : CurveParameters(doc.kind))
        root.At("parameters").At(name);  // InputError "parameters.<name>: missing"
      break;
    }
  }
  return doc;
}

std::string ToJsonText(const Baseline& b) {
  json j;
  j["format"] = "maglev-baseline-1";
  j["version"] = MAGLEV_VERSION;
  j["results"] = json::array();
  for (const BaselineResultEntry& r : b.results)
    j["results"].push_back({{"file", r.file}, {"kind", r.kind}, {"command", r.command}, {"fnv1a64", r.fnv1a64}});
  j["quantities"] = json::array();
  for (const BaselineQuantity& q : b.quantities)
    j["quantities"].push_back({{"key", q.key}, {"value", q.value ? json(*q.value) : json(nullptr)}, {"unit", q.unit}});
  return Text(j);
}

Baseline ReadBaseline(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) throw InputError(path + ": cannot be read (missing baseline file or no permission)");
  const json j = ParseFile(path);
  if (!j.is_object() || !j.contains("format") || j["format"] != "maglev-baseline-1" ||
      !j.contains("quantities") || !j["quantities"].is_array())
    throw InputError(path + ": not a maglev baseline (expected \"format\": \"maglev-baseline-1\" "
                            "and a `quantities` array; write one with maglev report --write-baseline)");
  const Node root(j, "", path);
  Baseline b;
  b.file = path;
  if (root.Has("results"))
    for (const Node& r : root.At("results").Elements())
      b.results.push_back({r.StrOr("file", ""), r.StrOr("kind", ""), r.StrOr("command", ""), r.StrOr("fnv1a64", "")});
  for (const Node& q : root.At("quantities").Elements())
    b.quantities.push_back({q.At("key").Str(), q.At("value").OptNum(), q.StrOr("unit", "")});
  return b;
}

}  // namespace maglev
