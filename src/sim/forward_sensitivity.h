// A rig's experiment integrated by CVODES with the forward sensitivities S = ∂x/∂θ of its
// states with respect to the free parameters, all from ceres::Jet evaluations of one
// templated model (Drake's scalar conversion):
//   S' = (∂f/∂x) S + ∂f/∂θ,   S(t0) = ∂x0/∂θ,   ∂y/∂θ = (∂y/∂x) S + ∂y/∂θ.
// For rigs without events (the tuned-LC rig, the test rig of tests/rig/); the jumping ring,
// whose lift-off and landing make S jump, has its own (ring/ring_sensitivity.h).
//
// A System provides, for T = double and T = ceres::Jet:
//   static constexpr size_t kStates, kOutputs;
//   template <typename T> Bound<T> At(const std::vector<T>& p) const;  // p by slot
// where Bound<T> (any type) holds whatever depends on the parameters only and has
//   void Initial(double t0, T* x) const;
//   void Rhs(double t, const T& u, const T* x, T* xdot) const;     // must not throw
//   void Outputs(double t, const T& u, const T* x, T* y) const;    // may throw SolverError
// with u the measured input at t. Include this header only in the rig's own .cc file.
#pragma once

#include <ceres/jet.h>

#include <functional>
#include <stdexcept>
#include <vector>

#include "rig/rig.h"
#include "sim/augmented_state.h"
#include "sim/ode_integrator.h"

namespace maglev {

struct SensitivityRequest {
  std::vector<double> parameters;  // every slot's value, the free ones at the fit's point
  std::vector<int> free_slots;     // slots of the free parameters
  std::vector<double> free_scale;  // dp/dθ of each (ParameterScale)
  // Free initial states (state index, value) in place of System::Initial's; their columns
  // follow the parameters' (S(t0) = ∂x0/∂x0_q = e_q).
  std::vector<std::pair<size_t, double>> initial;
  std::function<double(double t)> input;       // the measured input u(t)
  std::function<double(double t)> input_rate;  // du/dt, for the outputs' rates (null: 0)
  // Integration options; ode.atol has one value per state, and each sensitivity S_ij gets the
  // tolerance of its state x_i (it carries x_i's unit).
  OdeOptions ode;
  bool sensitivities = true;
};

// Outputs (and, if request.sensitivities, their sensitivities and rates
// ẏ = (∂y/∂x) f + (∂y/∂u) u̇, one directional Jet derivative) at `times`, non-decreasing,
// starting at times.front().
// kMaxFree: the Jet width, at least free_slots.size() + initial.size(). Throws SolverError from CVODES or
// from the system's Outputs.
template <int kMaxFree, typename System>
OutputRun IntegrateWithSensitivities(const System& system, const SensitivityRequest& request,
                                     const std::vector<double>& times) {
  using Jet = ceres::Jet<double, kMaxFree>;
  constexpr size_t S = System::kStates, Y = System::kOutputs;
  const size_t P = request.free_slots.size() + request.initial.size();
  if (P > static_cast<size_t>(kMaxFree)) throw std::logic_error("too many free parameters");
  if (times.empty()) throw std::logic_error("no output times");
  const bool with_sens = request.sensitivities && P > 0;
  const size_t n = with_sens ? S * (1 + P) : S;

  const auto at = system.At(request.parameters);
  std::vector<Jet> pj(request.parameters.begin(), request.parameters.end());
  for (size_t j = 0; j < request.free_slots.size(); ++j)
    pj[static_cast<size_t>(request.free_slots[j])].v[static_cast<int>(j)] = request.free_scale[j];
  const auto at_jet = system.At(pj);
  // Constant parameters in the same Jet type: v[0] then carries a time derivative.
  const auto at_rate = system.At(std::vector<Jet>(request.parameters.begin(), request.parameters.end()));

  OdeIntegrator::Problem problem;
  problem.num_states = n;
  problem.rhs = [&](double t, const double* X, double* Xdot) {
    const double u = request.input(t);
    if (!with_sens) {
      at.Rhs(t, u, X, Xdot);
      return;
    }
    Jet xj[S], fj[S];
    LoadAugmented(X, S, P, xj);
    at_jet.Rhs(t, Jet(u), xj, fj);
    StoreAugmented(fj, S, P, Xdot);
  };
  OdeOptions ode = request.ode;
  if (ode.atol.size() != S) throw std::logic_error("IntegrateWithSensitivities: one atol per state");
  for (size_t b = 1; b < n / S; ++b)
    for (size_t i = 0; i < S; ++i) ode.atol.push_back(request.ode.atol[i]);
  OdeIntegrator integrator(std::move(problem), ode);

  const double t0 = times.front();
  std::vector<double> X(n, 0.0);
  {
    Jet xj[S];
    at_jet.Initial(t0, xj);
    for (size_t q = 0; q < request.initial.size(); ++q) {
      const auto [state, value] = request.initial[q];
      if (state >= S) throw std::logic_error("IntegrateWithSensitivities: no such state");
      xj[state] = Jet(value, static_cast<int>(request.free_slots.size() + q));
    }
    StoreAugmented(xj, S, with_sens ? P : 0, X.data());
  }
  integrator.Reset(t0, X.data());

  OutputRun run;
  run.num_outputs = Y;
  run.num_free = with_sens ? P : 0;
  run.values.reserve(times.size() * Y);
  if (with_sens) run.sensitivities.reserve(times.size() * Y * P);
  if (request.sensitivities) run.rates.reserve(times.size() * Y);
  double t = t0;
  for (double tk : times) {
    if (tk > t) integrator.AdvanceTo(tk, &t, X.data());
    const double u = request.input(t);
    if (request.sensitivities) {
      double f[S];
      at.Rhs(t, u, X.data(), f);
      Jet xr[S], yr[Y], ur(u);
      for (size_t i = 0; i < S; ++i) xr[i] = Jet(X[i]), xr[i].v[0] = f[i];
      ur.v[0] = request.input_rate ? request.input_rate(t) : 0.0;
      at_rate.Outputs(t, ur, xr, yr);
      for (size_t c = 0; c < Y; ++c) run.rates.push_back(yr[c].v[0]);
    }
    if (!with_sens) {
      double y[Y];
      at.Outputs(t, u, X.data(), y);
      run.values.insert(run.values.end(), y, y + Y);
      continue;
    }
    Jet xj[S], yj[Y];
    LoadAugmented(X.data(), S, P, xj);
    at_jet.Outputs(t, Jet(u), xj, yj);
    for (size_t c = 0; c < Y; ++c) {
      run.values.push_back(yj[c].a);
      for (size_t j = 0; j < P; ++j) run.sensitivities.push_back(yj[c].v[static_cast<int>(j)]);
    }
  }
  return run;
}

}  // namespace maglev
