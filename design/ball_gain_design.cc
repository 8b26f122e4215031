#include "design/ball_gain_design.h"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "ball_levitator/ball_closed_loop.h"
#include "ball_levitator/ball_linear.h"
#include "common/errors.h"
#include "common/progress.h"
#include "design/frequency_margins.h"

namespace maglev::design {

BallGainBounds DefaultBallBounds(const BallModel& model) {
  const BallController& c = model.controller;
  auto check = [](double g, const char* name) {
    if (!(g > 0.0))
      throw InputError(std::string("design: the model file's ") + name +
                       " is not > 0, so there is no default box (its gain × [0.1, 10]); give --" + name +
                       " LO:HI");
  };
  check(c.Kp, "Kp");
  check(c.Ki, "Ki");
  check(c.Kd, "Kd");
  return {0.1 * c.Kp, 10.0 * c.Kp, 0.1 * c.Ki, 10.0 * c.Ki, 0.1 * c.Kd, 10.0 * c.Kd, 0.0, 0.2};
}

std::string BallDesignOptions::Validate() const {
  const BallGainBounds& b = bounds;
  auto range = [](double lo, double hi, const char* name) -> std::string {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo >= 0.0 && hi >= lo))
      return std::string("--") + name + ": need 0 <= LO <= HI";
    return "";
  };
  for (const std::string& why : {range(b.Kp_min, b.Kp_max, "Kp"), range(b.Ki_min, b.Ki_max, "Ki"),
                                 range(b.Kd_min, b.Kd_max, "Kd"), range(b.Tr_min, b.Tr_max, "Tr")})
    if (!why.empty()) return why;
  if (!(b.Kp_max > 0.0)) return "--Kp: need HI > 0 (the loop is open-loop unstable)";
  const BallGoals& g = goals;
  if (!(g.min_damping >= 0.0 && g.min_damping < 1.0)) return "--min-damping: must be in [0, 1)";
  if (!(g.bandwidth_fraction > 0.0 && (g.bandwidth_fraction <= 1.0 || g.bandwidth_fraction == HUGE_VAL)))
    return "--bandwidth: must be in (0, 1]";
  if (!(g.max_overshoot > 0.0)) return "--max-overshoot: must be > 0";
  if (!(g.max_Ms > 1.0)) return "--max-Ms: must be > 1 (|S| = 1 where the loop gain vanishes)";
  if (!(g.min_gain_margin_db >= 0.0 && std::isfinite(g.min_gain_margin_db))) return "--min-gain-margin: must be >= 0 dB";
  if (!(g.min_phase_margin_deg >= 0.0 && g.min_phase_margin_deg < 90.0)) return "--min-phase-margin: must be in [0, 90) deg";
  if (!(g.max_noise_gain > 0.0)) return "--max-noise-gain: must be > 0";
  if (!(origin_radius >= 0.0 && origin_radius < 1.0)) return "origin radius must be in [0, 1)";
  if (!(check_window > 0.0)) return "the step window must be > 0";
  if (global_evaluations < 10 || local_evaluations < 0 || restarts < 0 || max_tightenings < 0)
    return "evaluation budgets must be >= 10 (global) and >= 0 (local, restarts, tightenings)";
  return "";
}

std::vector<BallReferenceStep> ExperimentSteps(const BallModel& model) {
  std::vector<BallReferenceStep> steps;
  double level = model.experiment.r0;
  for (const auto& s : model.experiment.steps) {
    if (s[1] != level) steps.push_back({level, s[1]});
    level = s[1];
  }
  if (steps.empty()) steps.push_back({model.experiment.r0, std::min(model.experiment.r0 + 5e-4, 0.95 * model.gap_max)});
  return steps;
}

BallController WithGains(const BallController& c, const BallGains& g) {
  BallController out = c;
  out.Kp = g.Kp;
  out.Ki = g.Ki;
  out.Kd = g.Kd;
  out.Tf = g.Tf;
  out.Tr = g.Tr;
  return out;
}

namespace {

BallPoleSummary Summarise(std::vector<std::complex<double>> poles, double Ts, double origin_radius) {
  BallPoleSummary s;
  s.poles = std::move(poles);
  s.problem.clear();
  s.spectral_radius = -1.0;
  s.min_damping = 1.0;
  for (const std::complex<double>& z : s.poles) {
    const double a = std::abs(z);
    if (a > s.spectral_radius) {
      s.spectral_radius = a;
      s.dominant = z;
    }
    if (a >= origin_radius && a > 0.0) {
      const std::complex<double> sz = std::log(z) / Ts;
      const double zeta = std::abs(sz) > 0.0 ? -sz.real() / std::abs(sz) : 0.0;
      s.min_damping = std::min(s.min_damping, zeta);
    }
  }
  s.dominant_abs_s = std::abs(std::log(s.dominant)) / Ts;
  return s;
}

}  // namespace

