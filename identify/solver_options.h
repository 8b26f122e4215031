// The Ceres solver settings every maglev fit uses: Levenberg–Marquardt with a dense QR
// linear solver (the problems have at most a dozen parameters), silent, stopping on the
// caller's iteration limit and tolerances. `line_search`: Ceres' projected line search along
// each step of a bounded problem (its Armijo search interpolates cubically, so it evaluates
// the Jacobian at every trial point; see LeastSquaresOptions::line_search).
#pragma once

#include <ceres/solver.h>

namespace maglev::identify {

inline ceres::Solver::Options DenseLevenbergMarquardt(int max_iterations, double function_tolerance,
                                                      double parameter_tolerance,
                                                      double gradient_tolerance, int threads = 1,
                                                      bool line_search = true) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.parameter_tolerance = parameter_tolerance;
  so.gradient_tolerance = gradient_tolerance;
  so.num_threads = threads;
  so.logging_type = ceres::SILENT;
  if (!line_search) so.max_num_line_search_step_size_iterations = 0;
  return so;
}

}  // namespace maglev::identify
