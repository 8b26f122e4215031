#include "ring/ring_simulation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "common/errors.h"
#include "common/progress.h"
#include "ring/ring_dynamics.h"
#include "ring/ring_events.h"
#include "sim/dop853.h"

namespace maglev {
namespace {

enum RingQuadrature : int { kQz = 0, kQSupply, kQCoil, kQRing, kQFriction, kNumQuadratures };

}  // namespace

double RingMagneticEnergy(const MzModel& mz, const RingParameters<double>& p, double omega,
                          const double* x) {
  const double m = EvaluateMz(mz, p, omega, x[kZ]).M;
  return 0.5 * p[kL1] * x[kI1] * x[kI1] + 0.5 * p[kL2] * x[kI2] * x[kI2] + m * x[kI1] * x[kI2];
}

std::string RingSimulationOptions::Validate() const {
  if (!(duration > 0.0)) return "duration must be > 0";
  if (!(rate > 0.0)) return "rate must be > 0";
  if (!(z0 >= 0.0)) return "initial height must be >= 0";
  if (mean_cycles < 1) return "mean_cycles must be >= 1";
  return ode.Validate(kRingStates);
}

long RingLastSample(const RingSimulationOptions& o) {
  return static_cast<long>(std::floor(o.duration * o.rate + 1e-9));
}

double RingSampleTime(const RingSimulationOptions& o, long k) {
  return std::min(static_cast<double>(k) / o.rate, o.duration);
}

std::string RingSimulationResult::Summary() const {
  std::ostringstream os;
  os.precision(6);
  os << "simulated " << t_end << " s\n";
  if (liftoff_time)
    os << "lift-off at t = " << *liftoff_time << " s (" << liftoffs << " lift-offs, " << landings
       << " landings)\n";
  else
    os << "no lift-off: the lifting force never exceeded the weight\n";
  os << "peak height " << peak_height << " m\n";
  os << "mean height over the last " << mean_window << " s: " << mean_height << " m\n";
  os << "energy: supply " << energy.supply << " J, imbalance " << energy.Imbalance() << " J\n";
  os << "solver: " << statistics.Brief() << "\n";
  return os.str();
}

RingSimulationResult SimulateRing(const RingModel& model, const RingSimulationOptions& options,
                                  Progress* progress, const RingSampleSink& sink) {
  if (const std::string why = options.Validate(); !why.empty()) throw InputError(why);
  const RingParameters<double>& p = model.parameters;
  const MzModel& mz = model.mutual_inductance;
  const double omega = model.omega();
  const double duration = options.duration;
  if (model.supply.measured && duration > model.supply.measured->t.back() + 1e-12) {
    std::ostringstream os;
    os << "duration " << duration << " s exceeds the measured supply waveform of "
       << model.supply.measured->source << " (ends at " << model.supply.measured->t.back()
       << " s)";
    throw InputError(os.str());
  }
  if (options.z0 < mz.z_min() || options.z0 > mz.z_max())
    throw InputError("initial height lies outside the range of the M(z) curve");

  RingContact contact = options.z0 > 0.0 ? RingContact::kFlying : RingContact::kResting;
  const double z_max = mz.z_max();

  // q' = (z, V i1, R1 i1², R2 i2², β ż²): the quadratures of the mean height and the energies.
  auto quadrature = [&](double voltage, const double* x, double* q) {
    const bool flying = contact == RingContact::kFlying;
    q[kQz] = x[kZ];
    q[kQSupply] = voltage * x[kI1];
    q[kQCoil] = p[kR1] * x[kI1] * x[kI1];
    q[kQRing] = p[kR2] * x[kI2] * x[kI2];
    q[kQFriction] = flying ? p[kBeta] * x[kZdot] * x[kZdot] : 0.0;
  };
  auto roots = [&](double, const double* x, double* g) {
    RingEventFunctions<double>(mz, p, omega, contact, x, g);
  };
  const std::vector<int> directions = {-1, -1, -1};
  std::unique_ptr<Dop853Integrator> dop853;
  std::unique_ptr<OdeIntegrator> cvodes;
  if (options.integrator == RingIntegrator::kDop853) {
    Dop853Integrator::Problem problem;
    problem.num_states = kRingStates;
    problem.num_quadratures = kNumQuadratures;
    problem.rhs = [&](double t, const double* y, double* ydot) {
      const double voltage = model.supply.Voltage(t);
      RingRhs<double>(mz, p, omega, contact, voltage, y, ydot);
      quadrature(voltage, y, ydot + kRingStates);
    };
    problem.num_roots = kNumRingEvents;
    problem.root_directions = directions;
    problem.roots = roots;
    // Steps stop at the duration: a measured supply waveform ends there.
    dop853 = std::make_unique<Dop853Integrator>(std::move(problem), options.ode, duration);
  } else {
    OdeIntegrator::Problem problem;
    problem.num_states = kRingStates;
    problem.rhs = [&](double t, const double* x, double* xdot) {
      RingRhs<double>(mz, p, omega, contact, model.supply.Voltage(t), x, xdot);
    };
    problem.jacobian = [&](double t, const double* x, double* jac) {
      RingStateJacobian(mz, p, omega, contact, model.supply.Voltage(t), x, jac);
    };
    problem.num_roots = kNumRingEvents;
    problem.root_directions = directions;
    problem.roots = roots;
    problem.num_quadratures = kNumQuadratures;
    problem.quadrature = [&](double t, const double* x, double* q) {
      quadrature(model.supply.Voltage(t), x, q);
    };
    cvodes = std::make_unique<OdeIntegrator>(std::move(problem), options.ode);
  }
  RingSimulationResult result;
  double x[kRingStates] = {0.0, 0.0, options.z0, 0.0};
  double q[kNumQuadratures] = {};
  double t = 0.0;
  // The two integrators share Reset / AdvanceTo / Statistics. DOP853 interpolates the
  // quadratures only where they are read (`read_quadratures`: at events, the window's start
  // and the end), not at every sample; CVODES has them at every output anyway.
  auto reset = [&](double t0, const double* x0, const double* q0) {
    dop853 ? dop853->Reset(t0, x0, q0) : cvodes->Reset(t0, x0, q0);
  };
  auto advance = [&](double tout, double* t_reached, std::vector<int>* fired) {
    return dop853 ? dop853->AdvanceTo(tout, t_reached, x, nullptr, fired)
                  : cvodes->AdvanceTo(tout, t_reached, x, q, fired);
  };
  auto read_quadratures = [&] {
    if (dop853) dop853->Quadratures(q);
  };
  const double w0 = RingMagneticEnergy(mz, p, omega, x);
  const double pe0 = p[kMass] * p[kGravity] * x[kZ];
  reset(0.0, x, q);

  // Events: lift-off, landing, apex, leaving the modelled range.
  auto handle_event = [&](const std::vector<int>& fired_now, double t_event) {
    if (contact == RingContact::kFlying) {
      if (fired_now[kRangeEnd] != 0) {
        std::ostringstream os;
        os << "the ring left the modelled range of M(z) (z <= " << z_max << " m, from "
           << mz.source << ") at t = " << t_event << " s";
        throw SolverError(os.str());
      }
      if (fired_now[kApex] != 0) result.peak_height = std::max(result.peak_height, x[kZ]);
      if (fired_now[kTouchdown] != 0) {
        // Inelastic landing on the coil top: the kinetic energy is lost in the impact.
        result.energy.impact += 0.5 * p[kMass] * x[kZdot] * x[kZdot];
        contact = RingLand(mz, p, omega, x);
        ++result.landings;
        read_quadratures();
        reset(t_event, x, q);
      }
    } else if (fired_now[kTouchdown] != 0) {
      contact = RingLiftOff(x);
      ++result.liftoffs;
      if (!result.liftoff_time) result.liftoff_time = t_event;
      read_quadratures();
      reset(t_event, x, q);
    }
  };

  // Output schedule: samples at k/rate up to the duration, and the start of the window over
  // which the mean height is taken (where the quadrature of z is read), placed after a sample
  // at the same time. Generated as the run goes: no schedule is stored.
  const double window = std::min(duration, options.mean_cycles / model.supply.f);
  const double t_window = duration - window;
  const long last_sample = RingLastSample(options);
  double q_window = 0.0;
  bool window_read = false;

  RingTrace& trace = result.trace;
  if (options.keep_trace)
    for (auto* column : {&trace.t, &trace.v, &trace.i1, &trace.i2, &trace.z, &trace.zdot})
      column->reserve(static_cast<size_t>(last_sample) + 1);
  auto record = [&](double time) {
    const RingSample s{time, model.supply.Voltage(time), x[kI1], x[kI2], x[kZ], x[kZdot]};
    result.peak_height = std::max(result.peak_height, s.z);
    ++result.samples;
    if (options.keep_trace) {
      trace.t.push_back(s.t);
      trace.v.push_back(s.v);
      trace.i1.push_back(s.i1);
      trace.i2.push_back(s.i2);
      trace.z.push_back(s.z);
      trace.zdot.push_back(s.zdot);
    }
    if (sink) sink(s);
  };
  std::vector<int> fired;
  auto advance_to = [&](double time) {
    while (time > t && !advance(time, &t, &fired)) handle_event(fired, t);
  };
  auto read_window = [&](double time) {  // once, when the window starts before `time`
    if (window_read || t_window >= time) return;
    advance_to(t_window);
    read_quadratures();
    q_window = q[kQz];
    window_read = true;
  };
  result.peak_height = x[kZ];
  record(0.0);
  if (t_window <= 0.0) read_window(INFINITY);

  double next_progress = 0.0;
  for (long k = 1; k <= last_sample + 1; ++k) {
    // Samples never lie past the duration, where DOP853 stops; a last stop at the duration
    // unless a sample lies within 1e-12 of it.
    const bool sample = k <= last_sample;
    const double time = sample ? RingSampleTime(options, k) : duration;
    if (!sample && t >= duration * (1.0 - 1e-12)) break;
    read_window(time);
    advance_to(time);
    if (sample) record(time);
    if (!window_read && time == t_window) read_window(INFINITY);
    // Progress in steps of 1 % of the duration (the message costs more than a sample).
    if (progress && t >= next_progress) {
      progress->Update(t / duration, "t = " + std::to_string(t) + " s");
      next_progress = t + 0.01 * duration;
    }
  }
  if (progress) progress->Finish();
  read_quadratures();

  result.t_end = t;
  result.peak_height = std::max(result.peak_height, x[kZ]);
  result.mean_window = window;
  result.mean_height = (q[kQz] - q_window) / window;
  RingEnergy& e = result.energy;
  e.supply = q[kQSupply];
  e.coil_loss = q[kQCoil];
  e.ring_loss = q[kQRing];
  e.friction = q[kQFriction];
  e.kinetic = contact == RingContact::kFlying ? 0.5 * p[kMass] * x[kZdot] * x[kZdot] : 0.0;
  e.potential = p[kMass] * p[kGravity] * x[kZ] - pe0;
  e.magnetic_change = RingMagneticEnergy(mz, p, omega, x) - w0;
  result.statistics = dop853 ? dop853->Statistics() : cvodes->Statistics();
  result.success = true;
  result.message = "reached t = " + std::to_string(t) + " s";
  return result;
}

}  // namespace maglev
