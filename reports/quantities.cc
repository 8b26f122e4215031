#include "reports/quantities.h"

#include <filesystem>
#include <sstream>

namespace maglev::reports {
namespace {

using nlohmann::json;

class Collector {
 public:
  explicit Collector(std::string label) : label_(std::move(label)) {}

  void Add(const std::string& name, const json& value, const std::string& unit) {
    Quantity q{label_ + ":" + name, std::nullopt, unit};
    if (value.is_boolean()) {
      q.value = value.get<bool>() ? 1.0 : 0.0;
      q.unit = "bool";
    } else if (value.is_number()) {
      q.value = value.get<double>();
    } else if (!value.is_null()) {
      return;  // text: nothing to compare
    }
    out_.push_back(std::move(q));
  }
  // The members of `object` listed in `keys`, with their units, under `prefix`.
  void AddMembers(const std::string& prefix, const json& object,
                  const std::vector<std::pair<const char*, const char*>>& keys) {
    if (!object.is_object()) return;
    for (const auto& [key, unit] : keys)
      if (object.contains(key)) Add(prefix + key, object[key], unit);
  }
  std::vector<Quantity> Take() { return std::move(out_); }

 private:
  std::string label_;
  std::vector<Quantity> out_;
};

std::string Number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void FitQuantities(const json& j, Collector& c) {
  for (const auto& [name, p] : j["parameters"].items()) {
    if (p.value("fixed", false)) continue;  // an input, not a result
    const std::string unit = p.value("unit", std::string());
    c.Add(name, p["value"], unit);
    if (p.contains("std_error")) c.Add(name + ".std_error", p["std_error"], unit);
  }
  if (j.contains("derived") && j["derived"].is_object()) {
    for (const auto& [name, d] : j["derived"].items()) {
      if (!d.is_object()) continue;
      const std::string unit = d.value("unit", std::string());
      if (d.contains("value")) c.Add(name, d["value"], unit);
      if (d.contains("std_error")) c.Add(name + ".std_error", d["std_error"], unit);
    }
  }
  if (j.contains("statistics") && j["statistics"].is_object()) {
    const json& s = j["statistics"];
    c.AddMembers("", s, {{"final_cost", ""}, {"residual_variance", ""}});
    if (s.contains("channels") && s["channels"].is_array()) {
      for (const json& ch : s["channels"]) {
        if (!ch.is_object()) continue;
        const std::string source = ch.value("source", std::string());
        const std::string prefix = "channel[" + std::filesystem::path(source).filename().string() + ":" +
                                   ch.value("channel", std::string()) + "].";
        const std::string unit = ch.value("unit", std::string());
        c.AddMembers(prefix, ch, {{"rms_residual", unit.c_str()}, {"relative_l2", ""}});
      }
    }
  }
  if (j.contains("termination") && j["termination"].is_object())
    c.AddMembers("", j["termination"], {{"converged", "bool"}});
}

void RootsQuantities(const std::string& prefix, const json& j, Collector& c) {
  c.AddMembers(prefix, j, {{"spectral_abscissa", "1/s"}, {"stable", "bool"},
                           {"min_slow_damping", ""}});
  if (j.contains("dominant_pair") && j["dominant_pair"].is_object())
    c.AddMembers(prefix + "dominant_pair.", j["dominant_pair"],
                 {{"re", "1/s"}, {"frequency_hz", "Hz"}, {"damping_ratio", ""}});
}

void DesignQuantities(const json& j, Collector& c) {
  if (j["by_sign"].is_array()) {
    for (const json& d : j["by_sign"]) {
      if (!d.is_object() || !d.contains("sign")) continue;
      const int sign = d["sign"].get<int>();
      const std::string prefix = std::string("sign") + (sign > 0 ? "+" : "") +
                                 std::to_string(sign) + ".";
      c.AddMembers(prefix, d, {{"feasible", "bool"}, {"Kp", "V/A^2"}, {"T", "s"}, {"n", ""},
                               {"nominal_spectral_abscissa", "1/s"},
                               {"worst_min_slow_damping", ""}});
      RootsQuantities(prefix, d, c);
    }
  }
  if (j.contains("nominal_gains")) RootsQuantities("nominal_gains.", j["nominal_gains"], c);
  if (j.contains("verify"))
    c.AddMembers("verify.", j["verify"],
                 {{"predicted_decay_rate", "1/s"}, {"predicted_frequency_hz", "Hz"},
                  {"measured_decay_rate", "1/s"}, {"measured_frequency_hz", "Hz"},
                  {"decays", "bool"}});
}

void EquilibriumQuantities(const json& j, Collector& c) {
  for (const json& e : j) {
    const std::string prefix = "V_rms=" + Number(e["V_rms"].get<double>()) + ".";
    c.AddMembers(prefix, e,
                 {{"z0_perturbation", "m"}, {"z0_periodic", "m"}, {"i1_rms", "A"},
                  {"i2_rms", "A"}, {"i1_rms_exact", "A"}, {"i2_rms_exact", "A"},
                  {"mean_force", "N"}, {"mean_force_exact", "N"}, {"ripple_amplitude", "m"}});
  }
}

void LcStaticQuantities(const json& j, Collector& c) {
  for (const auto& [name, unit] : j["units"].items())
    if (j.contains(name) && unit.is_string()) c.Add(name, j[name], unit.get<std::string>());
}

}  // namespace

std::vector<Quantity> ExtractQuantities(const ResultFile& r) {
  Collector c(r.label);
  switch (r.kind) {
    case ResultKind::kRingEquilibrium: EquilibriumQuantities(r.json, c); break;
    case ResultKind::kLcStatic: LcStaticQuantities(r.json, c); break;
    case ResultKind::kRoots: RootsQuantities("", r.json, c); break;
    case ResultKind::kDesign: DesignQuantities(r.json, c); break;
    case ResultKind::kFitExponential:
    case ResultKind::kFitSemiEmpirical:
    case ResultKind::kFitInductanceGap:
    case ResultKind::kIdentify:
    case ResultKind::kFit: FitQuantities(r.json, c); break;
  }
  return c.Take();
}

}  // namespace maglev::reports
