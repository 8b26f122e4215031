#include "ball_levitator/ball_experiment.h"

#include <cmath>
#include <random>

#include "ball_levitator/ball_closed_loop.h"
#include "common/errors.h"

namespace maglev {

BallTrace SimulateBallExperiment(const BallModel& model, const BallExperimentOptions& o) {
  for (const auto& [name, sd] : o.noise) {
    if (name != "y" && name != "i" && name != "x")
      throw InputError("--noise: ball_levitator has no channel '" + name + "' with noise (y, i, x)");
    if (!(sd >= 0.0) || !std::isfinite(sd)) throw InputError("--noise: " + name + " must be >= 0");
  }
  const BallOperatingPoint rest = OperatingPoint(model, model.values, model.experiment.Reference(0.0));
  if (!rest.problem.empty()) throw InputError(model.file + ": [experiment] r0: " + rest.problem);
  const double Ts = model.controller.Ts;
  const size_t rows = static_cast<size_t>(std::floor(o.duration / Ts + 1e-9)) + 1;
  BallTrace trace;
  for (size_t k = 0; k < rows; ++k) trace.t.push_back(static_cast<double>(k) * Ts);
  std::mt19937_64 rng(o.seed);
  auto sd = [&](const char* c) {
    const auto it = o.noise.find(c);
    return it == o.noise.end() ? 0.0 : it->second;
  };
  BallLoopRequest request;
  request.values = model.values;
  const BallExperiment& e = model.experiment;
  request.reference = [&e](double t) { return e.Reference(t); };
  request.rtol = o.rtol;
  request.quantise = true;  // the converters as the hardware rounds them
  if (sd("y") > 0.0) {
    std::normal_distribution<double> n(0.0, sd("y"));
    for (size_t k = 0; k <= rows; ++k) request.adc_noise.push_back(n(rng));
  }
  const OutputRun run = SimulateBallLoop(model, request, trace.t);
  std::normal_distribution<double> ni(0.0, sd("i") > 0.0 ? sd("i") : 1.0), nx(0.0, sd("x") > 0.0 ? sd("x") : 1.0);
  for (size_t k = 0; k < rows; ++k) {
    trace.r.push_back(run.Value(k, kBallOutR));
    trace.y.push_back(run.Value(k, kBallOutY));
    trace.u.push_back(run.Value(k, kBallOutU));
    trace.i.push_back(run.Value(k, kBallOutI) + (sd("i") > 0.0 ? ni(rng) : 0.0));
    trace.x.push_back(run.Value(k, kBallOutX) + (sd("x") > 0.0 ? nx(rng) : 0.0));
  }
  return trace;
}

}  // namespace maglev
