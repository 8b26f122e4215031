#include "identify/profile_likelihood.h"

#include <Eigen/Cholesky>
#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "common/errors.h"
#include "common/join.h"
#include "common/progress.h"
#include "identify/solver_options.h"

namespace maglev::identify {
namespace {

std::string Number(double x, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << x;
  return os.str();
}

// One point of a profile: θ_j, Δ = 2 (cost − cost(θ̂)), the whole θ it was solved to, and the
// path's tangent dθ/dθ_j there (empty if unknown).
struct Point {
  double theta_j = 0.0, delta = 0.0;
  std::vector<double> theta, tangent;
  double root() const { return std::sqrt(std::max(delta, 0.0)); }  // √Δ: linear in θ_j near θ̂
};

// One side (direction ±1) of parameter j's profile.
struct SideRun {
  std::vector<Point> points;  // from the optimum outwards, the optimum excluded
  ProfileSide side;
  int solves = 0, resolved = 0;
  std::optional<Point> lowest;  // the point of least Δ if below −jump_tolerance
};

class SideTracer {
 public:
  SideTracer(const ProblemBuilder& build, const ProfileStart& start, size_t j, int direction,
             const ProfileOptions& options, const LeastSquaresOptions& solver)
      : start_(start), boxes_(*start.boxes), j_(j), direction_(direction), options_(options),
        start_point_{start.theta[j], 0.0, start.theta, {}}, theta_(start.theta) {
    problem_ = build(theta_.data());
    if (theta_.size() > 1)
      problem_->SetManifold(theta_.data(), new ceres::SubsetManifold(static_cast<int>(theta_.size()),
                                                                     {static_cast<int>(j)}));
    so_ = DenseLevenbergMarquardt(solver.max_iterations, solver.function_tolerance, solver.parameter_tolerance,
                                  solver.gradient_tolerance, 1, solver.line_search);
    start_point_.tangent = PathTangent();
  }

  SideRun Run() {
    SideRun run;
    const FitBox& box = boxes_[j_];
    const FitParameter& fp = start_.report->parameters[j_];
    const double bound = box.ToTheta(direction_ > 0 ? box.upper : box.lower);
    const std::string bound_name = direction_ > 0 ? "upper" : "lower";
    const double target = std::sqrt(start_.threshold) / options_.points;  // growth of √Δ per step
    // The first step: σ̂_θ × target reaches √Δ ≈ target on a quadratic profile.
    double h = 0.0;
    if (fp.std_error && *fp.std_error > 0.0 && std::isfinite(*fp.std_error))
      h = *fp.std_error / ParameterScale(box.coordinate, fp.value) * target;
    if (!(h > 0.0))
      h = box.coordinate == FitCoordinate::kLog ? 0.05 : (box.ToTheta(box.upper) - box.ToTheta(box.lower)) / 100.0;
    h = std::min(h, (box.ToTheta(box.upper) - box.ToTheta(box.lower)) / 4.0);
    const double min_step = h / 1024.0;
    Point previous = start_point_;
    ProfileSide& side = run.side;
    side.termination = "step_limit";
    side.message = "the step limit (" + std::to_string(options_.max_steps) + " points) was reached below the threshold";
    if (fp.at_bound == bound_name || direction_ * (bound - previous.theta_j) <= 1e-12 * std::max(1.0, std::fabs(bound))) {
      side.termination = "optimum_on_bound";
      side.message = "the optimum lies on the " + bound_name + " bound";
      return run;
    }
    int steps = 0;
    while (steps < options_.max_steps) {
      const double room = direction_ * (bound - previous.theta_j);
      if (room <= 1e-12 * std::max(1.0, std::fabs(bound))) {
        side.termination = "bound";
        side.message = "the profile stays below the threshold up to the " + bound_name + " bound";
        break;
      }
      const bool to_bound = h >= room;
      const double step = to_bound ? room : h;
      Point next;
      std::string why;
      const double theta_j = to_bound ? bound : previous.theta_j + direction_ * step;
      if (!Solve(theta_j, Predict(run, previous, theta_j), &next, &why, &run)) {
        h = step / 2.0;
        if (h < min_step) {
          side.termination = "solver_failure";
          side.message = "the re-optimisation failed at " + fp.name + " = " +
                         Number(box.FromTheta(previous.theta_j + direction_ * step), 6) + " even with the smallest step (" +
                         why + ")";
          break;
        }
        continue;
      }
      const double rise = next.root() - previous.root();
      if (rise > 2.0 * target && step > 4.0 * min_step) {
        h = step / 2.0;  // too coarse a step: the profile would be drawn with a kink
        continue;
      }
      if (next.delta < previous.delta - options_.jump_tolerance) ResolveBackwards(next, &run);
      if (next.delta < -options_.jump_tolerance && (!run.lowest || next.delta < run.lowest->delta)) run.lowest = next;
      run.points.push_back(next);
      ++steps;
      side.max_delta = std::max(side.max_delta, next.delta);
      const double growth = rise > 1e-12 ? target / rise : options_.max_growth;
      h = step * std::clamp(growth, 0.5, options_.max_growth);
      if (next.delta >= start_.threshold) {
        // Linear in √Δ between the last two points: exact for a quadratic profile.
        const Point& a = run.points.size() > 1 ? run.points[run.points.size() - 2] : previous;
        const double ra = std::min(a.root(), std::sqrt(start_.threshold));
        const double rb = next.root();
        const double at = rb > ra ? a.theta_j + (std::sqrt(start_.threshold) - ra) * (next.theta_j - a.theta_j) / (rb - ra)
                                  : next.theta_j;
        side.end = box.FromTheta(at);
        side.termination = "threshold";
        side.message = "crossed the threshold";
        break;
      }
      previous = next;
    }
    return run;
  }

