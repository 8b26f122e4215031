#include "design/identified_sets.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "tuned_lc/dynamics.h"

namespace maglev::design {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw InputError(path + ": --robust-from: " + why);
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot read the file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    Fail(path, std::string("not valid JSON (") + e.what() + ")");
  }
}

}  // namespace

IdentifiedUncertainty ReadIdentifiedUncertainty(const std::string& path,
                                                const TunedLcParameters& nominal) {
  const json j = ReadJson(path);
  if (!j.is_object() || j.value("command", std::string()).rfind("maglev identify", 0) != 0 ||
      !j.contains("parameters") || !j["parameters"].is_object())
    Fail(path, "not the results of `maglev identify` (no command \"maglev identify ...\" with "
               "parameters)");
  IdentifiedUncertainty u;
  u.source = path;
  for (const auto& [name, p] : j["parameters"].items()) {
    const auto slot = std::find_if(kTunedLcSlots.begin(), kTunedLcSlots.end(),
                                   [&](const TunedLcSlotInfo& s) { return name == s.name; });
    if (slot == kTunedLcSlots.end())
      Fail(path, "parameter '" + name + "' is not a tuned_lc parameter (a thomson_ring fit?)");
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number())
      Fail(path, "parameter '" + name + "' has no numeric value");
    if (p.value("fixed", true)) continue;
    if (!p.contains("std_error") || !p["std_error"].is_number())
      Fail(path, "free parameter '" + name + "' has no standard error (not identifiable); fix it "
                 "in the identification or measure what determines it");
    const double value = p["value"].get<double>();
    const double model_value = TunedLcSlotValue(nominal, slot->slot);
    if (std::fabs(model_value - value) > 1e-9 * std::fabs(value)) {
      std::ostringstream os;
      os.precision(10);
      os << "the fitted " << name << " = " << value << " differs from the model's " << model_value
         << "; design from the fitted model (maglev identify --out-model)";
      Fail(path, os.str());
    }
    u.slots.push_back(slot->slot);
    u.names.push_back(name);
    u.value.push_back(value);
    u.std_error.push_back(p["std_error"].get<double>());
  }
  if (u.slots.empty()) Fail(path, "the identification has no free parameter");
  const auto n = static_cast<Eigen::Index>(u.slots.size());
  u.correlation = Eigen::MatrixXd::Identity(n, n);
  if (n > 1) {
    const json& c = j.value("correlation", json::object());
    const json names = c.value("parameters", json::array());
    const json matrix = c.value("matrix", json::array());
    if (names.size() != u.names.size() || matrix.size() != u.names.size())
      Fail(path, "the correlation matrix does not list the free parameters");
    std::vector<Eigen::Index> at;  // row of each free parameter in the JSON matrix
    for (const std::string& name : u.names) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) Fail(path, "the correlation matrix lacks '" + name + "'");
      at.push_back(static_cast<Eigen::Index>(it - names.begin()));
    }
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) {
        const json& rho = matrix.at(static_cast<size_t>(at[static_cast<size_t>(a)]))
                              .at(static_cast<size_t>(at[static_cast<size_t>(b)]));
        if (!rho.is_number()) Fail(path, "the correlation matrix has a missing entry");
        u.correlation(a, b) = rho.get<double>();
      }
  }
  return u;
}

std::vector<TunedLcParameters> DrawParameterSets(const TunedLcParameters& nominal,
                                                 const IdentifiedUncertainty& u, int count,
                                                 uint64_t seed) {
  const auto n = static_cast<Eigen::Index>(u.slots.size());
  // ρ = V Λ Vᵀ; the square root V Λ^½ also serves a singular ρ (|ρ| → 1), where Cholesky fails.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(u.correlation);
  const Eigen::MatrixXd root =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<TunedLcParameters> sets;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd z(n);
    for (Eigen::Index i = 0; i < n; ++i) z(i) = normal(rng);
    const Eigen::VectorXd w = root * z;
    TunedLcParameters p = nominal;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto j = static_cast<size_t>(i);
      TunedLcSlotValue(p, u.slots[j]) = u.value[j] * std::exp(u.std_error[j] / u.value[j] * w(i));
    }
    if (const std::string why = p.Check(); !why.empty())
      throw InputError(u.source + ": --robust-from: draw " + std::to_string(k + 1) +
                       " leaves the physical region (" + why +
                       "); the identification is too uncertain to design against");
    sets.push_back(p);
  }
  return sets;
}

}  // namespace maglev::design
