// DOP853: the explicit Runge–Kutta method of order 8 of Dormand & Prince with the blended
// 5th/3rd-order error estimate and the 7th-order continuous extension of Hairer, Nørsett &
// Wanner, Solving Ordinary Differential Equations I (2nd ed., §II.5 and §II.6, and their dop853
// code). For non-stiff problems: no Jacobian, no linear algebra, 12 right-hand sides per step
// (+3 in a step whose dense output is used). Events are located on the dense output.
//
// Choices that are not fixed by the method follow SciPy's `solve_ivp(method="DOP853")`, so that
// a step-by-step comparison is possible (tests/ring/dop853_test.cc):
//   error norm    HNW's blend |h| ‖e5‖² / √(n (‖e5‖² + 0.01 ‖e3‖²)), scaled by
//                 atol_i + rtol max(|y_i|, |y_new_i|) (identical in HNW and SciPy);
//   controller    h_new = h · clamp(0.9 err^(−1/8), 0.2, 10), no increase right after a
//                 rejection (SciPy; HNW's dop853 clamps to [1/3, 6] and adds Lund stabilisation);
//   first step    SciPy's select_initial_step (HNW §II.4 with RMS norms), again at every Reset.
// The interface mirrors OdeIntegrator so that one caller can drive either.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "sim/ode_integrator.h"

namespace maglev {

class Dop853Integrator {
 public:
  // Writes num_states + num_carried + num_quadratures derivatives at (t, y): first the
  // error-controlled states, then the carried components, then the quadratures q' = h(t, x).
  // Reads only y[0, num_states + num_carried): the quadrature entries of y are not formed at
  // inner stages. Must not throw.
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;

  struct Problem {
    size_t num_states = 0;       // error-controlled states x
    // Components integrated at every stage like the states but outside the error norm and the
    // step-size control: forward sensitivities S = ∂x/∂θ, which then are the exact derivative
    // of the discrete solution for the steps the states alone choose (the stages of an explicit
    // Runge–Kutta step are differentiable; the step sizes are held). Passed with the states
    // (x and x0 hold num_states + num_carried values).
    size_t num_carried = 0;
    size_t num_quadratures = 0;  // integrated by the same stages, outside the error norm
    Rhs rhs;
    size_t num_roots = 0;
    OdeIntegrator::Roots roots;        // g_k(t, x); optional
    std::vector<int> root_directions;  // +1 rising only, -1 falling only, 0 both; may be empty
  };

  // Uses options.rtol, atol, max_steps_between_outputs, max_step and initial_step (method is
  // CVODES' and ignored). Steps never pass `stop_time` (SciPy's t_bound). Throws InputError
  // for unusable options.
  Dop853Integrator(Problem problem, const OdeOptions& options, double stop_time = INFINITY);
  ~Dop853Integrator();
  Dop853Integrator(const Dop853Integrator&) = delete;
  Dop853Integrator& operator=(const Dop853Integrator&) = delete;

  // (Re)starts at (t0, x0) with quadratures q0 (zeros if null); selects a new first step.
  // x0 (and x below) hold the states followed by the carried components.
  void Reset(double t0, const double* x0, const double* q0 = nullptr);

  // Integrates towards `tout` (<= stop_time). Returns true if `tout` was reached, false if an
  // event fired first: its time is located on the dense output to kRootTolerance, reported
  // on the side where g has crossed, and `fired` holds ±1 for each event found there (0 else).
  // On return `t`, `x` (and `q`) hold the solution at the time reached; without a Reset the
  // next call continues in the same step. Throws SolverError when the step size underflows,
  // or after max_steps_between_outputs steps, with the time reached.
  bool AdvanceTo(double tout, double* t, double* x, double* q = nullptr,
                 std::vector<int>* fired = nullptr);

  // The quadratures at the time AdvanceTo last reached (the Reset time before it): for a
  // caller that passes no q to AdvanceTo, as the quadratures' interpolation costs as much as
  // the states' (bit for bit the values AdvanceTo would have written).
  void Quadratures(double* q);

  OdeStatistics Statistics() const;  // steps = accepted steps, error-test failures = rejected

  // Accepted step end points since the last Reset (for comparison with other codes); off
  // unless enabled before Reset.
  void RecordSteps(bool on);
  const std::vector<double>& StepTimes() const;

  static constexpr double kRootTolerance = 1e-12;  // s, width of the final root bracket

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev
