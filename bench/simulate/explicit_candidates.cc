// The well-kept explicit integrators measured before writing DOP853 (issue 13), each on the
// simulation benchmark problem: 10 s of the Table 1 ring at V_rms = 120 V, rtol 1e-9, atol
// 1e-10, from rest, lift-off and landing as events, trace samples at 5 kHz.
//
//   odeint-rkf78     Boost.Odeint runge_kutta_fehlberg78, controlled (no dense output: steps
//                    are cut to land on each sample; events by Illinois on re-taken steps)
//   odeint-dopri5    Boost.Odeint runge_kutta_dopri5 with dense output (events and samples
//                    on calc_state)
//   odeint-bs        Boost.Odeint bulirsch_stoer_dense_out
//   gsl-rk8pd        GSL odeiv2 rk8pd with the standard control (as rkf78; only when built
//                    with GSL, see CMakeLists.txt)
//   maglev-dop853    src/sim/dop853.h through the same driver (dense output)
//
// Every candidate integrates maglev's RingRhs on a fixed-size std::array state plus ∫z dt as
// a fifth (error-controlled) state. Each prints steps, RHS evaluations, best-of-3 wall time,
// the mean height over the last 6 cycles, and the largest 5 kHz sample error in i1 and z
// against a reference: SimulateRing with CVODES Adams at rtol 1e-13 (atol 1e-15).
// Usage: explicit_candidates MODEL.toml [CANDIDATE]
#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#ifdef MAGLEV_BENCH_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#endif

#include "ring/ring_dynamics.h"
#include "ring/ring_events.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"
#include "sim/dop853.h"

namespace {

using namespace maglev;
namespace odeint = boost::numeric::odeint;

constexpr double kDuration = 10.0, kRtol = 1e-9, kAtol = 1e-10, kRate = 5000.0;
constexpr double kEventTolerance = 1e-12;  // s, final bracket of every event search
using State = std::array<double, kRingStates + 1>;  // i1, i2, z, ż, ∫z dt

struct Ring {
  const RingModel* model = nullptr;
  RingContact contact = RingContact::kResting;
  long rhs_calls = 0;
  void operator()(const State& x, State& f, double t) {
    ++rhs_calls;
    RingRhs<double>(model->mutual_inductance, model->parameters, model->omega(), contact,
                    model->supply.Voltage(t), x.data(), f.data());
    f[kRingStates] = x[kZ];
  }
  double Event(const State& x) const {  // lift-off (resting) or landing (flying), falling
    double g[kNumRingEvents];
    RingEventFunctions<double>(model->mutual_inductance, model->parameters, model->omega(),
                               contact, x.data(), g);
    return g[kTouchdown];
  }
  // The event's action: lift off, or land inelastically. The state is continuous otherwise.
  void Switch(State& x) {
    if (contact == RingContact::kResting) {
      contact = RingLiftOff(x.data());
    } else {
      contact = RingLand(model->mutual_inductance, model->parameters, model->omega(), x.data());
    }
  }
};

struct Outcome {
  long steps = 0, rhs = 0;
  double seconds = 1e30;
  std::vector<double> i1, z;  // at k / kRate, k = 0..
  double q_window = 0.0, q_end = 0.0;
  double MeanHeight(double window) const { return (q_end - q_window) / window; }
};

double Window(const RingModel& m) { return 6.0 / m.supply.f; }

// Illinois on a bracket [a, b] with g(a) > 0 >= g(b); returns the crossed end b.
double Illinois(double a, double b, double ga, double gb, const std::function<double(double)>& g) {
  int retained = 0;
  for (int it = 0; it < 200 && b - a > kEventTolerance; ++it) {
    double c = b - gb * (b - a) / (gb - ga);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double gc = g(c);
    if (gc <= 0.0) {
      b = c, gb = gc;
      if (retained == 1) ga *= 0.5;
      retained = 1;
    } else {
      a = c, ga = gc;
      if (retained == -1) gb *= 0.5;
      retained = -1;
    }
  }
  return b;
}

// Output bookkeeping shared by the drivers: samples at k / kRate and ∫z at the window start.
struct Recorder {
  Outcome* out;
  long next = 0;        // index of the next sample
  double t_window = 0;  // start of the mean-height window
  bool window_done = false;
  double NextTime() const {
    const double ts = static_cast<double>(next) / kRate;
    return window_done ? ts : std::min(ts, t_window);
  }
  // Records every output time in (t0, t1] (t0 excluded unless it is 0) from `at`.
  void Through(double t1, const std::function<State(double)>& at) {
    for (double tn = NextTime(); tn <= t1 && tn <= kDuration; tn = NextTime()) {
      const State x = at(tn);
      if (!window_done && tn == t_window) {
        out->q_window = x[kRingStates];
        window_done = true;
        if (static_cast<double>(next) / kRate != tn) continue;
      }
      out->i1.push_back(x[kI1]);
      out->z.push_back(x[kZ]);
      ++next;
    }
  }
};

// Dense-output steppers (odeint's dopri5 and Bulirsch–Stoer): events and samples on the
// continuous extension; restart after each event.
template <class Stepper>
Outcome RunDense(const RingModel& model, const std::function<Stepper()>& make) {
  Outcome out;
  Ring ring{&model};
  Recorder rec{&out};
  rec.t_window = kDuration - Window(model);
  State x{};
  double t = 0.0;
  Stepper stepper = make();
  stepper.initialize(x, t, 1e-6);
  auto sys = std::ref(ring);
  while (t < kDuration) {
    const auto span = stepper.do_step(sys);
    ++out.steps;
    const double t0 = span.first, t1 = span.second;
    auto at = [&](double tq) {
      State y;
      stepper.calc_state(tq, y);
      return y;
    };
    State start = at(t0);
    const double g0 = ring.Event(start), g1 = ring.Event(stepper.current_state());
    if (g0 > 0.0 && g1 <= 0.0) {
      const double te = Illinois(t0, t1, g0, g1, [&](double tq) { return ring.Event(at(tq)); });
      rec.Through(std::min(te, kDuration), at);
      if (te < kDuration) {
        x = at(te);
        ring.Switch(x);
        t = te;
        stepper.initialize(x, t, stepper.current_time_step());
        continue;
      }
    }
    rec.Through(std::min(t1, kDuration), at);
    t = t1;
  }
  State y;
  stepper.calc_state(kDuration, y);
  out.q_end = y[kRingStates];
  out.rhs = ring.rhs_calls;
  return out;
}

// Steppers without dense output: every step is cut to land on the next output time (as
// integrate_times does); an event is located by Illinois on steps re-taken from the step start.
// `try_step(ring, x, t, dt)` returns true when it accepted a step (t, dt updated) and
// `do_step(ring, x_in, t, dt, x_out)` takes one fixed step.
template <class TryStep, class DoStep>
Outcome RunStepToTimes(const RingModel& model, Ring& ring, TryStep try_step, DoStep do_step) {
  Outcome out;
  Recorder rec{&out};
  rec.t_window = kDuration - Window(model);
  State x{};
  double t = 0.0, dt = 1e-6;
  rec.Through(0.0, [&](double) { return x; });
  while (t < kDuration) {
    const double target = std::min(rec.NextTime(), kDuration);
    const State x0 = x;
    const double t0 = t;
    const bool cut = target - t < dt;
    double dt_try = cut ? target - t : dt;
    bool rejected = false;
    while (!try_step(ring, x, t, dt_try)) rejected = true;
    ++out.steps;
    // A step cut short for an output, and accepted at once, does not shrink the next one.
    dt = cut && !rejected ? std::max(dt_try, dt) : dt_try;
    const double g0 = ring.Event(x0), g1 = ring.Event(x);
    if (g0 > 0.0 && g1 <= 0.0) {
      auto state_at = [&](double tq) {
        State y;
        do_step(ring, x0, t0, tq - t0, y);
        return y;
      };
      const double te = Illinois(t0, t, g0, g1, [&](double tq) { return ring.Event(state_at(tq)); });
      x = state_at(te);
      t = te;
      ring.Switch(x);
      continue;
    }
    if (t == target) rec.Through(t, [&](double) { return x; });
  }
  out.q_end = x[kRingStates];
  out.rhs = ring.rhs_calls;
  return out;
}

Outcome RunRkf78(const RingModel& model) {
  using Stepper = odeint::runge_kutta_fehlberg78<State>;
  auto controlled = odeint::make_controlled(kAtol, kRtol, Stepper());
  Stepper plain;
  Ring ring{&model};
  return RunStepToTimes(
      model, ring,
      [&](Ring& r, State& x, double& t, double& dt) {
        return controlled.try_step(std::ref(r), x, t, dt) == odeint::success;
      },
      [&](Ring& r, const State& in, double t, double dt, State& y) {
        plain.do_step(std::ref(r), in, t, y, dt);
      });
}

#ifdef MAGLEV_BENCH_GSL
int GslRhs(double t, const double* y, double* f, void* data) {
  auto* ring = static_cast<Ring*>(data);
  State x, dx;
  std::copy(y, y + x.size(), x.begin());
  (*ring)(x, dx, t);
  std::copy(dx.begin(), dx.end(), f);
  return GSL_SUCCESS;
}

Outcome RunGslRk8pd(const RingModel& model) {
  Ring ring{&model};
  const size_t n = State().size();
  gsl_odeiv2_system sys{GslRhs, nullptr, n, &ring};
  gsl_odeiv2_step* step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, n);
  gsl_odeiv2_control* control = gsl_odeiv2_control_standard_new(kAtol, kRtol, 1.0, 0.0);
  gsl_odeiv2_evolve* evolve = gsl_odeiv2_evolve_alloc(n);
  gsl_odeiv2_step* plain = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, n);
  Outcome out = RunStepToTimes(
      model, ring,
      [&](Ring&, State& x, double& t, double& dt) {
        const double t1 = t + dt;  // evolve never steps past t1
        if (gsl_odeiv2_evolve_apply(evolve, control, step, &sys, &t, t1, &dt, x.data()) != GSL_SUCCESS)
          throw std::runtime_error("gsl_odeiv2_evolve_apply failed");
        return true;
      },
      [&](Ring&, const State& in, double t, double dt, State& y) {
        State err;
        y = in;
        gsl_odeiv2_step_reset(plain);
        gsl_odeiv2_step_apply(plain, t, dt, y.data(), err.data(), nullptr, nullptr, &sys);
      });
  gsl_odeiv2_evolve_free(evolve);
  gsl_odeiv2_control_free(control);
  gsl_odeiv2_step_free(step);
  gsl_odeiv2_step_free(plain);
  return out;
}
#endif