 private:
  // θ_j = theta_j with the other parameters re-optimised from `from`. False (with *why) if the
  // solver did not converge.
  bool Solve(double theta_j, const std::vector<double>& from, Point* out, std::string* why, SideRun* run) {
    std::copy(from.begin(), from.end(), theta_.begin());
    theta_[j_] = theta_j;
    double cost = 0.0;
    ++run->solves;
    if (theta_.size() == 1) {
      if (!problem_->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr)) {
        *why = "the model cannot be simulated there";
        return false;
      }
    } else {
      ceres::Solver::Summary summary;
      ceres::Solve(so_, problem_.get(), &summary);
      if (summary.termination_type != ceres::CONVERGENCE) {
        *why = summary.message;
        return false;
      }
      cost = summary.final_cost;
    }
    *out = {theta_j, 2.0 * (cost - start_.cost), theta_, PathTangent()};
    return true;
  }

  // The profile path's tangent dθ/dθ_j at the point the problem was last solved to (theta_):
  // there the others are optimal, ∇_o cost = 0, so dθ_o/dθ_j = −H_oo⁻¹ H_oj with Gauss–Newton's
  // H = JᵀJ (the covariance's). J comes from the cost functions, which hold it for that point
  // (TraceCost's cache: no integration). Empty if a block is not one dense cost of θ, J cannot
  // be evaluated, or H_oo is not safely positive definite (a non-identifiable direction).
  std::vector<double> PathTangent() const {
    const int P = static_cast<int>(theta_.size()), j = static_cast<int>(j_);
    if (P < 2) return {};
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(P, P);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const bool ok = VisitResidualBlocks(*problem_, theta_.data(), P, true,
                                        [&](size_t, const std::vector<double>& r, const double* jacobian) {
                                          const Eigen::Map<const RowMajor> J(jacobian, static_cast<Eigen::Index>(r.size()), P);
                                          H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
                                        });
    if (!ok) return {};
    H = H.selfadjointView<Eigen::Lower>();
    std::vector<int> others;
    for (int i = 0; i < P; ++i)
      if (i != j) others.push_back(i);
    Eigen::MatrixXd Hoo(P - 1, P - 1);
    Eigen::VectorXd Hoj(P - 1);
    for (int a = 0; a < P - 1; ++a) {
      Hoj[a] = H(others[a], j);
      for (int c = 0; c < P - 1; ++c) Hoo(a, c) = H(others[a], others[c]);
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Hoo);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(ldlt.rcond() > 1e-12)) return {};
    const Eigen::VectorXd t = ldlt.solve(-Hoj);
    std::vector<double> tangent(theta_.size(), 0.0);
    tangent[j_] = 1.0;
    for (int a = 0; a < P - 1; ++a) tangent[static_cast<size_t>(others[a])] = t[a];
    if (!std::all_of(tangent.begin(), tangent.end(), [](double x) { return std::isfinite(x); })) return {};
    return tangent;
  }

  // The start of the other parameters at θ_j, clamped into the box: from the previous point
  // along its tangent, bent to pass through the point before it (order 2, s = θ_j − θ_j,prev):
  //   θ(s) = θ_prev + s t_prev + c s²,  c = (θ_before − θ_prev − s_b t_prev) / s_b²;
  // without a tangent, the secant through the point before it (order 1).
  std::vector<double> Predict(const SideRun& run, const Point& previous, double theta_j) const {
    std::vector<double> from = previous.theta;
    const Point* before = run.points.size() > 1 ? &run.points[run.points.size() - 2]
                                                : run.points.size() == 1 ? &start_point_ : nullptr;
    if (before != nullptr && before->theta_j == previous.theta_j) before = nullptr;
    const bool tangent = !previous.tangent.empty();
    if (!tangent && before == nullptr) return from;
    const double s = theta_j - previous.theta_j;
    const double s_b = before ? before->theta_j - previous.theta_j : 0.0;
    for (size_t i = 0; i < from.size(); ++i) {
      if (i == j_) continue;
      double x = previous.theta[i];
      if (tangent) {
        x += s * previous.tangent[i];
        if (before) x += (before->theta[i] - previous.theta[i] - s_b * previous.tangent[i]) / (s_b * s_b) * s * s;
      } else {
        x += s / -s_b * (previous.theta[i] - before->theta[i]);
      }
      const FitBox& b = boxes_[i];
      from[i] = std::clamp(x, b.ToTheta(b.lower), b.ToTheta(b.upper));
    }
    return from;
  }

  // The profile dropped at `next`: the points before it may sit in a worse local solution of
  // the other parameters. Solves them again, outwards-in, from their outer neighbour while
  // that lowers them.
  void ResolveBackwards(const Point& next, SideRun* run) {
    const Point* outer = &next;
    for (size_t k = run->points.size(); k-- > 0;) {
      Point again;
      std::string why;
      if (!Solve(run->points[k].theta_j, outer->theta, &again, &why, run)) break;
      if (!(again.delta < run->points[k].delta - 0.1 * options_.jump_tolerance)) break;
      run->points[k] = again;
      ++run->resolved;
      outer = &run->points[k];
    }
  }

  const ProfileStart& start_;
  const std::vector<FitBox>& boxes_;
  size_t j_;
  int direction_;
  const ProfileOptions& options_;
  Point start_point_;          // the optimum, the first point of every side
  std::vector<double> theta_;  // the problem's parameter block
  std::unique_ptr<ceres::Problem> problem_;
  ceres::Solver::Options so_;
};

std::string Verdict(const ProfileSide& lower, const ProfileSide& upper) {
  auto any = [&](const char* t) { return lower.termination == t || upper.termination == t; };
  if (any("solver_failure")) return "incomplete";
  if (any("bound") || any("step_limit")) return "practically_non_identifiable";
  if (any("optimum_on_bound")) return "one_sided";
  return "identifiable";
}

}  // namespace

