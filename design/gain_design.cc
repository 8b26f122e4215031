#include "design/gain_design.h"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "common/progress.h"
#include "design/lc_loop.h"
#include "design/frequency_margins.h"
#include "tuned_lc/true_characteristic.h"

namespace maglev::design {

std::string GainDesignOptions::Validate() const {
  const TunedLcDesignBounds& b = bounds;
  if (!(b.Kp_min >= 0.0 && b.Kp_max >= b.Kp_min)) return "need 0 <= Kp_min <= Kp_max";
  if (!(b.T_min > 0.0 && b.T_max >= b.T_min)) return "need 0 < T_min <= T_max";
  if (!(b.n_min >= 1 && b.n_max >= b.n_min)) return "need 1 <= n_min <= n_max";
  if (!(b.min_damping >= 0.0 && b.min_damping < 1.0)) return "min damping must be in [0, 1)";
  if (!(goals.max_Ms > 1.0)) return "--max-Ms: must be > 1";
  if (!(goals.min_gain_margin_db >= 0.0 && std::isfinite(goals.min_gain_margin_db))) return "--min-gain-margin: must be >= 0 dB";
  if (!(goals.min_phase_margin_deg >= 0.0 && goals.min_phase_margin_deg < 90.0)) return "--min-phase-margin: must be in [0, 90) deg";
  if (!(goals.max_noise_gain > 0.0)) return "--max-noise-gain: must be > 0";
  if (b.max_gain && !(*b.max_gain > 0.0)) return "max gain must be > 0";
  if (b.max_gain && *b.max_gain - b.n_min < b.Kp_min) {
    std::ostringstream os;  // the ceiling bounds K_p + n, so no gains in the box satisfy it
    os << "max gain " << *b.max_gain << " is below Kp_min + n_min = " << b.Kp_min + b.n_min
       << ": no gains within the bounds satisfy it (--max-gain or [design] max_gain)";
    return os.str();
  }
  if (signs.empty()) return "no sign to search";
  for (int s : signs)
    if (s != -1 && s != 1) return "sign must be -1 or 1";
  if (global_evaluations < 10 || local_evaluations < 0 || restarts < 0)
    return "evaluation budgets must be >= 10 (global) and >= 0 (local, restarts)";
  return "";
}

namespace {

struct Score {
  double abscissa = -HUGE_VAL;
  double damping = 1.0;
};

// The reported score: from AnalyseModes, the full modal analysis of the degree-8 polynomial.
Score Evaluate(const std::vector<TunedLcParameters>& sets, const TunedLcGains& gains) {
  Score score;
  for (const TunedLcParameters& p : sets) {
    const TunedLcModes modes = AnalyseModes(p, gains);
    score.abscissa = std::max(score.abscissa, modes.spectral_abscissa);
    score.damping = std::min(score.damping, modes.min_slow_damping);
  }
  return score;
}

// The searched score: the same quantities from the degree-7 true polynomial of each set, split
// once per set and sign (true_characteristic.h; equal to Evaluate's to rounding).
using Splits = std::vector<TunedLcTrueSplit>;

Splits SplitSets(const std::vector<TunedLcParameters>& sets, int sign) {
  Splits splits;
  for (const TunedLcParameters& p : sets) splits.push_back(SplitTrueCharacteristic(p, sign));
  return splits;
}

Score EvaluateSplit(const Splits& splits, const TunedLcGains& gains) {
  Score score;
  for (const TunedLcTrueSplit& split : splits) {
    const TunedLcStability s = TrueStability(split, gains);
    score.abscissa = std::max(score.abscissa, s.spectral_abscissa);
    score.damping = std::min(score.damping, s.min_slow_damping);
  }
  return score;
}

double Penalised(const Score& s, double min_damping) {
  return s.abscissa + 1e3 * std::max(0.0, min_damping - s.damping);
}

constexpr double kMarginSlack = 2e-3;  // as the ball's search (MarginViolation)

// With margin goals: the ranking of DesignObjective's comment.
double Ranked(const Splits& splits, const TunedLcGains& gains, const Score& s, double min_damping, const LoopGoals& goals) {
  if (!goals.Any()) return Penalised(s, min_damping);
  if (!(s.abscissa < 0.0)) return 1e4 + s.abscissa;
  std::vector<LoopMargins> all;
  for (const TunedLcTrueSplit& split : splits) all.push_back(TunedLcMargins(split, gains, true));
  const double v = MarginViolation(WorstMargins(all), goals, kMarginSlack);
  return v > 0.0 ? 1e3 * (1.0 + v / (1.0 + v)) : Penalised(s, min_damping);
}

// The search box for one n: u in [0,1]^2 maps to K_p (linear) and T (logarithmic).
struct Box {
  double Kp_lo, Kp_hi, logT_lo, logT_hi;
  TunedLcGains Gains(const double* u, int n, int sign) const {
    TunedLcGains g;
    g.Kp = Kp_lo + u[0] * (Kp_hi - Kp_lo);
    g.T = std::pow(10.0, logT_lo + u[1] * (logT_hi - logT_lo));
    g.n = n;
    g.sign = sign;
    return g;
  }
};

struct Search {
  const Splits* splits;
  double min_damping;
  LoopGoals goals;
  Box box;
  int n;
  int sign;
  long evaluations = 0;
  double best_value = HUGE_VAL;
  std::vector<double> best_u = {0.5, 0.5};
  std::exception_ptr error = nullptr;  // an objective's exception (NLopt would keep only "nlopt failure")
};

double NloptObjective(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* s = static_cast<Search*>(data);
  ++s->evaluations;
  double v = 0.0;
  try {
    const TunedLcGains g = s->box.Gains(u.data(), s->n, s->sign);
    v = Ranked(*s->splits, g, EvaluateSplit(*s->splits, g), s->min_damping, s->goals);
  } catch (...) {  // e.g. a root finder that did not converge: stop, and rethrow in RunNlopt
    s->error = std::current_exception();
    throw nlopt::forced_stop();
  }
  if (v < s->best_value) {
    s->best_value = v;
    s->best_u = u;
  }
  return v;
}

// One NLopt run from `start`; NLopt's own exceptions for a roundoff-limited or forced stop
// still leave the best point recorded in `search`.
void RunNlopt(nlopt::algorithm algorithm, int max_evaluations, double xtol, Search& search,
              std::vector<double> start) {
  if (max_evaluations <= 0) return;
  nlopt::opt opt(algorithm, 2);
  opt.set_lower_bounds({0.0, 0.0});
  opt.set_upper_bounds({1.0, 1.0});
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
  if (search.error) std::rethrow_exception(search.error);
}

// The n the search of a sign visits: those whose gain ceiling (it bounds the controller's
// high-frequency gain K_p + n) leaves room for K_p.
std::vector<int> SearchedN(const TunedLcDesignBounds& b) {
  std::vector<int> n;
  for (int k = b.n_min; k <= b.n_max; ++k)
    if (!b.max_gain || std::min(b.Kp_max, *b.max_gain - k) >= b.Kp_min) n.push_back(k);
  return n;
}

// The seeded restart points of one sign's local polish (unit box), in the order used.
using RestartPoints = std::vector<std::vector<double>>;

SignDesign DesignSign(const std::vector<TunedLcParameters>& sets, const GainDesignOptions& o,
                      int sign, const RestartPoints& restart_points,
                      const std::function<void(const std::string&)>& step) {
  const TunedLcDesignBounds& b = o.bounds;
  SignDesign out;
  out.sign = sign;
  struct Candidate {
    int n;
    Search search;
  };
  std::vector<Candidate> candidates;
  const Splits splits = SplitSets(sets, sign);
  for (int n : SearchedN(b)) {
    const double Kp_hi = b.max_gain ? std::min(b.Kp_max, *b.max_gain - n) : b.Kp_max;
    Search s{&splits, b.min_damping, o.goals, {b.Kp_min, Kp_hi, std::log10(b.T_min), std::log10(b.T_max)},
             n, sign};
    RunNlopt(nlopt::GN_DIRECT_L, o.global_evaluations, 0.0, s, {0.5, 0.5});
    out.evaluations += s.evaluations;
    candidates.push_back({n, s});
    step("sign " + std::to_string(sign) + ": global search n = " + std::to_string(n));
  }
  if (candidates.empty()) return out;
  // Local polish of the three best n by the global phase.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.search.best_value < y.search.best_value; });
  if (candidates.size() > 3) candidates.resize(3);
  size_t next_restart = 0;
  for (Candidate& c : candidates) {
    const long before = c.search.evaluations;
    RunNlopt(nlopt::LN_SBPLX, o.local_evaluations, o.local_xtol, c.search, c.search.best_u);
    for (int r = 0; r < o.restarts; ++r)
      RunNlopt(nlopt::LN_SBPLX, o.local_evaluations, o.local_xtol, c.search, restart_points.at(next_restart++));
    out.evaluations += c.search.evaluations - before;
    step("sign " + std::to_string(sign) + ": local polish n = " + std::to_string(c.n));
  }
  const Candidate& best = *std::min_element(
      candidates.begin(), candidates.end(),
      [](const Candidate& x, const Candidate& y) { return x.search.best_value < y.search.best_value; });
  out.gains = best.search.box.Gains(best.search.best_u.data(), best.n, sign);
  const Score score = Evaluate(sets, out.gains);
  out.spectral_abscissa = score.abscissa;
  out.min_slow_damping = score.damping;
  out.modes = AnalyseModes(sets.front(), out.gains);
  std::vector<LoopMargins> all;
  for (size_t k = 0; k < sets.size(); ++k)
    all.push_back(TunedLcMargins(splits[k], out.gains, AnalyseModes(sets[k], out.gains).spectral_abscissa < 0.0));
  out.margins = all.front();
  out.worst_margins = WorstMargins(all);
  out.feasible = score.abscissa < 0.0 && score.damping >= b.min_damping &&
                 (!o.goals.Any() || MarginViolation(out.worst_margins, o.goals, 0.0) == 0.0);
  return out;
}

}  // namespace

double DesignObjective(const std::vector<TunedLcParameters>& sets, const TunedLcGains& gains,
                       double min_damping, const LoopGoals& goals) {
  const Splits splits = SplitSets(sets, gains.sign);
  return Ranked(splits, gains, EvaluateSplit(splits, gains), min_damping, goals);
}

namespace {

std::string Fixed(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

GoalCheck Row(const std::string& name, const std::string& unit, const std::string& sense, double bound,
              double predicted, double measured = NAN) {
  GoalCheck g{name, unit, sense, bound, predicted, measured, false};
  JudgeGoal(&g);
  return g;
}

}  // namespace

void JudgeTunedLcDesign(const TunedLcModel& model, const GainDesignOptions& o, DesignResult* r) {
  r->nominal_gains = model.gains;
  r->nominal_modes = AnalyseModes(model.nominal, model.gains);
  r->model_sign = model.gains.sign;
  r->goals = o.goals;
  const GainDesignResult& result = r->search;
  const SignDesign& best = result.by_sign[result.best];
  const LoopGoals& g = o.goals;
  const LoopMargins& m = best.worst_margins;
  r->checks = {Row("spectral_abscissa", "1/s", "max", 0.0, best.spectral_abscissa),
               Row("min_slow_damping", "", o.bounds.min_damping > 0.0 ? "min" : "", o.bounds.min_damping > 0.0 ? o.bounds.min_damping : NAN,
                   best.min_slow_damping),
               Row("Ms", "", std::isfinite(g.max_Ms) ? "max" : "", std::isfinite(g.max_Ms) ? g.max_Ms : NAN, m.Ms),
               Row("gain_margin", "dB", g.min_gain_margin_db > 0.0 ? "min" : "",
                   g.min_gain_margin_db > 0.0 ? g.min_gain_margin_db : NAN, m.gain_margin_db),
               Row("phase_margin", "deg", g.min_phase_margin_deg > 0.0 ? "min" : "",
                   g.min_phase_margin_deg > 0.0 ? g.min_phase_margin_deg : NAN, m.phase_margin_deg),
               Row("delay_margin", "s", "", NAN, m.delay_margin_s),
               Row("noise_gain", "V/A^2", std::isfinite(g.max_noise_gain) ? "max" : "",
                   std::isfinite(g.max_noise_gain) ? g.max_noise_gain : NAN, m.noise_peak)};
  if (r->verify)  // the nonlinear run's decay rate beside the nearest true root's
    r->checks.push_back(Row("decay_rate", "1/s", "max", 0.0, r->verify->predicted_rate, r->verify->measured.rate));
  r->failure.clear();
  if (!result.feasible()) {
    std::string what = "no gains within the bounds stabilise the model";
    if (best.spectral_abscissa < 0.0) {
      what.clear();
      for (const GoalCheck& c : r->checks)
        if (!c.passes && !c.sense.empty())
          what += (what.empty() ? "" : "; ") + c.name + " " + Fixed(c.predicted) + (c.unit.empty() ? "" : " " + c.unit) +
                  (c.sense == "max" ? " above" : " below") + " the goal " + Fixed(c.bound);
      what = "no gains within the bounds meet the goals (" + what + ")";
    }
    r->failure = what + "; best spectral abscissa " + Fixed(best.spectral_abscissa) + " 1/s (sign " +
                 std::to_string(best.sign) + ")";
  } else if (r->verify && !r->verify->decays) {
    r->failure = "the nonlinear run with the designed gains does not decay";
  }
}

GainDesignResult DesignGains(const std::vector<TunedLcParameters>& sets,
                             const GainDesignOptions& options, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  GainDesignResult result;
  result.parameter_sets = sets.size();
  nlopt::srand(options.seed);  // DIRECT-L and Subplex draw nothing from it; kept for any stochastic stage
  // The restart points of every sign, drawn in sign order from one seeded generator, so that a
  // sign's design does not depend on whether the signs run one after the other or side by side.
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const size_t polished = std::min<size_t>(3, SearchedN(options.bounds).size());
  std::vector<RestartPoints> restart_points(options.signs.size());
  for (RestartPoints& points : restart_points)
    for (size_t k = 0; k < polished * static_cast<size_t>(options.restarts); ++k) {
      const double Kp = unit(rng), logT = unit(rng);
      points.push_back({Kp, logT});
    }
  // Steps: a global search per n and (at most) three local polishes, per sign.
  const int steps = static_cast<int>(options.signs.size()) *
                    (options.bounds.n_max - options.bounds.n_min + 1 + 3);
  int done = 0;
  std::mutex progress_mutex;
  auto step = [&](const std::string& what) {
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress->Update(static_cast<double>(++done) / steps, what);
  };
  // The signs are independent searches: one thread each (the objective reads only `sets`).
  result.by_sign.resize(options.signs.size());
  std::vector<std::exception_ptr> errors(options.signs.size());
  auto design = [&](size_t k) {
    try {
      result.by_sign[k] = DesignSign(sets, options, options.signs[k], restart_points[k], step);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (size_t k = 1; k < options.signs.size(); ++k) threads.emplace_back(design, k);
  design(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  if (progress) progress->Finish();
  for (size_t k = 1; k < result.by_sign.size(); ++k) {
    const SignDesign& c = result.by_sign[k];
    const SignDesign& b = result.by_sign[result.best];
    if ((c.feasible && !b.feasible) ||
        (c.feasible == b.feasible && c.spectral_abscissa < b.spectral_abscissa))
      result.best = k;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace maglev::design
