#include "identify/trace_least_squares.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <iomanip>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "common/errors.h"
#include "common/progress.h"
#include "results/fit_report.h"
#include "identify/solver_options.h"

namespace maglev::identify {
namespace {

std::string TerminationName(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE: return "CONVERGENCE";
    case ceres::NO_CONVERGENCE: return "NO_CONVERGENCE";
    case ceres::USER_SUCCESS: return "USER_SUCCESS";
    case ceres::USER_FAILURE: return "USER_FAILURE";
    case ceres::FAILURE: break;
  }
  return "FAILURE";
}

// Reports each Levenberg–Marquardt iteration of one start to `on_iteration`.
class IterationReporter final : public ceres::IterationCallback {
 public:
  explicit IterationReporter(std::function<void(int iteration, double cost)> on_iteration)
      : on_iteration_(std::move(on_iteration)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    on_iteration_(s.iteration, s.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::function<void(int, double)> on_iteration_;
};

struct StartRun {
  StartOutcome outcome;
  std::vector<double> theta;
  std::unique_ptr<ceres::Problem> problem;
};

// `built`, if given, is the problem already built over theta_start's buffer (moving the vector
// keeps that buffer); else the problem is built here.
StartRun RunStart(const ProblemBuilder& build, const std::vector<FitBox>& boxes,
                  std::vector<double> theta_start,
                  std::unique_ptr<ceres::Problem> built, const LeastSquaresOptions& o,
                  int ceres_threads, const std::function<void(int, double)>& on_iteration) {
  StartRun run;
  run.theta = std::move(theta_start);
  StartOutcome& out = run.outcome;
  for (size_t j = 0; j < boxes.size(); ++j) out.start.push_back(boxes[j].FromTheta(run.theta[j]));
  run.problem = built ? std::move(built) : build(run.theta.data());
  ceres::Solver::Options so =
      DenseLevenbergMarquardt(o.max_iterations, o.function_tolerance, o.parameter_tolerance,
                              o.gradient_tolerance, ceres_threads, o.line_search);
  IterationReporter reporter(on_iteration);
  so.callbacks.push_back(&reporter);
  ceres::Solver::Summary summary;
  ceres::Solve(so, run.problem.get(), &summary);
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.termination = TerminationName(summary.termination_type);
  out.message = summary.message;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  for (size_t j = 0; j < boxes.size(); ++j) out.final.push_back(boxes[j].FromTheta(run.theta[j]));
  return run;
}

}  // namespace

std::string LeastSquaresOptions::Validate() const {
  if (loss != "none" && loss != "huber" && loss != "cauchy")
    return "loss must be none, huber or cauchy";
  if (!(loss_scale > 0.0)) return "loss scale must be > 0";
  if (starts < 1) return "starts must be >= 1";
  if (threads < 1) return "threads must be >= 1";
  if (!(start_spread >= 0.0)) return "start spread must be >= 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(function_tolerance > 0.0) || !(parameter_tolerance > 0.0) || !(gradient_tolerance > 0.0))
    return "tolerances must be > 0";
  return "";
}

RobustResidual::RobustResidual(const std::string& loss, double scale) {
  if (loss == "huber") loss_ = std::make_unique<ceres::HuberLoss>(scale);
  else if (loss == "cauchy") loss_ = std::make_unique<ceres::CauchyLoss>(scale);
}

RobustResidual::~RobustResidual() = default;

double RobustResidual::Apply(double r, double* slope) const {
  if (!loss_) {
    *slope = 1.0;
    return r;
  }
  double rho[3];
  loss_->Evaluate(r * r, rho);
  const double root = std::sqrt(std::max(rho[0], 0.0));
  *slope = root > 0.0 ? rho[1] * std::fabs(r) / root : std::sqrt(rho[1]);
  return r >= 0.0 ? root : -root;
}

MultiStartResult::MultiStartResult() = default;
MultiStartResult::MultiStartResult(MultiStartResult&&) noexcept = default;
MultiStartResult& MultiStartResult::operator=(MultiStartResult&&) noexcept = default;
MultiStartResult::~MultiStartResult() = default;

MultiStartResult SolveFromStarts(const ProblemBuilder& build, const std::vector<FitBox>& boxes,
                                 const LeastSquaresOptions& options, int threads_per_start,
                                 const std::string& start_failure, FitReport* report,
                                 Progress* progress) {
  std::vector<std::vector<double>> starts(static_cast<size_t>(options.starts));
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, options.start_spread);
  for (size_t s = 0; s < starts.size(); ++s) {
    for (const FitBox& box : boxes) {
      double theta = box.ToTheta(box.start);
      const double unit = box.coordinate == FitCoordinate::kLog
                              ? 1.0
                              : std::max(std::fabs(box.start), (box.upper - box.lower) / 100.0);
      if (s > 0) theta += unit * normal(rng);
      starts[s].push_back(std::clamp(theta, box.ToTheta(box.lower), box.ToTheta(box.upper)));
    }
  }
  // The model must run at the model file's values; a failure there is the user's to fix. Start 0
  // then solves this same problem, whose cost functions cache the evaluation.
  std::unique_ptr<ceres::Problem> probe = build(starts[0].data());
  double start_cost = 0.0;
  if (!probe->Evaluate(ceres::Problem::EvaluateOptions(), &start_cost, nullptr, nullptr, nullptr))
    throw SolverError(start_failure);

