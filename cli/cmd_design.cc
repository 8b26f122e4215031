// maglev design: NLopt search of the tuned-LC current-feedback gains (K_p, T, n), or, for a
// ball_levitator model, of its digital PID gains (Kp, Ki, Kd) (design/ball_gain_design.h).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <optional>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/output_paths.h"
#include "common/errors.h"
#include "common/progress.h"
#include "ball_levitator/ball_model.h"
#include "design/ball_gain_design.h"
#include "design/ball_identified_sets.h"
#include "design/gain_design.h"
#include "design/identified_sets.h"
#include "design/verify.h"
#include "io/atomic_file.h"
#include "io/model_system.h"
#include "results/results_json.h"
#include "results/results_text.h"
#include "tuned_lc/model.h"

namespace maglev::cli {
namespace {

struct DesignCliOptions {
  std::string model;
  std::string Kp, T, n;  // "LO:HI"
  std::string Ki, Kd, Tr;  // "LO:HI", ball_levitator
  std::optional<double> min_damping, max_gain;
  std::optional<double> max_overshoot;  // ball_levitator: fraction of the step
  std::optional<double> max_Ms, min_gain_margin, min_phase_margin, max_noise_gain;  // the loop's goals
  std::optional<double> bandwidth;  // ball_levitator: dominant |s| <= bandwidth x pi/Ts
  std::string sign;  // "-1", "1" or "both"; default the model file's
  uint64_t seed = 1;
  bool verify = false;
  std::string json;
  std::string robust_from;  // results JSON of `maglev identify` on this model
  int robust_samples = 16;
};

std::pair<double, double> ParseRange(const std::string& option, const std::string& text) {
  const size_t colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    size_t used = 0;
    const double lo = std::stod(text.substr(0, colon), &used);
    if (used != colon) throw std::invalid_argument("trailing");
    const std::string hi_text = text.substr(colon + 1);
    const double hi = std::stod(hi_text, &used);
    if (used != hi_text.size()) throw std::invalid_argument("trailing");
    if (!(lo <= hi)) throw InputError(option + ": need LO <= HI (got '" + text + "')");
    return {lo, hi};
  } catch (const std::logic_error&) {
    throw InputError(option + ": expected LO:HI, got '" + text + "'");
  }
}

// The command as the user could retype it (recorded in the results JSON): every option that
// changes the numbers, the search bounds as used (the model file's [design] unless given).
std::string DesignCommandLine(const DesignCliOptions& o, const design::GainDesignOptions& opt) {
  const TunedLcDesignBounds& b = opt.bounds;
  std::ostringstream os;
  os << "maglev design --model " << o.model << " --Kp " << Exact(b.Kp_min) << ":" << Exact(b.Kp_max)
     << " --T " << Exact(b.T_min) << ":" << Exact(b.T_max) << " --n " << b.n_min << ":" << b.n_max
     << " --min-damping " << Exact(b.min_damping);
  if (b.max_gain) os << " --max-gain " << Exact(*b.max_gain);
  const LoopGoals& g = opt.goals;
  if (std::isfinite(g.max_Ms)) os << " --max-Ms " << Exact(g.max_Ms);
  if (g.min_gain_margin_db > 0.0) os << " --min-gain-margin " << Exact(g.min_gain_margin_db);
  if (g.min_phase_margin_deg > 0.0) os << " --min-phase-margin " << Exact(g.min_phase_margin_deg);
  if (std::isfinite(g.max_noise_gain)) os << " --max-noise-gain " << Exact(g.max_noise_gain);
  os << " --sign " << (opt.signs.size() > 1 ? std::string("both") : std::to_string(opt.signs.front()));
  os << " --seed " << o.seed;
  if (o.verify) os << " --verify";
  if (!o.robust_from.empty())
    os << " --robust-from " << o.robust_from << " --robust-samples " << o.robust_samples;
  os << " --json " << o.json;
  return os.str();
}

void RunDesign(const DesignCliOptions& o) {
  CheckOutputPaths({o.model, o.robust_from}, {{"--json", o.json}});
  const TunedLcModel model = LoadTunedLcModel(o.model);
  design::GainDesignOptions opt;
  opt.bounds = model.design;
  opt.seed = o.seed;
  if (!o.Kp.empty()) std::tie(opt.bounds.Kp_min, opt.bounds.Kp_max) = ParseRange("--Kp", o.Kp);
  if (!o.T.empty()) std::tie(opt.bounds.T_min, opt.bounds.T_max) = ParseRange("--T", o.T);
  if (!o.n.empty()) {
    const auto [lo, hi] = ParseRange("--n", o.n);
    if (lo != std::floor(lo) || hi != std::floor(hi))
      throw InputError("--n: bounds must be integers (got '" + o.n + "')");
    opt.bounds.n_min = static_cast<int>(lo);
    opt.bounds.n_max = static_cast<int>(hi);
  }
  if (o.min_damping) opt.bounds.min_damping = *o.min_damping;
  if (o.max_gain) opt.bounds.max_gain = *o.max_gain;
  if (o.max_Ms) opt.goals.max_Ms = *o.max_Ms;
  if (o.min_gain_margin) opt.goals.min_gain_margin_db = *o.min_gain_margin;
  if (o.min_phase_margin) opt.goals.min_phase_margin_deg = *o.min_phase_margin;
  if (o.max_noise_gain) opt.goals.max_noise_gain = *o.max_noise_gain;
  // No --sign: both conventions, and the summary says which is the model file's and which stabilises.
  if (o.sign.empty() || o.sign == "both") opt.signs = {-1, 1};
  else opt.signs = {std::stoi(o.sign)};
  if (const std::string why = opt.Validate(); !why.empty()) throw InputError("design: " + why);

  DesignResult r;
  r.command = DesignCommandLine(o, opt);
  r.model = o.model;
  r.inputs = {o.model};
  r.seed = o.seed;
  std::vector<TunedLcParameters> sets = {model.nominal};
  for (const auto& s : model.robust_sets) sets.push_back(s.parameters);
  if (!o.robust_from.empty()) {
    design::IdentifiedSets drawn = design::DrawIdentifiedSets(o.robust_from, model.nominal, o.robust_samples, o.seed);
    sets.insert(sets.end(), drawn.sets.begin(), drawn.sets.end());
    r.inputs.push_back(o.robust_from);
    r.robust_from = std::move(drawn.record);
  }
  Progress progress("design");
  r.search = design::DesignGains(sets, opt, &progress);
  const GainDesignResult& result = r.search;
  const SignDesign& best = result.by_sign[result.best];
  if (o.verify && result.feasible())
    r.verify = design::VerifyGains(model.nominal, best.gains, TunedLcSimOptions{});
  design::JudgeTunedLcDesign(model, opt, &r);
  // A failed design still writes its JSON (the best gains found and why they fail), with
  // "status": "failed" and the reason in "failure".
  WriteFileAtomically(o.json, ToJsonText(r));

  std::cout << Summary(r) << std::setprecision(6) << "design time " << result.seconds << " s; results in "
            << o.json << (r.failure.empty() ? "" : " (status failed)") << "\n";
  if (!r.failure.empty()) throw SolverError(r.failure);
}

// maglev design on a ball_levitator model: the PID gains for the smallest worst spectral
// radius of the sampled-data loop (design/ball_gain_design.h).
void RunDesignBall(const DesignCliOptions& o) {
  for (const auto& [given, name] : {std::pair{!o.T.empty(), "--T"}, {!o.n.empty(), "--n"},
                                    {o.max_gain.has_value(), "--max-gain"}, {!o.sign.empty(), "--sign"}})
    if (given) throw InputError(std::string(name) + ": a tuned_lc option; a ball_levitator design searches --Kp, --Ki, --Kd");
  CheckOutputPaths({o.model, o.robust_from}, {{"--json", o.json}});
  const BallModel model = LoadBallModel(o.model);
  design::BallDesignOptions opt;
  // The box: --Kp/--Ki/--Kd, else the model file's gain x [0.1, 10] (only the gains not given
  // need a nonzero model value).
  auto range = [&](const std::string& text, const char* option, double gain, double& lo, double& hi) {
    if (!text.empty()) {
      std::tie(lo, hi) = ParseRange(option, text);
      if (!(lo >= 0.0)) throw InputError(std::string(option) + ": need LO >= 0 (got '" + text + "')");
      return;
    }
    if (!(gain > 0.0))
      throw InputError(std::string(option) + ": the model file's gain is not > 0, so there is no default box "
                       "(its gain x [0.1, 10]); give " + option + " LO:HI");
    lo = 0.1 * gain;
    hi = 10.0 * gain;
  };
  design::BallGainBounds& b = opt.bounds;
  range(o.Kp, "--Kp", model.controller.Kp, b.Kp_min, b.Kp_max);
  range(o.Ki, "--Ki", model.controller.Ki, b.Ki_min, b.Ki_max);
  range(o.Kd, "--Kd", model.controller.Kd, b.Kd_min, b.Kd_max);
  if (!o.Tr.empty()) {
    std::tie(b.Tr_min, b.Tr_max) = ParseRange("--Tr", o.Tr);
    if (!(b.Tr_min >= 0.0)) throw InputError("--Tr: need LO >= 0 (got '" + o.Tr + "')");
  }
  if (!(b.Kp_max > 0.0)) throw InputError("--Kp: need HI > 0 (the levitator is open-loop unstable)");
  BallGoals& goals = opt.goals;
  if (o.min_damping) goals.min_damping = *o.min_damping;
  if (o.bandwidth) goals.bandwidth_fraction = *o.bandwidth;
  if (o.max_overshoot) goals.max_overshoot = *o.max_overshoot;
  if (o.max_Ms) goals.max_Ms = *o.max_Ms;
  if (o.min_gain_margin) goals.min_gain_margin_db = *o.min_gain_margin;
  if (o.min_phase_margin) goals.min_phase_margin_deg = *o.min_phase_margin;
  if (o.max_noise_gain) goals.max_noise_gain = *o.max_noise_gain;
  opt.seed = o.seed;
  if (const std::string why = opt.Validate(); !why.empty()) throw InputError("design: " + why);

  std::vector<design::BallValues> sets = {model.values};
  BallDesignResult r;
  std::vector<std::string> robust_names;
  std::vector<std::vector<double>> robust_sets;
  if (!o.robust_from.empty()) {
    const design::IdentifiedUncertainty u = design::ReadBallUncertainty(o.robust_from, model);
    for (const design::BallValues& v : design::DrawBallSets(model, u, o.robust_samples, o.seed)) {
      sets.push_back(v);
      std::vector<double> values;
      for (int slot : u.slots) values.push_back(v[static_cast<size_t>(slot)]);
      robust_sets.push_back(std::move(values));
    }
    robust_names = u.names;
  }
  Progress progress("design");
  r = design::DesignBallGains(model, sets, opt, &progress);
  if (o.verify && r.feasible) {
    r.verify = design::VerifyBallGains(model, r.gains, opt);
    if (!r.verify->passes) {
      std::string failing;
      for (const GoalCheck& g : r.verify->checks)
        if (!g.passes) failing += (failing.empty() ? "" : ", ") + g.name;
      for (const BallStepCheck& k : r.verify->steps)
        if (!k.within_limits) failing += (failing.empty() ? "" : ", ") + std::string("the drive's limits");
      if (!r.verify->measured_margins.problem.empty())
        failing += (failing.empty() ? "" : ", ") + r.verify->measured_margins.problem;
      r.failure = "the nonlinear verification misses a goal (" + failing + ")";
    }
  }
  std::ostringstream cmd;
  cmd << "maglev design --model " << o.model << " --Kp " << Exact(b.Kp_min) << ":" << Exact(b.Kp_max) << " --Ki "
      << Exact(b.Ki_min) << ":" << Exact(b.Ki_max) << " --Kd " << Exact(b.Kd_min) << ":" << Exact(b.Kd_max)
      << " --Tr " << Exact(b.Tr_min) << ":" << Exact(b.Tr_max) << " --max-overshoot " << Exact(goals.max_overshoot) << " --max-Ms " << Exact(goals.max_Ms)
      << " --min-gain-margin " << Exact(goals.min_gain_margin_db) << " --min-phase-margin "
      << Exact(goals.min_phase_margin_deg);
  if (std::isfinite(goals.max_noise_gain)) cmd << " --max-noise-gain " << Exact(goals.max_noise_gain);
  if (goals.min_damping > 0.0) cmd << " --min-damping " << Exact(goals.min_damping);
  if (std::isfinite(goals.bandwidth_fraction)) cmd << " --bandwidth " << Exact(goals.bandwidth_fraction);
  cmd << " --seed " << o.seed;
  if (o.verify) cmd << " --verify";
  if (!o.robust_from.empty()) cmd << " --robust-from " << o.robust_from << " --robust-samples " << o.robust_samples;
  cmd << " --json " << o.json;
  r.command = cmd.str();
  r.model = o.model;
  r.inputs = {o.model};
  if (!o.robust_from.empty()) r.inputs.push_back(o.robust_from);
  r.seed = o.seed;
  r.robust_from = o.robust_from;
  r.robust_names = std::move(robust_names);
  r.robust_sets = std::move(robust_sets);
  // A failed design still writes its JSON ("status": "failed", the reason in "failure").
  WriteFileAtomically(o.json, ToJsonText(r));
  std::cout << Summary(r) << "results in " << o.json << (r.failure.empty() ? "" : " (status failed)") << "\n";
  if (!r.failure.empty()) throw SolverError(r.failure);
}

void RunDesignAny(const DesignCliOptions& o) {
  if (ReadModelSystem(o.model) == "ball_levitator") return RunDesignBall(o);
  for (const auto& [given, name] : {std::pair{!o.Ki.empty(), "--Ki"}, {!o.Kd.empty(), "--Kd"}, {!o.Tr.empty(), "--Tr"},
                                    {o.bandwidth.has_value(), "--bandwidth"},
                                    {o.max_overshoot.has_value(), "--max-overshoot"}})
    if (given) throw InputError(std::string(name) + ": a ball_levitator option; a tuned_lc design searches --Kp, --T, --n");
  RunDesign(o);
}

}  // namespace

