// The sampled-data closed loop with forward sensitivities (ball_closed_loop.h).
#include "ball_levitator/ball_closed_loop.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ball_levitator/ball_dynamics.h"
#include "common/errors.h"
#include "sim/augmented_state.h"
#include "sim/dop853.h"

namespace maglev {
namespace {

using Jet = ceres::Jet<double, kBallNumSlots>;
using ball::kStates;

double Value(double v) { return v; }
double Value(const Jet& v) { return v.a; }

// The operating point in the scalar T (a Jet gives its parameter derivatives: Newton's
// iteration in Jets converges to the implicit function's derivative too).
template <typename T>
struct OperatingPointT {
  T s[kStates];
  T w, integrator, error;
  std::string problem;
};

template <typename T>
OperatingPointT<T> SolveOperatingPoint(const BallModel& model, const T* p, double r) {
  const BallController& c = model.controller;
  const double g0 = model.gravity;
  // The static current that carries the ball at distance d = x + x0, and its d-derivative.
  auto current = [&](const T& d, T* di_dd) {
    const T carry = p[kBallMass] * g0 / p[kBallForce];  // g(i) = m g0 d² / k_F
    if (!model.saturation) {
      *di_dd = sqrt(carry);
      return d * sqrt(carry);
    }
    const T is2 = p[kBallSatCurrent] * p[kBallSatCurrent];
    const T E = exp(carry * d * d / is2), root = sqrt(is2 * (E - 1.0));
    *di_dd = is2 * E * carry * d / (is2 * root);
    return root;
  };
  auto command = [&](const T& i, T* dw_di) {  // held output w that keeps current i
    const T per_amp = model.amplifier == BallAmplifier::kVoltage ? p[kBallR] : T(1.0);
    *dw_di = per_amp / p[kBallAmpGain];
    return per_amp * i / p[kBallAmpGain];
  };
  auto estimate = [&](const T& x) {  // the controller's x̂ of the true gap x
    return (p[kBallSensorGain] * x + p[kBallSensorOffset] - c.calibration_offset) / c.calibration_gain;
  };
  OperatingPointT<T> op;
  T x;
  if (c.Ki != 0.0) {
    x = ((c.calibration_gain * r + c.calibration_offset) - p[kBallSensorOffset]) / p[kBallSensorGain];
  } else {
    // u_ff + Kp (x̂(x) − r) = w(i(x)): Newton from x̂ = r.
    x = ((c.calibration_gain * r + c.calibration_offset) - p[kBallSensorOffset]) / p[kBallSensorGain];
    for (int it = 0; it < 60; ++it) {
      T di, dw;
      const T i = current(x + p[kBallX0], &di);
      const T h = c.u_ff + c.Kp * (estimate(x) - r) - command(i, &dw);
      const T dh = c.Kp * p[kBallSensorGain] / c.calibration_gain - dw * di;
      if (!(std::fabs(Value(dh)) > 0.0)) break;
      x = x - h / dh;
    }
  }
  T di, dw;
  const T i = current(x + p[kBallX0], &di);
  op.w = command(i, &dw);
  op.error = estimate(x) - r;
  op.integrator = op.w - c.u_ff - c.Kp * op.error;
  op.s[ball::kX] = x;
  op.s[ball::kV] = T(0.0);
  op.s[ball::kI] = i;
  op.s[ball::kIm] = i;
  op.s[ball::kA] = p[kBallAmpGain] * op.w;
  std::ostringstream why;
  const double xv = Value(x), wv = Value(op.w);
  if (!std::isfinite(xv) || !(xv > 0.0) || !(xv < model.gap_max))
    why << "the loop has no rest point between the magnet and the post at r = " << r << " m (x = " << xv
        << " m, gap_max = " << model.gap_max << " m)";
  else if (wv < c.u_min || wv > c.u_max)
    why << "holding the ball at x = " << xv << " m needs the output " << wv << " V, beyond the controller's ["
        << c.u_min << ", " << c.u_max << "] V";
  else if (std::fabs(Value(op.s[ball::kA])) > model.amp_limit)
    why << "holding the ball at x = " << xv << " m needs the amplifier beyond its limit " << model.amp_limit;
  op.problem = why.str();
  return op;
}

// A converter with `bits` over [lo, hi] (rounding to the nearest level, clamped). `on`: the value
// is rounded and its derivative passed on (the expectation's); off: its expectation under a
// ±½ LSB uniform error, clamp(v, lo, hi) (docs/ball_levitator.md §8). Clamped: no derivative.
Jet Quantise(const Jet& v, int bits, double lo, double hi, bool on) {
  if (v.a <= lo) return Jet(lo);
  if (v.a >= hi) return Jet(hi);
  if (!on || bits == 0) return v;
  const double step = (hi - lo) / std::ldexp(1.0, bits);
  Jet q = v;
  q.a = lo + step * std::round((v.a - lo) / step);
  return q;
}

}  // namespace

BallOperatingPoint OperatingPoint(const BallModel& model, const std::array<double, kBallNumSlots>& values,
                                  double r) {
  const OperatingPointT<double> op = SolveOperatingPoint<double>(model, values.data(), r);
  BallOperatingPoint out;
  out.x = op.s[ball::kX];
  out.i = op.s[ball::kI];
  out.w = op.w;
  out.drive = op.s[ball::kA];
  out.integrator = op.integrator;
  out.error = op.error;
  out.problem = op.problem;
  return out;
}

double BallConverterVariance(const BallController& c, int output) {
  auto variance = [](int bits, double lo, double hi) {
    const double q = bits > 0 ? (hi - lo) / std::ldexp(1.0, bits) : 0.0;
    return q * q / 12.0;
  };
  if (output == kBallOutY) return variance(c.adc_bits, c.adc_min, c.adc_max);
  if (output == kBallOutU) return variance(c.dac_bits, c.dac_min, c.dac_max);
  return 0.0;
}

OutputRun SimulateBallLoop(const BallModel& model, const BallLoopRequest& request,
                           const std::vector<double>& times) {
  if (times.empty()) throw std::logic_error("SimulateBallLoop: no output times");
  const BallController& c = model.controller;
  const size_t P = request.sensitivities ? request.free_slots.size() : 0;
  if (P > static_cast<size_t>(kBallNumSlots)) throw std::logic_error("SimulateBallLoop: too many free parameters");
  const size_t n = kStates * (1 + P);

  std::array<Jet, kBallNumSlots> pj;
  for (int s = 0; s < kBallNumSlots; ++s) pj[static_cast<size_t>(s)] = Jet(request.values[static_cast<size_t>(s)]);
  int delay_column = -1;
  for (size_t j = 0; j < P; ++j) {
    const int slot = request.free_slots[j];
    pj[static_cast<size_t>(slot)].v[static_cast<int>(j)] = request.free_scale[j];
    if (slot == kBallSensorDelay) delay_column = static_cast<int>(j);
  }
  const ball::Plant<Jet> plant{&model, pj.data()};
  const double delay = request.values[kBallSensorDelay];
  if (!(delay >= 0.0 && delay < c.Ts))
    throw SolverError("the sensor delay " + std::to_string(delay) + " s is outside [0, Ts)");

  const double t0 = times.front();
  OperatingPointT<Jet> op = SolveOperatingPoint<Jet>(model, pj.data(), request.reference(t0));
  if (!op.problem.empty()) throw SolverError(op.problem);

  Jet w = op.w;  // the held output
  Jet held;      // the DAC value computed last (delay_samples = 1)
  Jet integral = op.integrator, derivative(0.0), previous_estimate = op.error + request.reference(t0);
  const Jet sensor_gain = pj[kBallSensorGain], sensor_offset = pj[kBallSensorOffset];
  Jet state[kStates];
  for (int i = 0; i < kStates; ++i) state[i] = op.s[i];
  state[ball::kX] += request.initial_gap_offset;
  held = w;

  Jet w_now = w;  // captured by the right-hand side
  Dop853Integrator::Problem problem;
  problem.num_states = n;
  problem.rhs = [&](double, const double* X, double* Xdot) {
    Jet xj[kStates], fj[kStates];
    LoadAugmented(X, kStates, P, xj);
    plant.Rhs(w_now, xj, fj);
    StoreAugmented(fj, kStates, P, Xdot);
  };
  OdeOptions ode;
  ode.rtol = request.rtol;
  ode.atol.clear();
  // No step beyond a segment, nor beyond DOP853's stability bound (|hλ| ≲ 6 on the real axis)
  // for the fast lags: at rest the error estimate vanishes and would let h grow into instability.
  ode.max_step = c.Ts;
  for (int slot : {kBallAmpTau, kBallEddyTau})
    if (request.values[static_cast<size_t>(slot)] > 0.0) ode.max_step = std::min(ode.max_step, 3.0 * request.values[static_cast<size_t>(slot)]);
  const double atol[kStates] = {1e-10, 1e-8, 1e-8, 1e-8, 1e-7};  // m, m/s, A, A, V
  for (size_t b = 0; b < 1 + P; ++b)
    for (int i = 0; i < kStates; ++i) ode.atol.push_back(atol[i]);
  Dop853Integrator integrator(std::move(problem), ode);
  std::vector<double> X(n, 0.0);
  double t = t0;

  // The reading at sample k: y = gain x + offset (+ noise), through the ADC.
  auto read = [&](size_t k, const Jet* s) {
    Jet y = sensor_gain * s[ball::kX] + sensor_offset;
    if (k < request.adc_noise.size()) y.a += request.adc_noise[k];
    if (delay_column >= 0) y.v[delay_column] -= sensor_gain.a * s[ball::kV].a;  // ∂y(t_k − d)/∂d
    return Quantise(y, c.adc_bits, c.adc_bits ? c.adc_min : -INFINITY, c.adc_bits ? c.adc_max : INFINITY,
                    request.quantise);
  };
  auto check_gap = [&](double time, const Jet* s) {
    std::ostringstream os;
    if (s[ball::kX].a <= 0.0) os << "the ball reached the magnet's face at t = " << time << " s";
    else if (s[ball::kX].a >= model.gap_max)
      os << "the ball fell onto its post (x = " << model.gap_max << " m) at t = " << time << " s";
    else if (!std::isfinite(s[ball::kX].a)) os << "the state became non-finite at t = " << time << " s";
    if (!os.str().empty()) throw SolverError(os.str());
  };

  OutputRun run;
  run.num_outputs = kBallOutputs;
  run.num_free = P;
  run.values.reserve(times.size() * kBallOutputs);
  if (P > 0) run.sensitivities.reserve(times.size() * kBallOutputs * P);
  if (request.sensitivities) run.rates.reserve(times.size() * kBallOutputs);

  Jet reading = read(0, state);
  double filtered = request.reference(t0);  // the prefiltered reference r̃ (ball_model.h), at rest
  const double eps = 1e-7 * c.Ts;
  size_t next = 0;  // the next output time
  for (size_t k = 0; next < times.size(); ++k) {
    const double tk = t0 + static_cast<double>(k) * c.Ts, tnext = tk + c.Ts;
    // The controller's update at t_k from the reading of sample k.
    filtered = c.Tr > 0.0 ? (c.Tr * filtered + c.Ts * request.reference(tk)) / (c.Tr + c.Ts) : request.reference(tk);
    const Jet r(filtered);
    const Jet estimate = (reading - c.calibration_offset) / c.calibration_gain, e = estimate - r;
    if (c.Tf > 0.0 || c.Kd != 0.0)  // on the measurement: no kick at a reference step
      derivative = (c.Tf / (c.Tf + c.Ts)) * derivative + (c.Kd / (c.Tf + c.Ts)) * (estimate - previous_estimate);
    previous_estimate = estimate;
    Jet u = c.u_ff + c.Kp * e + integral + derivative;
    u = ball::Clamp(u, c.u_min, c.u_max);
    u = Quantise(u, c.dac_bits, c.dac_bits ? c.dac_min : -INFINITY, c.dac_bits ? c.dac_max : INFINITY,
                 request.quantise);
    integral += (c.Ki * c.Ts) * e;
    if (c.delay_samples == 1) {
      w = held;
      held = u;
    } else {
      w = u;
    }
    w_now = w;
    if (k < request.input_injection.size()) w_now.a += request.input_injection[k];
    const Jet reading_now = reading;
    StoreAugmented(state, kStates, P, X.data());
    integrator.Reset(tk, X.data());
    t = tk;

    // The segment [t_k, t_{k+1}): outputs at the requested times, the next reading at t_{k+1} − d.
    const double t_read = tnext - delay;
    bool have_read = false;
    auto emit = [&](double time) {
      Jet s[kStates];
      LoadAugmented(X.data(), kStates, P, s);
      check_gap(time, s);
      Jet y[kBallOutputs];
      y[kBallOutR] = Jet(request.reference(time));
      y[kBallOutY] = reading_now;
      y[kBallOutU] = w;
      y[kBallOutI] = s[ball::kI];
      y[kBallOutX] = s[ball::kX];
      for (int o = 0; o < kBallOutputs; ++o) {
        run.values.push_back(y[o].a);
        for (size_t j = 0; j < P; ++j) run.sensitivities.push_back(y[o].v[static_cast<int>(j)]);
      }
      if (request.sensitivities) {
        Jet f[kStates];
        plant.Rhs(w_now, s, f);
        run.rates.push_back(request.reference_rate ? request.reference_rate(time) : 0.0);
        run.rates.push_back(0.0);  // held
        run.rates.push_back(0.0);  // held
        run.rates.push_back(f[ball::kI].a);
        run.rates.push_back(f[ball::kX].a);
      }
    };
    auto advance = [&](double to) {
      if (to > t) integrator.AdvanceTo(to, &t, X.data());
    };
    while (next < times.size() && times[next] < tnext - eps) {
      if (!have_read && times[next] > t_read) {
        advance(t_read);
        Jet s[kStates];
        LoadAugmented(X.data(), kStates, P, s);
        reading = read(k + 1, s);
        have_read = true;
      }
      advance(std::max(times[next], tk));
      emit(times[next]);
      ++next;
    }
    if (next >= times.size()) break;
    if (!have_read) {
      advance(t_read);
      Jet s[kStates];
      LoadAugmented(X.data(), kStates, P, s);
      reading = read(k + 1, s);
    }
    advance(tnext);
    LoadAugmented(X.data(), kStates, P, state);
    check_gap(tnext, state);
  }
  return run;
}

}  // namespace maglev