std::string ProfileOptions::Validate() const {
  if (!(level > 0.0 && level < 1.0)) return "profile level must be in (0, 1)";
  if (points < 1) return "profile points must be >= 1";
  if (max_steps < 1) return "profile step limit must be >= 1";
  if (!(max_growth > 1.0)) return "profile step growth must be > 1";
  if (!(jump_tolerance > 0.0)) return "profile jump tolerance must be > 0";
  return "";
}

std::vector<size_t> ResolveProfiled(const ProfileOptions& options, const std::vector<std::string>& free_names,
                                    const std::vector<std::string>& fixed_names) {
  if (const std::string why = options.Validate(); !why.empty()) throw InputError("--profile: " + why);
  std::vector<size_t> out;
  if (!options.parameters) return out;
  std::set<std::string> seen;
  for (const std::string& name : *options.parameters) {
    if (!seen.insert(name).second) throw InputError("--profile: '" + name + "' is given twice");
    const auto it = std::find(free_names.begin(), free_names.end(), name);
    if (it != free_names.end()) {
      out.push_back(static_cast<size_t>(it - free_names.begin()));
      continue;
    }
    if (std::find(fixed_names.begin(), fixed_names.end(), name) != fixed_names.end())
      throw InputError("--profile: '" + name + "' is fixed (not in --free), so it has no profile; free: " +
                       Join(free_names) + " (or all)");
    throw InputError("--profile: unknown parameter '" + name + "'; free: " + Join(free_names) + " (or all)");
  }
  if (out.empty()) throw InputError("--profile: the list is empty; name free parameters (" + Join(free_names) + ") or all");
  return out;
}

double ProfileThreshold(double level, bool sigma_estimated, double cost, size_t residuals, size_t free,
                        std::string* rule) {
  if (!sigma_estimated || residuals <= free) {
    *rule = "chi2(1)";
    return boost::math::quantile(boost::math::chi_squared(1.0), level);
  }
  const auto dof = static_cast<double>(residuals - free);
  *rule = "s2 F(1, N-P)";
  return 2.0 * cost / dof * boost::math::quantile(boost::math::fisher_f(1.0, dof), level);
}

