// One RAII boundary around SUNDIALS CVODES: every return flag is checked here and turned into
// a maglev::SolverError naming the SUNDIALS function, the flag and the time reached.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace maglev {

enum class OdeMethod {
  kAdams,  // Adams–Moulton, orders 1–12, fixed-point iteration: no Jacobian (non-stiff)
  kBdf,    // BDF, orders 1–5, Newton iteration with the dense Jacobian supplied by the model
};

struct OdeOptions {
  OdeMethod method = OdeMethod::kAdams;
  // Local error test: |e_i| <= rtol * |y_i| + atol_i (CVODE's weighted RMS norm <= 1).
  double rtol = 1e-8;
  std::vector<double> atol = {1e-10};  // one value for every state, or one per state
  long max_steps_between_outputs = 500000;  // CVodeSetMaxNumSteps
  double max_step = 0.0;                    // 0: unlimited (CVodeSetMaxStep)
  double initial_step = 0.0;                // 0: CVODE's estimate
  // Returns the reason when the options are unusable ("rtol must be > 0"), else empty.
  std::string Validate(size_t num_states) const;
};

struct OdeStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_convergence_failures = 0;
  long root_evaluations = 0;
  long restarts = 0;  // re-initialisations at events
  int last_order = 0;
  double last_step = 0.0;
  void Add(const OdeStatistics& other);  // sums counters over restarts
  std::string Brief() const;             // "steps 1234, rhs 2345, ..."
};

class OdeIntegrator {
 public:
  // xdot = f(t, x). Must not throw.
  using Rhs = std::function<void(double t, const double* x, double* xdot)>;
  // Dense Jacobian J = df/dx, column-major n×n (J[i + n*j] = dfi/dxj). Needed for kBdf.
  using Jacobian = std::function<void(double t, const double* x, double* jac)>;
  // Event functions g_k(t, x); an event is reported where one crosses zero.
  using Roots = std::function<void(double t, const double* x, double* g)>;
  // Quadratures q' = h(t, x), integrated alongside without error control.
  using Quadrature = std::function<void(double t, const double* x, double* qdot)>;

  struct Problem {
    size_t num_states = 0;
    Rhs rhs;
    Jacobian jacobian;           // optional (required for kBdf)
    size_t num_roots = 0;
    Roots roots;                 // optional
    std::vector<int> root_directions;  // +1 rising only, -1 falling only, 0 both; may be empty
    size_t num_quadratures = 0;
    Quadrature quadrature;       // optional
  };

  OdeIntegrator(Problem problem, const OdeOptions& options);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  // (Re)starts at (t0, x0) with quadratures q0 (zeros if empty). Counts a restart after the first.
  void Reset(double t0, const double* x0, const double* q0 = nullptr);

  // Integrates towards `tout`. Returns true if `tout` was reached, false if an event fired
  // first (then `fired` holds, per event function, +1/-1 for the crossing direction or 0).
  // On return `t`, `x` (and `q`) hold the solution at the time reached.
  // Throws SolverError on any CVODE failure, with the time reached.
  bool AdvanceTo(double tout, double* t, double* x, double* q = nullptr,
                 std::vector<int>* fired = nullptr);

  OdeStatistics Statistics() const;  // summed over all restarts

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev
