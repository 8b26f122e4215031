#include "identify/lc_sensitivity.h"

#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>

#include "common/errors.h"
#include "tuned_lc/dynamics.h"

namespace maglev::identify {
namespace {

constexpr int kStates = 4;
using Jet = ceres::Jet<double, kNumLcSlots>;

// Index of S_ij = ∂y_i/∂θ_j in the augmented state (y, S column by column).
constexpr size_t SensIndex(size_t i, size_t j) { return kStates + i + kStates * j; }

}  // namespace

LcSensitivityResult SimulateLcSensitivities(const TunedLcParameters& params,
                                            const std::vector<int>& free_slots,
                                            const std::function<double(double)>& supply,
                                            double gap_offset, const std::vector<double>& times,
                                            const OdeOptions& ode_in, bool sensitivities) {
  const size_t P = free_slots.size();
  if (P > static_cast<size_t>(kNumLcSlots))
    throw std::logic_error("SimulateLcSensitivities: too many free parameters");
  if (times.empty()) throw std::logic_error("SimulateLcSensitivities: no output times");
  const bool with_sens = sensitivities && P > 0;
  const size_t n = with_sens ? kStates * (1 + P) : kStates;

  const TunedLcDynamics<double> d = MakeTunedLcDynamics<double>(params);
  const TunedLcOrbit<double> orbit = TunedLcEquilibriumOrbit(d);
  // Parameters as Jets: ∂p_slot/∂θ_j = p_slot for free slot j (θ = log p).
  TunedLcDynamics<Jet> dj = MakeTunedLcDynamics<Jet>(params);
  for (size_t j = 0; j < P; ++j) {
    const size_t slot = static_cast<size_t>(free_slots[j]);
    dj.p[slot].v[static_cast<int>(j)] = d.p[slot];
  }
  const TunedLcOrbit<Jet> orbit_j = TunedLcEquilibriumOrbit(dj);

  auto load_jets = [&](const double* X, Jet* yj) {
    for (size_t i = 0; i < kStates; ++i) {
      yj[i] = Jet(X[i]);
      for (size_t j = 0; j < P; ++j) yj[i].v[static_cast<int>(j)] = X[SensIndex(i, j)];
    }
  };

  OdeIntegrator::Problem problem;
  problem.num_states = n;
  problem.rhs = [&](double t, const double* X, double* Xdot) {
    const double u = supply(t);
    if (!with_sens) {
      TunedLcRhs(d, orbit.x_0, u, X, Xdot);
      return;
    }
    Jet yj[kStates], fj[kStates];
    load_jets(X, yj);
    TunedLcRhs(dj, orbit_j.x_0, Jet(u), yj, fj);
    for (size_t i = 0; i < kStates; ++i) {
      Xdot[i] = fj[i].a;
      for (size_t j = 0; j < P; ++j) Xdot[SensIndex(i, j)] = fj[i].v[static_cast<int>(j)];
    }
  };
  OdeOptions ode = ode_in;
  ode.method = OdeMethod::kAdams;
  const double amplitude = std::fabs(orbit.A_e) + std::fabs(orbit.B_e);
  const double scale[kStates] = {amplitude / d.omega, orbit.L_e * amplitude, d.x_e, d.x_e * 1.0};
  ode.atol.clear();
  for (size_t b = 0; b < n / kStates; ++b)  // S_ij carries the unit of y_i
    for (size_t i = 0; i < kStates; ++i) ode.atol.push_back(ode_in.rtol * scale[i]);
  if (!(ode.max_step > 0.0)) ode.max_step = 2.0 * M_PI / (20.0 * d.omega);  // as SimulateTunedLc
  OdeIntegrator integrator(std::move(problem), ode);

  // Initial state and its sensitivities from the orbit at t0.
  const double t0 = times.front();
  std::vector<double> X(n, 0.0);
  {
    Jet yj[kStates];
    TunedLcOrbitState(dj, orbit_j, t0, Jet(params.x_e + gap_offset), yj);
    for (size_t i = 0; i < kStates; ++i) {
      X[i] = yj[i].a;
      if (with_sens)
        for (size_t j = 0; j < P; ++j) X[SensIndex(i, j)] = yj[i].v[static_cast<int>(j)];
    }
  }
  integrator.Reset(t0, X.data());

  LcSensitivityResult result;
  result.num_free = P;
  result.outputs.reserve(times.size() * kNumLcOutputs);
  if (with_sens) result.sensitivities.reserve(times.size() * kNumLcOutputs * P);
  double t = t0;
  for (double tk : times) {
    if (tk > t) integrator.AdvanceTo(tk, &t, X.data());
    if (!(X[2] > 0.0))
      throw SolverError("tuned-LC model: the gap closed (x <= 0) at t = " + std::to_string(t) + " s");
    // i = lambda / L(x) and x, with their derivatives through the state and parameter Jets.
    Jet yj[kStates];
    if (with_sens) load_jets(X.data(), yj);
    else for (size_t i = 0; i < kStates; ++i) yj[i] = Jet(X[i]);
    const Jet i = TunedLcCurrent(dj, yj);
    result.outputs.push_back(i.a);
    result.outputs.push_back(X[2]);
    if (with_sens) {
      for (size_t j = 0; j < P; ++j) result.sensitivities.push_back(i.v[static_cast<int>(j)]);
      for (size_t j = 0; j < P; ++j) result.sensitivities.push_back(X[SensIndex(2, j)]);
    }
  }
  result.statistics = integrator.Statistics();
  return result;
}

}  // namespace maglev::identify