// maglev's DOP853 through the same driver: events and samples on its dense output.
Outcome RunDop853(const RingModel& model) {
  Outcome out;
  Ring ring{&model};
  Dop853Integrator::Problem p;
  p.num_states = State().size();
  p.rhs = [&ring](double t, const double* y, double* f) {
    State x, dx;
    std::copy(y, y + x.size(), x.begin());
    ring(x, dx, t);
    std::copy(dx.begin(), dx.end(), f);
  };
  p.num_roots = 1;
  p.root_directions = {-1};
  p.roots = [&ring](double, const double* y, double* g) {
    State x;
    std::copy(y, y + x.size(), x.begin());
    g[0] = ring.Event(x);
  };
  OdeOptions o;
  o.rtol = kRtol;
  o.atol = {kAtol};
  Dop853Integrator integrator(std::move(p), o, kDuration);
  State x{};
  integrator.Reset(0.0, x.data());
  Recorder rec{&out};
  rec.t_window = kDuration - Window(model);
  rec.Through(0.0, [&](double) { return x; });
  double t = 0.0;
  for (double tn = rec.NextTime(); tn <= kDuration; tn = rec.NextTime()) {
    while (!integrator.AdvanceTo(tn, &t, x.data())) {
      ring.Switch(x);
      integrator.Reset(t, x.data());
    }
    rec.Through(tn, [&](double) { return x; });
  }
  out.q_end = x[kRingStates];
  const OdeStatistics s = integrator.Statistics();
  out.steps = s.steps;
  out.rhs = ring.rhs_calls;
  return out;
}

template <class F>
Outcome Best(F run) {
  Outcome best;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    Outcome o = run();
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.seconds < best.seconds) best = std::move(o);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "datasets/thomson_ring/maximov2020.toml";
  const std::string only = argc > 2 ? argv[2] : "";
  RingModel model = LoadRingModel(path);
  model.supply.V_rms = 120.0;

  RingSimulationOptions ro;
  ro.duration = kDuration;
  ro.rate = kRate;
  ro.integrator = RingIntegrator::kCvodes;
  ro.ode.rtol = 1e-13;
  ro.ode.atol = {1e-15};
  const RingSimulationResult ref = SimulateRing(model, ro);
  std::printf("reference mean_height %.13f samples %zu\n", ref.mean_height, ref.trace.t.size());

  struct Candidate {
    const char* name;
    std::function<Outcome()> run;
  };
  using Dopri5 = odeint::dense_output_runge_kutta<
      odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>>;
  using Bs = odeint::bulirsch_stoer_dense_out<State>;
  std::vector<Candidate> candidates = {
      {"odeint-rkf78", [&] { return RunRkf78(model); }},
      {"odeint-dopri5",
       [&] {
         return RunDense<Dopri5>(model, [] {
           return odeint::make_dense_output(kAtol, kRtol, odeint::runge_kutta_dopri5<State>());
         });
       }},
      {"odeint-bs", [&] { return RunDense<Bs>(model, [] { return Bs(kAtol, kRtol); }); }},
#ifdef MAGLEV_BENCH_GSL
      {"gsl-rk8pd", [&] { return RunGslRk8pd(model); }},
#endif
      {"maglev-dop853", [&] { return RunDop853(model); }},
  };
  for (const Candidate& c : candidates) {
    if (!only.empty() && only != c.name) continue;
    const Outcome o = Best(c.run);
    double e_i1 = 0.0, e_z = 0.0;
    const size_t n = std::min(o.i1.size(), ref.trace.i1.size());
    for (size_t k = 0; k < n; ++k) {
      e_i1 = std::max(e_i1, std::fabs(o.i1[k] - ref.trace.i1[k]));
      e_z = std::max(e_z, std::fabs(o.z[k] - ref.trace.z[k]));
    }
    std::printf("%s steps %ld rhs %ld seconds %.6f mean_height %.13f mean_height_error %.3e "
                "samples %zu i1_max_error %.3e z_max_error %.3e\n",
                c.name, o.steps, o.rhs, o.seconds, o.MeanHeight(Window(model)),
                std::fabs(o.MeanHeight(Window(model)) - ref.mean_height), n, e_i1, e_z);
  }
  return 0;
}