  MultiStartResult result;
  result.starts.resize(starts.size());
  std::vector<StartRun> runs(starts.size());
  // When a start can keep every thread busy by itself (threads_per_start = the threads; its
  // traces in parallel), the starts run one after another: a running start holds Ceres'
  // Jacobian, its QR copy and the cost functions' cached Jacobian, ~3 N·P doubles, so starts
  // side by side would multiply the peak memory by the threads. Else `threads` starts at once,
  // one thread each.
  const bool one_by_one = options.starts == 1 || threads_per_start >= options.threads;
  const int workers = one_by_one ? 1 : std::min(options.threads, options.starts);
  const int ceres_threads = one_by_one ? threads_per_start : 1;
  std::atomic<size_t> next{0};
  std::mutex mutex;  // guards the error messages and the progress line
  size_t done = 0;
  auto show = [&](size_t start, int iteration, double cost) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(mutex);
    std::ostringstream os;
    os.precision(6);
    os << done << "/" << starts.size() << " starts done; start " << start << " iteration "
       << iteration << ", cost " << cost;
    // One start: the iterations used of the limit; several: the starts done.
    const double fraction = starts.size() == 1
                                ? static_cast<double>(iteration) / options.max_iterations
                                : static_cast<double>(done) / static_cast<double>(starts.size());
    progress->Update(fraction, os.str());
  };
  // With several starts no start keeps its problem (whose cost functions cache a residual
  // vector and a Jacobian of every trace, ~N·P doubles): the best one's is built again over
  // its θ at the end, so the memory is that of the running start alone.
  const bool keep_problems = starts.size() == 1;
  auto work = [&] {
    for (size_t s = next++; s < starts.size(); s = next++) {
      try {
        StartRun run = RunStart(build, boxes, std::move(starts[s]), s == 0 ? std::move(probe) : nullptr,
                                options, ceres_threads,
                                [&, s](int iteration, double cost) { show(s, iteration, cost); });
        if (keep_problems) runs[s].problem = std::move(run.problem);
        std::lock_guard<std::mutex> lock(mutex);  // (run's problem, if not kept, is freed after it)
        result.starts[s] = run.outcome;
        runs[s].outcome = run.outcome;
        runs[s].theta = std::move(run.theta);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        result.starts[s].message = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  if (progress) progress->Finish();

  size_t best = starts.size();
  for (size_t s = 0; s < starts.size(); ++s)
    if (result.starts[s].converged &&
        (best == starts.size() || result.starts[s].final_cost < result.starts[best].final_cost))
      best = s;
  std::ostringstream all;
  for (size_t s = 0; s < starts.size(); ++s) {
    const StartOutcome& o = result.starts[s];
    all << "start " << s << ": " << o.termination << " after " << o.iterations
        << " iterations, cost " << o.initial_cost << " -> " << o.final_cost << " (" << o.message
        << ")\n";
  }
  if (best == starts.size())
    throw SolverError("the identification did not converge from any start:\n" + all.str());
  const StartOutcome& won = result.starts[best];
  for (size_t s = 0; s < starts.size(); ++s) {
    if (s != best && !result.starts[s].converged && result.starts[s].final_cost < won.final_cost)
      report->notes.push_back("start " + std::to_string(s) +
                              " did not converge but reached a lower cost; raise --max-iterations");
  }
  report->converged = true;
  report->termination = won.termination;
  report->message = won.message;
  report->iterations = won.iterations;
  report->initial_cost = result.starts[0].initial_cost;
  report->final_cost = won.final_cost;
  if (starts.size() > 1)
    report->notes.push_back("multi-start (seed " + std::to_string(options.seed) + "), best start " +
                            std::to_string(best) + ":\n" + all.str());
  result.best = best;
  result.theta = std::move(runs[best].theta);
  result.problem = keep_problems ? std::move(runs[best].problem) : build(result.theta.data());
  return result;
}

void WarnOnDisagreeingStarts(size_t best, FitReport* report) {
  const std::vector<StartOutcome>& starts = report->starts;
  if (starts.size() < 2 || best >= starts.size()) return;
  const StartOutcome& won = starts[best];
  std::ostringstream minima, flat;
  std::vector<std::string> minima_names, flat_names;
  for (size_t s = 0; s < starts.size(); ++s) {
    const StartOutcome& o = starts[s];
    if (s == best || !o.converged || o.final.size() != won.final.size()) continue;
    double worst = 0.0;
    size_t at = 0;
    for (size_t j = 0; j < won.final.size() && j < report->parameters.size(); ++j) {
      const std::optional<double>& se = report->parameters[j].std_error;
      if (!se || !(*se > 0.0)) continue;
      const double d = std::fabs(o.final[j] - won.final[j]) / *se;
      if (d > worst) {
        worst = d;
        at = j;
      }
    }
    if (!(worst > 2.0)) continue;
    const double dcost = o.final_cost - won.final_cost;
    std::ostringstream& os = dcost > 1.0 ? minima : flat;
    std::vector<std::string>& names = dcost > 1.0 ? minima_names : flat_names;
    os.precision(4);
    os << (os.tellp() > 0 ? "; " : "") << "start " << s << " ended at cost " << o.final_cost << " (best "
       << won.final_cost << ") with " << report->parameters[at].name << " = " << o.final[at] << ", "
       << std::setprecision(2) << worst << " standard errors from the best";
    if (std::find(names.begin(), names.end(), report->parameters[at].name) == names.end())
      names.push_back(report->parameters[at].name);
  }
  if (!minima_names.empty())
    report->identifiability.push_back(
        {"local_minima", minima_names,
         "the cost has several minima: " + minima.str() + "; the best start is reported",
         "run more --starts (or start from values nearer the optimum) to make sure that no lower "
         "minimum exists"});
  if (!flat_names.empty())
    report->identifiability.push_back(
        {"starts_disagree", flat_names,
         "starts reach the same cost far apart: " + flat.str() +
             "; the likelihood is flat there, and the standard errors understate the uncertainty",
         "measure what fixes the flat direction (see the identifiability warnings), or fix one "
         "of the parameters at an independently measured value"});
}

bool VisitResidualBlocks(const ceres::Problem& problem, const double* theta, int P, bool with_jacobian,
                         const BlockVisitor& visit) {
  std::vector<ceres::ResidualBlockId> blocks;
  problem.GetResidualBlocks(&blocks);
  std::vector<double> residuals, jacobian;
  const double* parameters[] = {theta};
  for (size_t b = 0; b < blocks.size(); ++b) {
    const ceres::CostFunction* f = problem.GetCostFunctionForResidualBlock(blocks[b]);
    if (problem.GetLossFunctionForResidualBlock(blocks[b]) != nullptr || f->parameter_block_sizes().size() != 1 ||
        f->parameter_block_sizes()[0] != P)
      return false;
    residuals.resize(static_cast<size_t>(f->num_residuals()));
    jacobian.resize(with_jacobian ? residuals.size() * static_cast<size_t>(P) : 0);
    double* jacobians[] = {jacobian.data()};
    if (!f->Evaluate(parameters, residuals.data(), with_jacobian ? jacobians : nullptr)) return false;
    visit(b, residuals, with_jacobian ? jacobian.data() : nullptr);
  }
  return true;
}

}  // namespace maglev::identify