void RegisterDesign(CLI::App& app) {
  auto o = std::make_shared<DesignCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Search feedback gains. tuned_lc: (K_p, T, n) that minimise the spectral abscissa (the paper's\n"
      "criterion) for each sign convention, subject to a minimum damping and optional margin goals;\n"
      "the margins of the loop broken at the supply amplitude are reported beside it.\n"
      "ball_levitator: the digital PID's (Kp, Ki, Kd), Tf fixed, that minimise the worst spectral\n"
      "radius max|z| of the sampled-data closed loop at the experiment's r0 subject to the goals:\n"
      "step overshoot, Ms, gain and phase margins (and optionally the noise gain, a pole damping and a\n"
      "bandwidth), with no saturation of u or the amplifier in the experiment's reference steps, and the\n"
      "smallest reference prefilter Tr that meets the step goals (DIRECT-L, then Subplex; the final steps\n"
      "checked in the nonlinear loop; docs/ball_levitator_design.md)");
  cmd->add_option("--model", o->model, "model file (TOML, system = \"tuned_lc\" or \"ball_levitator\")")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--Kp", o->Kp,
                  "K_p bounds LO:HI; tuned_lc [V/A^2] (default [design] or 0:20), ball_levitator [V/m]\n"
                  "(default the model file's Kp x [0.1, 10])");
  cmd->add_option("--Ki", o->Ki, "ball_levitator: Ki bounds LO:HI [V/(m s)] (default the model file's Ki x [0.1, 10])");
  cmd->add_option("--Kd", o->Kd, "ball_levitator: Kd bounds LO:HI [V s/m] (default the model file's Kd x [0.1, 10])");
  cmd->add_option("--Tr", o->Tr,
                  "ball_levitator: reference prefilter time constant bounds LO:HI [s]; the design takes the\n"
                  "smallest that meets the step goals (default 0:0.2; 0:0 for none)");
  cmd->add_option("--T", o->T, "tuned_lc: T bounds LO:HI [s] (default 1e-4:1)");
  cmd->add_option("--n", o->n, "tuned_lc: n bounds LO:HI, integers (default 2:20)");
  cmd->add_option("--min-damping", o->min_damping,
                  "minimum damping ratio: tuned_lc of every slow pair (default the model file's [design]\n"
                  "min_damping, else 0);\n"
                  "ball_levitator of every pole with |z| >= 0.1, zeta = -Re s/|s|, s = ln z / Ts (default: none)")
      ->check(Within(0.0, 0.999));
  cmd->add_option("--bandwidth", o->bandwidth,
                  "ball_levitator: the dominant pole's |s| at most this fraction of pi/Ts (default: none)")
      ->check(PositiveUpTo(1.0));
  cmd->add_option("--max-overshoot", o->max_overshoot,
                  "ball_levitator: the gap's overshoot in each of the experiment's reference steps at most\n"
                  "this fraction of the step, in the nonlinear loop (default 0.25)")
      ->check(Within(1e-3, 10.0));
  cmd->add_option("--max-Ms", o->max_Ms,
                  "the sensitivity peak max|1/(1+L)| at most this, the loop broken at the plant input\n"
                  "(ball_levitator: the held DAC output, default 2, i.e. 6 dB; tuned_lc: the supply amplitude E,\n"
                  "default: none, reported)")
      ->check(Within(1.0001, 100.0));
  cmd->add_option("--min-gain-margin", o->min_gain_margin,
                  "gain margin [dB] at least this, both ways (the loop gain may rise and fall by it)\n"
                  "(ball_levitator default 6; tuned_lc default: none, reported)")
      ->check(Within(0.0, 60.0));
  cmd->add_option("--min-phase-margin", o->min_phase_margin,
                  "phase margin [deg] at least this (ball_levitator default 30; tuned_lc default: none, reported)")
      ->check(Within(0.0, 89.0));
  cmd->add_option("--max-noise-gain", o->max_noise_gain,
                  "peak gain from sensor noise to the drive at most this: ball_levitator |K S| from the ADC\n"
                  "reading to u [V/V], tuned_lc |E_c/H| [V/A^2] (default: none; always reported)")
      ->check(PositiveUpTo(1e12));
  cmd->add_option("--max-gain", o->max_gain, "tuned_lc: ceiling on K_p + n, the high-frequency gain [V/A^2]")
      ->check(PositiveUpTo(1e9));
  cmd->add_option("--sign", o->sign,
                  "tuned_lc: sign convention E = E_e + sign E_c: -1, 1 or both (default both: the summary says\n"
                  "which is the model file's and which stabilises)")
      ->check(CLI::IsMember({"-1", "1", "both"}));
  cmd->add_option("--seed", o->seed, "seed of the search and of the --robust-from draws (reproducible)");
  cmd->add_flag("--verify", o->verify,
                "run the nonlinear simulation with the designed gains (ball_levitator: every reference step of\n"
                "the experiment, overshoot, settling, u range, the measured decay beside the dominant |z|, and\n"
                "the loop's frequency response measured with small sinusoids; pass only when every goal holds)");
  cmd->add_option("--robust-from", o->robust_from,
                  "results JSON of maglev identify on this model: also be robust against\n"
                  "--robust-samples seeded draws from its fitted uncertainty (the model must hold\n"
                  "the fitted values: maglev identify --out-model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--robust-samples", o->robust_samples, "parameter sets drawn for --robust-from")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--json", o->json, "output JSON file (written atomically)")->required();
  cmd->callback([o] { RunDesignAny(*o); });
}

}  // namespace maglev::cli