BallPoleSummary SummarisePoles(const BallModel& model, const BallValues& values, const BallController& controller,
                               double r, double origin_radius) {
  try {
    return Summarise(ClosedLoopPoles(model, values, controller, r), controller.Ts, origin_radius);
  } catch (const SolverError& e) {
    BallPoleSummary s;
    s.problem = e.what();
    return s;
  }
}

namespace {

constexpr int kStepSample = 11;        // the step falls between samples 10 and 11
constexpr double kLimitMargin = 0.02;  // the search keeps u this fraction of (u_max − u_min) off the limits
constexpr int kMaxPredictedSamples = 5000;
// The search holds the margins this far inside their goals (MarginViolation: 0.2 % of Ms,
// 0.05 dB, 0.2°), so that the verification's measurement (which agrees with the linear loop to
// ~1e-4) is not decided by rounding.
constexpr double kMarginSlack = 2e-3;

struct StepRun {
  BallStepCheck check;
  OutputRun run;
  std::vector<double> times;
  int saturated_samples = 0;
};

// The overshoot and settling time of a completed run (in place).
void Transient(const BallModel& model, const BallValues& values, StepRun* run) {
  BallStepCheck& k = run->check;
  const double x_from = OperatingPoint(model, values, k.r_from).x;
  const double x_to = OperatingPoint(model, values, k.r_to).x;
  const double dx = x_to - x_from, size = std::fabs(dx);
  k.overshoot = 0.0;
  k.settling_time = 0.0;
  const double Ts = run->times.size() > 1 ? run->times[1] - run->times[0] : 0.0;
  for (size_t i = 0; i < run->times.size(); ++i) {
    if (run->times[i] < k.t_step) continue;
    const double x = run->run.Value(i, kBallOutX);
    k.overshoot = std::max(k.overshoot, (dx > 0 ? x - x_to : x_to - x) / size);
    if (std::fabs(x - x_to) > 0.02 * size) k.settling_time = run->times[i] - k.t_step + Ts;
  }
}

// The half DAC step by which the checks keep u off its limits.
double LimitTolerance(const BallController& c) {
  const double lsb = c.dac_bits > 0 ? (c.dac_max - c.dac_min) / (std::ldexp(1.0, c.dac_bits) - 1.0) : 0.0;
  return std::max(0.5 * lsb, 1e-9 * (c.u_max - c.u_min));
}

StepRun RunStep(const BallModel& model, const BallValues& values, const BallController& c,
                const BallReferenceStep& step, double window, bool quantise, double rtol) {
  StepRun out;
  BallStepCheck& k = out.check;
  k.r_from = step.r_from;
  k.r_to = step.r_to;
  k.t_step = (kStepSample - 0.5) * c.Ts;
  k.window = window;
  const auto n = static_cast<size_t>(std::ceil((k.t_step + window) / c.Ts));
  for (size_t i = 0; i <= n; ++i) out.times.push_back(static_cast<double>(i) * c.Ts);
  BallLoopRequest req;
  req.values = values;
  const double t_step = k.t_step, from = step.r_from, to = step.r_to;
  req.reference = [=](double t) { return t < t_step ? from : to; };
  req.rtol = rtol;
  req.quantise = quantise;
  BallModel with = model;  // SimulateBallLoop runs the model's own controller
  with.controller = c;
  try {
    out.run = SimulateBallLoop(with, req, out.times);
  } catch (const SolverError& e) {
    k.problem = e.what();
    return out;
  }
  k.problem.clear();
  k.u_min = HUGE_VAL;
  k.u_max = -HUGE_VAL;
  const double tol = LimitTolerance(c);
  for (size_t i = 0; i < out.times.size(); ++i) {
    const double u = out.run.Value(i, kBallOutU);
    k.u_min = std::min(k.u_min, u);
    k.u_max = std::max(k.u_max, u);
    k.peak_drive = std::max(k.peak_drive, std::fabs(values[kBallAmpGain] * u));
    if (u <= c.u_min + tol || u >= c.u_max - tol) ++out.saturated_samples;
  }
  k.within_limits = out.saturated_samples == 0 && k.peak_drive < model.amp_limit;
  Transient(with, values, &out);
  return out;
}

// The search's fixed parts: each set's plant at r0 and the nominal plant at each step's new
// level, discretised once (when the Ki box excludes 0, the rest points do not move with the
// gains), the steps, and the goals' targets.
struct Context {
  const BallModel* model;
  const std::vector<BallValues>* sets;
  const BallDesignOptions* options;
  std::vector<BallReferenceStep> steps;
  bool cached = false;
  std::vector<BallPlantAt> set_plants, step_plants;
  double overshoot_target = 0.25;
  double limit_margin = kLimitMargin;
};

struct Evaluation {
  std::string problem;  // "" if every set has a rest point
  double radius = HUGE_VAL, damping = -1.0, bandwidth_ratio = HUGE_VAL;
  std::vector<LoopMargins> margins;         // per set
  LoopMargins worst;                        // field by field over the sets
  std::vector<BallStepPrediction> steps;    // nominal set
  double violation = HUGE_VAL;
  double value = 4.0;
};

// The steps' relative violations of the overshoot target and the drive's limits (with the
// search's margin) for the predictions `steps`.
double StepViolation(const Context& ctx, const BallController& c, const std::vector<BallStepPrediction>& steps) {
  const double span = c.u_max - c.u_min, limit = ctx.model->amp_limit;
  double v = 0.0;
  for (const BallStepPrediction& s : steps) {
    v += std::max(0.0, s.overshoot - ctx.overshoot_target) / std::max(ctx.options->goals.max_overshoot, 0.01);
    v += std::max(0.0, c.u_min + ctx.limit_margin * span - s.u_min) / span +
         std::max(0.0, s.u_max - (c.u_max - ctx.limit_margin * span)) / span +
         std::max(0.0, s.peak_drive - (1.0 - ctx.limit_margin) * limit) / limit;
  }
  return v;
}

std::vector<BallStepPrediction> PredictSteps(const Context& ctx, const std::vector<BallPlantAt>& plants,
                                             const BallController& c) {
  std::vector<BallStepPrediction> out;
  const double amp = ctx.sets->front()[kBallAmpGain];
  for (size_t k = 0; k < plants.size(); ++k)
    out.push_back(PredictBallStep(plants[k], c, amp, ctx.steps[k].r_from, ctx.steps[k].r_to, kStepSample,
                                  kMaxPredictedSamples));
  return out;
}

Evaluation Evaluate(const Context& ctx, const BallGains& g, bool final_design) {
  const BallModel& model = *ctx.model;
  const BallDesignOptions& o = *ctx.options;
  const BallGoals& goals = o.goals;
  const BallController c = WithGains(model.controller, g);
  Evaluation e;
  std::vector<BallPlantAt> fresh_sets, fresh_steps;
  try {
    if (!ctx.cached) {
      for (const BallValues& v : *ctx.sets) fresh_sets.push_back(PrepareBallPlant(model, v, c, model.experiment.r0));
      for (const BallReferenceStep& s : ctx.steps) fresh_steps.push_back(PrepareBallPlant(model, ctx.sets->front(), c, s.r_to));
    }
  } catch (const SolverError& err) {
    e.problem = err.what();
    return e;
  }
  const std::vector<BallPlantAt>& sets = ctx.cached ? ctx.set_plants : fresh_sets;
  const std::vector<BallPlantAt>& steps = ctx.cached ? ctx.step_plants : fresh_steps;
  // Poles of every set.
  e.radius = -1.0, e.damping = 1.0, e.bandwidth_ratio = 0.0;
  const double limit = std::isfinite(goals.bandwidth_fraction) ? goals.bandwidth_fraction * M_PI / c.Ts : HUGE_VAL;
  std::vector<bool> stable;
  for (const BallPlantAt& p : sets) {
    const BallPoleSummary s = Summarise(ClosedLoopPoles(ClosedLoopSystem(p.plant, c).F), c.Ts, o.origin_radius);
    e.radius = std::max(e.radius, s.spectral_radius);
    e.damping = std::min(e.damping, s.min_damping);
    e.bandwidth_ratio = std::max(e.bandwidth_ratio, s.dominant_abs_s / limit);
    stable.push_back(s.spectral_radius < 1.0);
  }
  if (!(e.radius < 1.0) && !final_design) {
    e.value = 2.0 + (1.0 - 1.0 / e.radius);
    return e;
  }
  for (size_t k = 0; k < sets.size(); ++k) e.margins.push_back(BallMargins(sets[k], c, stable[k], final_design));
  e.worst = WorstMargins(e.margins);
  e.steps = PredictSteps(ctx, steps, c);
  if (!(e.radius < 1.0)) {
    e.value = 2.0 + (1.0 - 1.0 / e.radius);
    return e;
  }
  // The goals' relative violations.
  const LoopGoals loop_goals{goals.max_Ms, goals.min_gain_margin_db, goals.min_phase_margin_deg, goals.max_noise_gain};
  double v = MarginViolation(e.worst, loop_goals, kMarginSlack);
  if (goals.min_damping > 0.0) v += std::max(0.0, goals.min_damping - e.damping);
  if (std::isfinite(limit)) v += std::max(0.0, e.bandwidth_ratio - 1.0);
  v += StepViolation(ctx, c, e.steps);
  e.violation = v;
  e.value = v > 0.0 ? 1.0 + v / (1.0 + v) : e.radius;
  return e;
}

// Stage 2: the smallest prefilter in [Tr_min, Tr_max] whose linear steps meet the step goals
// (bisection to 1e-4 of the box; Tr_max if even that misses them).
double ChoosePrefilter(const Context& ctx, BallGains g) {
  const BallGainBounds& b = ctx.options->bounds;
  std::vector<BallPlantAt> fresh;
  if (!ctx.cached) {
    const BallController c = WithGains(ctx.model->controller, g);
    for (const BallReferenceStep& s : ctx.steps) fresh.push_back(PrepareBallPlant(*ctx.model, ctx.sets->front(), c, s.r_to));
  }
  const std::vector<BallPlantAt>& plants = ctx.cached ? ctx.step_plants : fresh;
  auto meets = [&](double Tr) {
    g.Tr = Tr;
    const BallController c = WithGains(ctx.model->controller, g);
    return StepViolation(ctx, c, PredictSteps(ctx, plants, c)) == 0.0;
  };
  if (meets(b.Tr_min) || !meets(b.Tr_max)) return meets(b.Tr_min) ? b.Tr_min : b.Tr_max;
  double lo = b.Tr_min, hi = b.Tr_max;
  while (hi - lo > 1e-4 * (b.Tr_max - b.Tr_min)) {
    const double mid = 0.5 * (lo + hi);
    (meets(mid) ? hi : lo) = mid;
  }
  return hi;
}

// [0,1]^3 → gains: logarithmic where the lower bound is > 0, else linear.
double Map(double lo, double hi, double u) {
  return lo > 0.0 ? lo * std::pow(hi / lo, u) : lo + u * (hi - lo);
}

struct Search {
  const Context* ctx;
  Progress* progress;
  long evaluations = 0;
  long budget = 1;
  double best_value = HUGE_VAL;
  std::vector<double> best_u = {0.5, 0.5, 0.5};
  BallGains Gains(const double* u) const {
    const BallGainBounds& b = ctx->options->bounds;
    return {Map(b.Kp_min, b.Kp_max, u[0]), Map(b.Ki_min, b.Ki_max, u[1]), Map(b.Kd_min, b.Kd_max, u[2]),
            ctx->model->controller.Tf, b.Tr_max};
  }
};

double NloptObjective(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* s = static_cast<Search*>(data);
  ++s->evaluations;
  if (s->progress && s->evaluations % 10 == 0)
    s->progress->Update(std::min(1.0, static_cast<double>(s->evaluations) / static_cast<double>(s->budget)),
                        "evaluation " + std::to_string(s->evaluations));
  const double v = Evaluate(*s->ctx, s->Gains(u.data()), false).value;
  if (v < s->best_value) {
    s->best_value = v;
    s->best_u = u;
  }
  return v;
}

void RunNlopt(nlopt::algorithm algorithm, int max_evaluations, double xtol, Search& search,
              std::vector<double> start) {
  if (max_evaluations <= 0) return;
  nlopt::opt opt(algorithm, 3);
  opt.set_lower_bounds({0.0, 0.0, 0.0});
  opt.set_upper_bounds({1.0, 1.0, 1.0});
  opt.set_min_objective(NloptObjective, &search);
  opt.set_maxeval(max_evaluations);
  if (xtol > 0.0) opt.set_xtol_abs(xtol);
  if (algorithm == nlopt::LN_SBPLX) opt.set_initial_step(0.05);
  double value = 0.0;
  try {
    opt.optimize(start, value);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
  }
}

std::string Number(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

Context MakeContext(const BallModel& model, const std::vector<BallValues>& sets, const BallDesignOptions& o) {
  Context ctx{&model, &sets, &o, ExperimentSteps(model), false, {}, {}, 0.25, kLimitMargin};
  ctx.overshoot_target = o.goals.max_overshoot;
  ctx.cached = o.bounds.Ki_min > 0.0 && model.controller.Ki != 0.0;
  if (ctx.cached) {
    try {
      for (const BallValues& v : sets)
        ctx.set_plants.push_back(PrepareBallPlant(model, v, model.controller, model.experiment.r0));
      for (const BallReferenceStep& s : ctx.steps)
        ctx.step_plants.push_back(PrepareBallPlant(model, sets.front(), model.controller, s.r_to));
    } catch (const SolverError&) {
      ctx.cached = false;  // a rest point missing: every evaluation says so
      ctx.set_plants.clear();
      ctx.step_plants.clear();
    }
  }
  return ctx;
}

GoalCheck Goal(const std::string& name, const std::string& unit, const std::string& sense, double bound,
               double predicted, double measured) {
  GoalCheck g{name, unit, sense, bound, predicted, measured, false};
  JudgeGoal(&g);
  return g;
}

// The goals' rows shared by the design and its verification: margins (predicted; measured
// where given), the steps' overshoot and limits (predicted and measured).
struct StepFigures {
  double overshoot = -HUGE_VAL, settling = -HUGE_VAL, u_min = HUGE_VAL, u_max = -HUGE_VAL, peak = -HUGE_VAL;
};

std::vector<GoalCheck> GoalRows(const BallModel& model, const BallGoals& goals, const LoopMargins& predicted,
                                const LoopMargins* measured, const StepFigures& p, const StepFigures& m,
                                double damping, double dominant_abs_s, double Ts) {
  const BallController& c = model.controller;
  const double tol = LimitTolerance(c), nan = NAN;
  auto meas = [&](double LoopMargins::*f) { return measured ? measured->*f : nan; };
  std::vector<GoalCheck> rows;
  rows.push_back(Goal("overshoot", "", "max", goals.max_overshoot, p.overshoot, m.overshoot));
  rows.push_back(Goal("settling_time", "s", "", nan, p.settling, m.settling));
  rows.push_back(Goal("u_min", "V", "min", c.u_min + tol, p.u_min, m.u_min));
  rows.push_back(Goal("u_max", "V", "max", c.u_max - tol, p.u_max, m.u_max));
  rows.push_back(Goal("peak_drive", model.amplifier == BallAmplifier::kCurrent ? "A" : "V", "max", model.amp_limit,
                      p.peak, m.peak));
  rows.push_back(Goal("Ms", "", "max", goals.max_Ms, predicted.Ms, meas(&LoopMargins::Ms)));
  rows.push_back(Goal("gain_margin", "dB", "min", goals.min_gain_margin_db, predicted.gain_margin_db,
                      meas(&LoopMargins::gain_margin_db)));
  rows.push_back(Goal("phase_margin", "deg", "min", goals.min_phase_margin_deg, predicted.phase_margin_deg,
                      meas(&LoopMargins::phase_margin_deg)));
  rows.push_back(Goal("delay_margin", "s", "", nan, predicted.delay_margin_s, meas(&LoopMargins::delay_margin_s)));
  rows.push_back(Goal("noise_gain", "V/V", std::isfinite(goals.max_noise_gain) ? "max" : "",
                      std::isfinite(goals.max_noise_gain) ? goals.max_noise_gain : nan, predicted.noise_peak,
                      meas(&LoopMargins::noise_peak)));
  if (goals.min_damping > 0.0) rows.push_back(Goal("min_damping", "", "min", goals.min_damping, damping, nan));
  if (std::isfinite(goals.bandwidth_fraction))
    rows.push_back(Goal("dominant_abs_s", "rad/s", "max", goals.bandwidth_fraction * M_PI / Ts, dominant_abs_s, nan));
  return rows;
}

StepFigures Figures(const std::vector<BallStepPrediction>& steps) {
  StepFigures f;
  for (const BallStepPrediction& s : steps) {
    f.overshoot = std::max(f.overshoot, s.overshoot);
    f.settling = std::max(f.settling, s.settling_time);
    f.u_min = std::min(f.u_min, s.u_min);
    f.u_max = std::max(f.u_max, s.u_max);
    f.peak = std::max(f.peak, s.peak_drive);
  }
  return f;
}

StepFigures Figures(const std::vector<BallStepCheck>& steps) {
  std::vector<BallStepPrediction> runs;  // the runs' figures in the predictions' form
  for (const BallStepCheck& s : steps) {
    if (!s.problem.empty()) return {HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, HUGE_VAL};
    runs.push_back({s.overshoot, s.settling_time, s.u_min, s.u_max, s.peak_drive});
  }
  return Figures(runs);
}

// The window after a step: long enough for the predicted transient to settle twice over.
double StepWindow(const BallStepPrediction& p, double at_least) {
  return std::clamp(2.0 * p.settling_time + 0.1, at_least, 3.0);
}

}  // namespace

BallStepCheck SimulateStep(const BallModel& model, const BallValues& values, const BallController& controller,
                           const BallReferenceStep& step, double window) {
  return RunStep(model, values, controller, step, window, true, 1e-7).check;
}

double BallDesignObjective(const BallModel& model, const std::vector<BallValues>& sets, const BallGains& gains,
                           const BallDesignOptions& options, double overshoot_target) {
  return BallDesignObjectives(model, sets, {gains}, options, overshoot_target).front();
}

std::vector<double> BallDesignObjectives(const BallModel& model, const std::vector<BallValues>& sets,
                                         const std::vector<BallGains>& gains, const BallDesignOptions& options,
                                         double overshoot_target) {
  Context ctx = MakeContext(model, sets, options);
  ctx.overshoot_target = overshoot_target;
  std::vector<double> out;
  for (const BallGains& g : gains) out.push_back(Evaluate(ctx, g, false).value);
  return out;
}

BallDesignResult DesignBallGains(const BallModel& model, const std::vector<BallValues>& sets,
                                 const BallDesignOptions& o, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (const std::string why = o.Validate(); !why.empty()) throw InputError("design: " + why);
  BallDesignResult r;
  const BallController& mc = model.controller;
  r.goals = o.goals;
  r.origin_radius = o.origin_radius;
  r.bandwidth_limit = std::isfinite(o.goals.bandwidth_fraction) ? o.goals.bandwidth_fraction * M_PI / mc.Ts : HUGE_VAL;
  r.operating_gap = model.experiment.r0;
  r.Ts = mc.Ts;
  r.parameter_sets = sets.size();
  r.model_gains = {mc.Kp, mc.Ki, mc.Kd, mc.Tf, mc.Tr};
  r.model_poles = SummarisePoles(model, sets.front(), mc, r.operating_gap, o.origin_radius);
  Context ctx = MakeContext(model, sets, o);
  {
    const Evaluation m = Evaluate(ctx, r.model_gains, true);
    r.model_worst_radius = m.radius;
    if (!m.margins.empty()) r.model_margins = m.margins.front();
  }

  nlopt::srand(o.seed);  // DIRECT-L and Subplex draw nothing from it; kept for any stochastic stage
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> restarts;
  for (int k = 0; k < o.restarts; ++k) restarts.push_back({unit(rng), unit(rng), unit(rng)});
  Search search{&ctx, progress};
  search.budget = o.global_evaluations + static_cast<long>(o.local_evaluations) * (1 + o.restarts);
  RunNlopt(nlopt::GN_DIRECT_L, o.global_evaluations, 0.0, search, {0.5, 0.5, 0.5});
  RunNlopt(nlopt::LN_SBPLX, o.local_evaluations, o.local_xtol, search, search.best_u);
  for (const std::vector<double>& u : restarts) RunNlopt(nlopt::LN_SBPLX, o.local_evaluations, o.local_xtol, search, u);

  // Stage 2 and the final design: the prefilter, then the steps run in the nonlinear quantised
  // loop; where these miss the overshoot goal or the limits that the linear prediction met, the
  // prefilter is chosen again with the linear target tightened by the difference (and 0.5 %
  // more) or the limit margin widened by 2 % of the output range.
  Evaluation e;
  r.gains = search.Gains(search.best_u.data());
  for (int round = 0;; ++round) {
    r.gains.Tr = ChoosePrefilter(ctx, r.gains);
    e = Evaluate(ctx, r.gains, true);
    r.steps.clear();
    const BallController c = WithGains(mc, r.gains);
    for (size_t k = 0; k < ctx.steps.size(); ++k) {
      const double window = k < e.steps.size() ? StepWindow(e.steps[k], o.check_window) : o.check_window;
      BallStepCheck check = RunStep(model, sets.front(), c, ctx.steps[k], window, true, 1e-7).check;
      if (k < e.steps.size()) check.predicted = e.steps[k];
      r.steps.push_back(check);
    }
    if (!(e.violation == 0.0) || round >= o.max_tightenings) break;
    double excess = 0.0;
    bool limits = true;
    for (const BallStepCheck& k : r.steps) {
      if (!k.problem.empty()) limits = false;
      else {
        excess = std::max(excess, k.overshoot - o.goals.max_overshoot);
        limits = limits && k.within_limits;
      }
    }
    if (excess <= 0.0 && limits) break;
    if (excess > 0.0) ctx.overshoot_target -= excess + 0.005;
    if (!limits) ctx.limit_margin += 0.02;
    if (ctx.overshoot_target <= 0.0) break;
    ++r.tightenings;
  }
  if (progress) progress->Finish();
  r.evaluations = search.evaluations;
  r.overshoot_target = ctx.overshoot_target;

  const BallController c = WithGains(mc, r.gains);
  r.poles = SummarisePoles(model, sets.front(), c, r.operating_gap, o.origin_radius);
  r.worst_radius = e.radius;
  r.worst_damping = e.damping;
  if (!e.margins.empty()) {
    r.margins = e.margins.front();
    r.worst_margins = e.worst;
  }
  const StepFigures predicted = Figures(e.steps), measured = Figures(r.steps);
  r.predicted_overshoot = predicted.overshoot;
  r.worst_overshoot = measured.overshoot;
  r.checks = GoalRows(model, o.goals, r.worst_margins, nullptr, predicted, measured, e.damping,
                      r.poles.dominant_abs_s, mc.Ts);
  std::vector<std::string> why;
  if (!e.problem.empty()) why.push_back(e.problem);
  else if (!(e.radius < 1.0))
    why.push_back("no gains within the bounds stabilise the loop (best worst spectral radius " + Number(e.radius) + ")");
  for (const GoalCheck& g : r.checks) {
    if (g.passes || g.sense.empty() || !e.problem.empty() || !(e.radius < 1.0)) continue;
    const bool nonlinear = !std::isnan(g.measured);
    why.push_back(g.name + " " + Number(nonlinear ? g.measured : g.predicted) + (g.unit.empty() ? "" : " " + g.unit) +
                  (nonlinear ? " (nonlinear steps)" : "") + (g.sense == "max" ? " above " : " below ") +
                  "the goal " + Number(g.bound));
  }
  for (const BallStepCheck& k : r.steps)
    if (!k.problem.empty()) why.push_back("the nonlinear step " + Number(k.r_from) + " -> " + Number(k.r_to) + " m: " + k.problem);
  r.feasible = why.empty();
  r.failure.clear();
  for (size_t k = 0; k < why.size(); ++k) r.failure += (k ? "; " : "") + why[k];
  if (!r.feasible && e.radius < 1.0) r.failure += " (spectral radius " + Number(e.radius) + ")";
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

BallVerification VerifyBallGains(const BallModel& model, const BallGains& gains, const BallDesignOptions& o) {
  BallVerification v;
  const BallController c = WithGains(model.controller, gains);
  const std::vector<BallReferenceStep> steps = ExperimentSteps(model);
  const BallValues& values = model.values;
  const double amp = values[kBallAmpGain];
  // The linear predictions (nominal set): margins at r0, each step at its new level.
  BallPlantAt at_r0;
  std::vector<BallStepPrediction> predicted;
  try {
    at_r0 = PrepareBallPlant(model, values, c, model.experiment.r0);
    for (const BallReferenceStep& s : steps)
      predicted.push_back(PredictBallStep(PrepareBallPlant(model, values, c, s.r_to), c, amp, s.r_from, s.r_to,
                                          kStepSample, kMaxPredictedSamples));
  } catch (const SolverError& e) {
    v.step.problem = e.what();
    return v;
  }
  const BallPoleSummary poles = Summarise(ClosedLoopPoles(ClosedLoopSystem(at_r0.plant, c).F), c.Ts, o.origin_radius);
  const LoopMargins margins = BallMargins(at_r0, c, poles.spectral_radius < 1.0, false);
  v.predicted_decay = SummarisePoles(model, values, c, steps.front().r_to, o.origin_radius).spectral_radius;
  const double samples_to = v.predicted_decay < 1.0 && v.predicted_decay > 0.0 ? std::log(1e-7) / std::log(v.predicted_decay) : 1e9;
  const double window = std::clamp(1.2 * samples_to * c.Ts, o.check_window, 5.0);
  // The lab's loop, quantised: the transient figures and the limits of every step.
  StepRun first;
  for (size_t k = 0; k < steps.size(); ++k) {
    StepRun q = RunStep(model, values, c, steps[k], window, true, 1e-9);
    q.check.predicted = predicted[k];
    v.steps.push_back(q.check);
    if (k == 0) first = std::move(q);
  }
  v.step = v.steps.front();
  const StepFigures measured = Figures(v.steps);
  v.overshoot = measured.overshoot;
  v.settling_time = measured.settling;
  // The first step unquantised (the linearisation leaves quantisation out): the error envelope
  // env_k = max_{j>=k} |x_j − x_to| fitted by log env = a + k log ρ where it lies in
  // [1e-6, 1e-3] |step| (the asymptotic tail, above the integrator's error).
  // The prefilter is outside the loop and would set the tail with its own pole Tr/(Tr + Ts):
  // the loop's decay is measured with it off, as a disturbance would excite the loop.
  BallController loop_only = c;
  loop_only.Tr = 0.0;
  const StepRun u = RunStep(model, values, loop_only, steps.front(), window, false, 1e-10);
  if (u.check.problem.empty()) {
    const double x_from = OperatingPoint(model, values, steps.front().r_from).x;
    const double x_to = OperatingPoint(model, values, steps.front().r_to).x;
    const double size = std::fabs(x_to - x_from);
    std::vector<double> env(u.times.size());
    double m = 0.0;
    for (size_t i = u.times.size(); i-- > 0;) {
      m = std::max(m, std::fabs(u.run.Value(i, kBallOutX) - x_to));
      env[i] = m;
    }
    double sk = 0, sy = 0, skk = 0, sky = 0;
    int n = 0;
    for (size_t i = 0; i < env.size(); ++i) {
      if (u.times[i] < u.check.t_step || env[i] > 1e-3 * size || env[i] < 1e-6 * size) continue;
      const double k = static_cast<double>(i), y = std::log(env[i]);
      sk += k, sy += y, skk += k * k, sky += k * y, ++n;
    }
    v.fit_samples = n;
    if (n >= 10) v.measured_decay = std::exp((n * sky - sk * sy) / (n * skk - sk * sk));
  }
  v.decay_tolerance = 0.1 * (1.0 - v.predicted_decay);
  // The loop's frequency response measured at the predicted critical frequencies (2 mV, after
  // the switch-on transient has decayed to 1e-6).
  LoopMargins& mm = v.measured_margins;
  mm.break_point = margins.break_point;
  mm.noise_unit = margins.noise_unit;
  mm.max_rad_s = margins.max_rad_s;
  if (margins.problem.empty()) {
    const int settle = std::clamp(static_cast<int>(std::log(1e-6) / std::log(std::max(poles.spectral_radius, 0.5))), 200, 4000);
    auto measure = [&](double w) {
      return MeasureBallLoop(model, values, c, model.experiment.r0, w, 2e-3, settle);
    };
    try {
      mm.problem.clear();
      if (std::isfinite(margins.crossover_rad_s)) {
        const BallMeasuredLoop at = measure(margins.crossover_rad_s);
        mm.crossover_rad_s = at.omega;
        mm.phase_margin_deg = std::fabs(std::remainder(std::arg(at.L) + M_PI, 2.0 * M_PI)) * 180.0 / M_PI;
      } else {
        mm.phase_margin_deg = HUGE_VAL;
      }
      if (std::isfinite(margins.delay_crossover_rad_s)) {
        const BallMeasuredLoop at = measure(margins.delay_crossover_rad_s);
        double lag = std::fmod(std::arg(at.L) - M_PI, 2.0 * M_PI);
        if (lag < 0.0) lag += 2.0 * M_PI;
        mm.delay_crossover_rad_s = at.omega;
        mm.delay_margin_s = lag / at.omega;
        mm.delay_margin_samples = mm.delay_margin_s / c.Ts;
      } else {
        mm.delay_margin_s = HUGE_VAL;
      }
      mm.gain_margin_up_db = mm.gain_margin_down_db = HUGE_VAL;
      if (std::isfinite(margins.gain_margin_up_rad_s)) {
        const BallMeasuredLoop at = measure(margins.gain_margin_up_rad_s);
        mm.gain_margin_up_rad_s = at.omega;
        mm.gain_margin_up_db = -20.0 * std::log10(std::abs(at.L));
      }
      if (std::isfinite(margins.gain_margin_down_rad_s)) {
        const BallMeasuredLoop at = measure(margins.gain_margin_down_rad_s);
        mm.gain_margin_down_rad_s = at.omega;
        mm.gain_margin_down_db = 20.0 * std::log10(std::abs(at.L));
      }
      mm.gain_margin_db = std::min(mm.gain_margin_up_db, mm.gain_margin_down_db);
      const BallMeasuredLoop at_ms = measure(margins.Ms_rad_s);
      mm.Ms_rad_s = at_ms.omega;
      mm.Ms = 1.0 / std::abs(1.0 + at_ms.L);
      const BallMeasuredLoop at_noise = measure(margins.noise_peak_rad_s);
      mm.noise_peak_rad_s = at_noise.omega;
      mm.noise_peak = std::abs(ControllerResponse(c, at_noise.omega * c.Ts)) / std::abs(1.0 + at_noise.L);
    } catch (const SolverError& e) {
      mm.problem = std::string("the measurement run failed: ") + e.what();
    }
  } else {
    mm.problem = margins.problem;
  }
  v.checks = GoalRows(model, o.goals, margins, mm.problem.empty() ? &mm : nullptr, Figures(predicted), measured,
                      poles.min_damping, poles.dominant_abs_s, c.Ts);
  v.checks.push_back(Goal("decay_per_sample", "", "match", v.decay_tolerance, v.predicted_decay, v.measured_decay));
  v.passes = mm.problem.empty() && measured.overshoot != HUGE_VAL;
  for (const GoalCheck& g : v.checks) v.passes = v.passes && g.passes;
  for (const BallStepCheck& k : v.steps) v.passes = v.passes && k.within_limits;
  return v;
}

}  // namespace maglev::design