LikelihoodProfiles ProfileLikelihoods(const ProblemBuilder& build, const ProfileStart& start,
                                      const std::vector<size_t>& which, const ProfileOptions& options,
                                      const LeastSquaresOptions& solver, int threads,
                                      std::vector<IdentifiabilityWarning>* warnings,
                                      std::vector<std::string>* notes, Progress* progress) {
  const auto t_begin = std::chrono::steady_clock::now();
  LikelihoodProfiles out;
  out.level = options.level;
  out.threshold = start.threshold;
  out.rule = start.rule;
  const size_t tasks = 2 * which.size();
  std::vector<SideRun> runs(tasks);
  std::atomic<size_t> next{0};
  std::mutex mutex;
  size_t done = 0;
  std::vector<std::string> errors(tasks);
  auto work = [&] {
    for (size_t t = next++; t < tasks; t = next++) {
      try {
        SideTracer tracer(build, start, which[t / 2], t % 2 == 0 ? -1 : 1, options, solver);
        runs[t] = tracer.Run();
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      try {  // an interrupt (Progress::SetInterruptCheck) must not escape a worker thread
        if (progress)
          progress->Update(static_cast<double>(done) / static_cast<double>(tasks),
                           "profiles: " + std::to_string(done) + "/" + std::to_string(tasks) + " sides done");
      } catch (const Interrupted& e) {
        errors[t] = e.what();
        next = tasks;  // no further sides are started
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < std::min<int>(threads, static_cast<int>(tasks)); ++w) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  if (progress) progress->Finish();
  for (size_t t = 0; t < tasks; ++t)
    if (!errors[t].empty()) throw SolverError("profile of " + start.report->parameters[which[t / 2]].name + ": " + errors[t]);

  const double z = boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * options.level);
  std::vector<std::string> flat_names, flat_messages, better_names, better_messages;
  for (size_t k = 0; k < which.size(); ++k) {
    const size_t j = which[k];
    const FitBox& box = (*start.boxes)[j];
    const FitParameter& fp = start.report->parameters[j];
    SideRun& lower = runs[2 * k];
    SideRun& upper = runs[2 * k + 1];
    ParameterProfile p;
    p.name = fp.name;
    p.unit = fp.unit;
    p.log_coordinate = box.coordinate == FitCoordinate::kLog;
    p.value = fp.value;
    p.std_error = fp.std_error;
    if (fp.std_error && std::isfinite(*fp.std_error)) {
      const double s_theta = *fp.std_error / ParameterScale(box.coordinate, fp.value);
      p.gaussian_lower = box.FromTheta(start.theta[j] - z * s_theta);
      p.gaussian_upper = box.FromTheta(start.theta[j] + z * s_theta);
    }
    for (auto it = lower.points.rbegin(); it != lower.points.rend(); ++it)
      p.points.push_back({box.FromTheta(it->theta_j), it->delta});
    p.points.push_back({fp.value, 0.0});
    for (const Point& q : upper.points) p.points.push_back({box.FromTheta(q.theta_j), q.delta});
    p.lower = lower.side;
    p.upper = upper.side;
    p.verdict = Verdict(p.lower, p.upper);
    p.solves = lower.solves + upper.solves;
    p.resolved = lower.resolved + upper.resolved;
    if (p.verdict == "practically_non_identifiable") {
      std::vector<std::string> open;
      for (const ProfileSide* s : {&p.lower, &p.upper})
        if (s->termination == "bound" || s->termination == "step_limit")
          open.push_back((s == &p.lower ? "below (" : "above (") + s->message + ", max Δ(2 cost) " +
                         Number(s->max_delta, 3) + ")");
      flat_names.push_back(p.name);
      std::string sides;
      for (const std::string& o : open) sides += (sides.empty() ? "" : " and ") + o;
      flat_messages.push_back(p.name + " " + sides);
    }
    for (SideRun* s : {&lower, &upper}) {
      if (!s->lowest) continue;
      std::ostringstream os;
      os.precision(6);
      os << "the profile of " << fp.name << " at " << fp.name << " = " << box.FromTheta(s->lowest->theta_j) << " "
         << fp.unit << " lies " << Number(-s->lowest->delta, 3) << " below the optimum in 2 cost, with";
      for (size_t i = 0; i < s->lowest->theta.size(); ++i)
        os << (i ? ", " : " ") << start.report->parameters[i].name << " = " << (*start.boxes)[i].FromTheta(s->lowest->theta[i]);
      better_names.push_back(fp.name);
      better_messages.push_back(os.str());
    }
    if (p.resolved > 0)
      notes->push_back("profile of " + p.name + ": " + std::to_string(p.resolved) +
                       " point(s) solved again after the profile jumped down");
    out.parameters.push_back(std::move(p));
  }
  if (!flat_names.empty()) {
    std::string msg;
    for (const std::string& m : flat_messages) msg += (msg.empty() ? "" : "; ") + m;
    warnings->push_back(
        {"practically_non_identifiable", flat_names,
         "the profile likelihood stays below the " + Number(100.0 * options.level, 3) + " % threshold Δ(2 cost) = " +
             Number(start.threshold, 4) + " on a side: " + msg +
             "; the data do not bound the parameter there (its likelihood-ratio interval is open on that side)",
         "measure what constrains it (see the other identifiability warnings), or fix it at an independently "
         "measured value"});
  }
  if (!better_names.empty()) {
    std::string msg;
    for (const std::string& m : better_messages) msg += (msg.empty() ? "" : "; ") + m;
    warnings->push_back({"profile_better_optimum", better_names,
                         "a profile found a lower cost than the fit: " + msg +
                             "; the fit stopped in a local minimum, and the profiles are relative to it",
                         "start the fit from those values (or run more --starts) and profile again"});
  }
  if (solver.loss != "none")
    notes->push_back("the profiles are of the " + solver.loss +
                     " robust cost; their threshold assumes Gaussian noise, so the intervals are approximate");
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return out;
}

}  // namespace maglev::identify
