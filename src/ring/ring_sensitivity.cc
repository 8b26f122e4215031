#include "ring/ring_sensitivity.h"

#include <ceres/jet.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "common/errors.h"
#include "ring/ring_dynamics.h"
#include "ring/ring_events.h"
#include "sim/augmented_state.h"
#include "sim/dop853.h"

namespace maglev {
namespace {

using StateJet = ceres::Jet<double, kRingStates>;

constexpr size_t SensIndex(size_t i, size_t j) { return SensitivityIndex(kRingStates, i, j); }

// kWidth: the Jet width, at least the number of sensitivity columns (a narrower Jet when no
// initial state is free keeps the usual fit as fast as before).
template <int kWidth>
RingSensitivityResult Simulate(const RingModel& model, const std::vector<int>& free_slots,
                               const std::vector<double>& times, const RingSensitivityOptions& options) {
  using Jet = ceres::Jet<double, kWidth>;
  const size_t P = free_slots.size() + options.initial.size();
  if (times.empty()) throw std::logic_error("SimulateRingSensitivities: no output times");
  const bool with_sens = options.sensitivities && P > 0;
  const size_t n = with_sens ? kRingStates * (1 + P) : kRingStates;
  const RingParameters<double>& p = model.parameters;
  const MzModel& mz = model.mutual_inductance;
  const double omega = model.omega();
  const Supply& supply = model.supply;

  // Parameters as Jets: ∂p_slot/∂θ_j = dp/dθ of the free slot j (p_slot for θ = log p).
  RingParameters<Jet> pj = CastParameters<Jet>(p);
  for (size_t j = 0; j < free_slots.size(); ++j) {
    const size_t slot = static_cast<size_t>(free_slots[j]);
    pj[slot].v[static_cast<int>(j)] = options.free_scale.empty() ? p[slot] : options.free_scale[j];
  }
  if (!options.free_scale.empty() && options.free_scale.size() != free_slots.size())
    throw std::logic_error("SimulateRingSensitivities: one free_scale per free parameter");

  // The initial state and S(t0): rest, or the given states (∂x_i/∂x0_q = 1).
  std::vector<double> X(n, 0.0);
  for (size_t q = 0; q < options.initial.size(); ++q) {
    const auto [state, value] = options.initial[q];
    if (state >= static_cast<size_t>(kRingStates)) throw std::logic_error("SimulateRingSensitivities: no such state");
    X[state] = value;
    if (with_sens) X[SensIndex(state, free_slots.size() + q)] = 1.0;
  }
  RingContact contact = X[kZ] > 0.0 ? RingContact::kFlying : RingContact::kResting;
  if (contact == RingContact::kResting)  // on the coil: z = ż = 0 whatever was given
    for (size_t j = 0; j < n / kRingStates; ++j) X[j * kRingStates + kZ] = X[j * kRingStates + kZdot] = 0.0;

  // The right-hand side of the augmented state X = (x, S): (∂f/∂x) S + ∂f/∂θ from one Jet
  // evaluation, and f from the plain double one, whose rounding differs from the Jets' values:
  // so the states, and with DOP853 the steps, are bit for bit those of the run without S
  // (a profile solve's residual-only trial points rely on it: RigDescription::forward_run_is_exact).
  auto rhs = [&](double t, const double* state, double* rate) {
    const double v = supply.Voltage(t);
    if (with_sens) {
      Jet xj[kRingStates], fj[kRingStates];
      LoadAugmented(state, kRingStates, P, xj);
      RingRhs<Jet>(mz, pj, omega, contact, Jet(v), xj, fj);
      StoreAugmented(fj, kRingStates, P, rate);
    }
    RingRhs<double>(mz, p, omega, contact, v, state, rate);
  };
  auto roots = [&](double, const double* state, double* g) {
    RingEventFunctions<double>(mz, p, omega, contact, state, g);
  };
  const std::vector<int> directions = {-1, -1, -1};
  std::unique_ptr<Dop853Integrator> dop853;
  std::unique_ptr<OdeIntegrator> cvodes;
  if (options.integrator == RingIntegrator::kDop853) {
    // S is carried outside the error test: the steps are those of the plain forward solve, and
    // S is the exact derivative of its discrete solution (src/sim/dop853.h).
    Dop853Integrator::Problem problem;
    problem.num_states = kRingStates;
    problem.num_carried = n - kRingStates;
    problem.rhs = rhs;
    problem.num_roots = kNumRingEvents;
    problem.root_directions = directions;
    problem.roots = roots;
    // Steps stop at the last output time: a measured supply waveform ends there.
    dop853 = std::make_unique<Dop853Integrator>(std::move(problem), options.ode, times.back());
  } else {
    OdeIntegrator::Problem problem;
    problem.num_states = n;
    problem.rhs = rhs;
    // For BDF: the state Jacobian in every diagonal block (the sensitivity equations' own
    // Newton matrix; the coupling ∂(J S)/∂x is left out, which only slows Newton's convergence).
    problem.jacobian = [&](double t, const double* state, double* jac) {
      double j4[kRingStates * kRingStates];
      RingStateJacobian(mz, p, omega, contact, supply.Voltage(t), state, j4);
      std::fill(jac, jac + n * n, 0.0);
      for (size_t b = 0; b < n / kRingStates; ++b)
        for (size_t r = 0; r < kRingStates; ++r)
          for (size_t c = 0; c < kRingStates; ++c)
            jac[(b * kRingStates + r) + n * (b * kRingStates + c)] = j4[r + kRingStates * c];
    };
    problem.num_roots = kNumRingEvents;
    problem.root_directions = directions;
    problem.roots = roots;
    OdeOptions ode = options.ode;
    if (ode.atol.size() == kRingStates && with_sens)  // S_ij carries the unit of x_i
      for (size_t j = 0; j < P; ++j)
        for (size_t i = 0; i < kRingStates; ++i) ode.atol.push_back(options.ode.atol[i]);
    cvodes = std::make_unique<OdeIntegrator>(std::move(problem), ode);
  }
  // The two integrators share Reset / AdvanceTo / Statistics.
  auto reset = [&](double t0, const double* x0) { dop853 ? dop853->Reset(t0, x0) : cvodes->Reset(t0, x0); };
  auto advance = [&](double tout, double* t_reached, double* x, std::vector<int>* fired) {
    return dop853 ? dop853->AdvanceTo(tout, t_reached, x, nullptr, fired)
                  : cvodes->AdvanceTo(tout, t_reached, x, nullptr, fired);
  };

  double t = times.front();
  reset(t, X.data());

  // The sensitivity jump at an event (header comment): g is the event function of the mode
  // before, `reset_zdot` says whether h sets z and ż to zero (landing) or keeps them.
  auto jump = [&](RingContact before, const double* x_minus, bool reset_z, double time) {
    const double v = supply.Voltage(time);
    double f_minus[kRingStates], f_plus[kRingStates];
    RingRhs<double>(mz, p, omega, before, v, x_minus, f_minus);
    RingRhs<double>(mz, p, omega, contact, v, X.data(), f_plus);
    // g_x f⁻ (the event function's rate along the trajectory) with state Jets.
    StateJet xs[kRingStates], gs[kNumRingEvents];
    for (int i = 0; i < kRingStates; ++i) xs[i] = StateJet(x_minus[i], i);
    RingEventFunctions<StateJet>(mz, CastParameters<StateJet>(p), omega, before, xs, gs);
    double gdot = 0.0;
    for (int i = 0; i < kRingStates; ++i) gdot += gs[kTouchdown].v[i] * f_minus[i];
    if (!(std::fabs(gdot) > 0.0)) return;  // grazing contact: τ does not move to first order
    // g_x S⁻ + g_θ with parameter Jets, S⁻ from before the reset.
    std::vector<double> s_minus(X.begin() + kRingStates, X.end());
    Jet xj[kRingStates], gj[kNumRingEvents];
    for (size_t i = 0; i < kRingStates; ++i) {
      xj[i] = Jet(x_minus[i]);
      for (size_t j = 0; j < P; ++j) xj[i].v[static_cast<int>(j)] = s_minus[i + kRingStates * j];
    }
    RingEventFunctions<Jet>(mz, pj, omega, before, xj, gj);
    for (size_t j = 0; j < P; ++j) {
      const double dtau = -gj[kTouchdown].v[static_cast<int>(j)] / gdot;
      for (size_t i = 0; i < kRingStates; ++i) {
        const bool kept = !(reset_z && (i == kZ || i == kZdot));
        const double carried = kept ? s_minus[i + kRingStates * j] + f_minus[i] * dtau : 0.0;
        X[SensIndex(i, j)] = carried - f_plus[i] * dtau;
      }
    }
  };

  RingSensitivityResult result;
  auto handle_event = [&](const std::vector<int>& fired, double time) {
    double x_minus[kRingStates];
    std::copy(X.begin(), X.begin() + kRingStates, x_minus);
    const RingContact before = contact;
    if (contact == RingContact::kFlying) {
      if (fired[kRangeEnd] != 0) {
        std::ostringstream os;
        os << "the ring left the modelled range of M(z) (z <= " << mz.z_max() << " m) at t = "
           << time << " s";
        throw SolverError(os.str());
      }
      if (fired[kTouchdown] == 0) return;  // an apex: nothing changes
      contact = RingLand(mz, p, omega, X.data());
      ++result.landings;
      if (with_sens) jump(before, x_minus, true, time);
    } else {
      if (fired[kTouchdown] == 0) return;
      contact = RingLiftOff(X.data());
      ++result.liftoffs;
      if (!result.liftoff_time) result.liftoff_time = time;
      if (with_sens) jump(before, x_minus, false, time);
    }
    reset(time, X.data());
  };

  OutputRun& run = result.outputs;
  run.num_outputs = kNumRingOutputs;
  run.num_free = with_sens ? P : 0;
  run.values.reserve(times.size() * kNumRingOutputs);
  if (with_sens) run.sensitivities.reserve(times.size() * kNumRingOutputs * P);
  if (options.sensitivities) run.rates.reserve(times.size() * kNumRingOutputs);
  std::vector<int> fired;
  for (double tk : times) {
    while (tk > t && !advance(tk, &t, X.data(), &fired))
      handle_event(fired, t);
    run.values.push_back(supply.Voltage(tk));
    run.values.insert(run.values.end(), X.begin(), X.begin() + kRingStates);
    if (options.sensitivities) {  // the states' rates f(x); v is not measurable: 0
      double f[kRingStates];
      RingRhs<double>(mz, p, omega, contact, supply.Voltage(tk), X.data(), f);
      run.rates.push_back(0.0);
      run.rates.insert(run.rates.end(), f, f + kRingStates);
    }
    if (!with_sens) continue;
    run.sensitivities.insert(run.sensitivities.end(), P, 0.0);  // v does not depend on θ
    for (size_t i = 0; i < kRingStates; ++i)
      for (size_t j = 0; j < P; ++j) run.sensitivities.push_back(X[SensIndex(i, j)]);
  }
  result.statistics = dop853 ? dop853->Statistics() : cvodes->Statistics();
  return result;
}

}  // namespace

RingSensitivityResult SimulateRingSensitivities(const RingModel& model, const std::vector<int>& free_slots,
                                                const std::vector<double>& times,
                                                const RingSensitivityOptions& options) {
  if (free_slots.size() > static_cast<size_t>(kMaxFreeRingParameters) ||
      options.initial.size() > static_cast<size_t>(kRingStates))
    throw std::logic_error("SimulateRingSensitivities: too many free parameters");
  if (options.initial.empty()) return Simulate<kMaxFreeRingParameters>(model, free_slots, times, options);
  return Simulate<kMaxFreeRingColumns>(model, free_slots, times, options);
}

}  // namespace maglev
