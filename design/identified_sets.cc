#include "design/identified_sets.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "results/results_json.h"
#include "tuned_lc/dynamics.h"

namespace maglev::design {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw InputError(path + ": --robust-from: " + why);
}

}  // namespace

IdentifiedUncertainty ReadIdentifiedUncertainty(const std::string& path, const std::string& system,
                                                const std::string& hint, const IdentifiedSlotLookup& lookup) {
  ResultsDocument doc;
  try {
    doc = ReadResults(path);
  } catch (const UnknownResultKind& e) {
    Fail(path, std::string("not the results of `maglev identify` (") + e.what() + ")");
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (--robust-from)");
  }
  if (doc.kind != ResultKind::kIdentify)
    Fail(path, std::string("not the results of `maglev identify` (no command \"maglev identify ...\" with "
               "parameters; a ") + KindName(doc.kind) + " result)");
  const FitReport& fit = doc.fit;
  IdentifiedUncertainty u;
  u.source = path;
  for (const FitParameter& p : fit.parameters) {
    const std::optional<IdentifiedSlot> slot = lookup(p.name);
    if (!slot) Fail(path, "parameter '" + p.name + "' is not a " + system + " parameter" + hint);
    if (p.fixed) continue;
    if (!p.std_error || !std::isfinite(*p.std_error))
      Fail(path, "free parameter '" + p.name + "' has no standard error (not identifiable); fix it "
                 "in the identification or measure what determines it");
    if (std::fabs(slot->model_value - p.value) > 1e-9 * std::fabs(p.value)) {
      std::ostringstream os;
      os.precision(10);
      os << "the fitted " << p.name << " = " << p.value << " differs from the model's " << slot->model_value
         << "; design from the fitted model (maglev identify --out-model)";
      Fail(path, os.str());
    }
    u.slots.push_back(slot->slot);
    u.names.push_back(p.name);
    u.value.push_back(p.value);
    u.std_error.push_back(*p.std_error);
    u.log_coordinate.push_back(slot->log_coordinate);
  }
  if (u.slots.empty()) Fail(path, "the identification has no free parameter");
  const auto n = static_cast<Eigen::Index>(u.slots.size());
  u.correlation = Eigen::MatrixXd::Identity(n, n);
  if (n > 1) {
    const std::vector<std::string>& names = fit.correlation_names;
    if (names.size() != u.names.size())
      Fail(path, "the correlation matrix does not list the free parameters");
    std::vector<Eigen::Index> at;  // row of each free parameter in the recorded matrix
    for (const std::string& name : u.names) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) Fail(path, "the correlation matrix lacks '" + name + "'");
      at.push_back(static_cast<Eigen::Index>(it - names.begin()));
    }
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) {
        const double rho = fit.correlation(at[static_cast<size_t>(a)], at[static_cast<size_t>(b)]);
        if (!std::isfinite(rho)) Fail(path, "the correlation matrix has a missing entry");
        u.correlation(a, b) = rho;
      }
  }
  // A correlation matrix is symmetric, has a unit diagonal and is positive semidefinite (to
  // rounding: the identification writes it to 17 digits); anything else draws nonsense sets.
  const Eigen::MatrixXd& rho = u.correlation;
  for (Eigen::Index a = 0; a < n; ++a) {
    const std::string pa = u.names[static_cast<size_t>(a)];
    if (std::fabs(rho(a, a) - 1.0) > 1e-9) {
      std::ostringstream os;
      os << "the correlation matrix's diagonal entry of '" << pa << "' is " << rho(a, a) << ", not 1";
      Fail(path, os.str());
    }
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const std::string pb = u.names[static_cast<size_t>(b)];
      if (std::fabs(rho(a, b) - rho(b, a)) > 1e-9) {
        std::ostringstream os;
        os << "the correlation matrix is not symmetric: (" << pa << ", " << pb << ") = " << rho(a, b) << " but ("
           << pb << ", " << pa << ") = " << rho(b, a);
        Fail(path, os.str());
      }
      if (std::fabs(rho(a, b)) > 1.0 + 1e-9) {
        std::ostringstream os;
        os << "the correlation of '" << pa << "' and '" << pb << "' is " << rho(a, b) << ", outside [-1, 1]";
        Fail(path, os.str());
      }
    }
  }
  if (n > 1) {
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(rho, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (smallest < -1e-8) {
      std::ostringstream os;
      os << "the correlation matrix is not positive semidefinite (smallest eigenvalue " << smallest
         << "): no distribution has these correlations";
      Fail(path, os.str());
    }
  }
  return u;
}

IdentifiedUncertainty ReadIdentifiedUncertainty(const std::string& path, const TunedLcParameters& nominal) {
  return ReadIdentifiedUncertainty(path, "tuned_lc", " (a thomson_ring fit?)",
                                   [&](const std::string& name) -> std::optional<IdentifiedSlot> {
                                     for (const TunedLcSlotInfo& s : kTunedLcSlots)
                                       if (name == s.name) return IdentifiedSlot{s.slot, TunedLcSlotValue(nominal, s.slot), true};
                                     return std::nullopt;
                                   });
}

std::vector<std::vector<double>> DrawIdentifiedValues(const IdentifiedUncertainty& u, int count, uint64_t seed) {
  const auto n = static_cast<Eigen::Index>(u.slots.size());
  // ρ = V Λ Vᵀ; the square root V Λ^½ also serves a singular ρ (|ρ| → 1), where Cholesky fails.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(u.correlation);
  const Eigen::MatrixXd root =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<double>> draws;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd z(n);
    for (Eigen::Index i = 0; i < n; ++i) z(i) = normal(rng);
    const Eigen::VectorXd w = root * z;
    std::vector<double> values;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto j = static_cast<size_t>(i);
      const double p = u.value[j], s = u.std_error[j];
      values.push_back(u.log_coordinate[j] ? p * std::exp(s / p * w(i)) : p + s * w(i));
    }
    draws.push_back(std::move(values));
  }
  return draws;
}

std::vector<TunedLcParameters> DrawParameterSets(const TunedLcParameters& nominal,
                                                 const IdentifiedUncertainty& u, int count,
                                                 uint64_t seed) {
  std::vector<TunedLcParameters> sets;
  const std::vector<std::vector<double>> draws = DrawIdentifiedValues(u, count, seed);
  for (size_t k = 0; k < draws.size(); ++k) {
    TunedLcParameters p = nominal;
    for (size_t j = 0; j < u.slots.size(); ++j) TunedLcSlotValue(p, u.slots[j]) = draws[k][j];
    if (const std::string why = p.Check(); !why.empty())
      throw InputError(u.source + ": --robust-from: draw " + std::to_string(k + 1) +
                       " leaves the physical region (" + why +
                       "); the identification is too uncertain to design against");
    sets.push_back(p);
  }
  return sets;
}

IdentifiedSets DrawIdentifiedSets(const std::string& results_path, const TunedLcParameters& nominal,
                                  int samples, uint64_t seed) {
  const IdentifiedUncertainty u = ReadIdentifiedUncertainty(results_path, nominal);
  IdentifiedSets out{DrawParameterSets(nominal, u, samples, seed), {results_path, samples, u.names, {}}};
  for (const TunedLcParameters& p : out.sets) {
    std::vector<double> values;
    for (int slot : u.slots) values.push_back(TunedLcSlotValue(p, slot));
    out.record.sets.push_back(std::move(values));
  }
  return out;
}

}  // namespace maglev::design
