#include "sim/ode_integrator.h"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/errors.h"

namespace maglev {

std::string OdeOptions::Validate(size_t num_states) const {
  if (!(rtol > 0.0) || !(rtol < 1.0)) return "rtol must be in (0, 1)";
  if (atol.size() != 1 && atol.size() != num_states)
    return "atol must have one value or one per state";
  for (double a : atol)
    if (!(a > 0.0)) return "atol must be > 0";
  if (max_steps_between_outputs <= 0) return "max_steps must be > 0";
  if (max_step < 0.0 || initial_step < 0.0) return "max_step and initial_step must be >= 0";
  return "";
}

void OdeStatistics::Add(const OdeStatistics& o) {
  steps += o.steps;
  rhs_evaluations += o.rhs_evaluations;
  jacobian_evaluations += o.jacobian_evaluations;
  error_test_failures += o.error_test_failures;
  nonlinear_iterations += o.nonlinear_iterations;
  nonlinear_convergence_failures += o.nonlinear_convergence_failures;
  root_evaluations += o.root_evaluations;
  restarts += o.restarts;
  if (o.last_order != 0) last_order = o.last_order;
  if (o.last_step != 0.0) last_step = o.last_step;
}

std::string OdeStatistics::Brief() const {
  std::ostringstream os;
  os << "steps " << steps << ", rhs evaluations " << rhs_evaluations << ", jacobians "
     << jacobian_evaluations << ", error-test failures " << error_test_failures
     << ", nonlinear iterations " << nonlinear_iterations << " (" << nonlinear_convergence_failures
     << " failed), restarts " << restarts;
  return os.str();
}

struct OdeIntegrator::Impl {
  Problem problem;
  OdeOptions options;
  SUNContext ctx = nullptr;
  void* cvode = nullptr;
  N_Vector y = nullptr;
  N_Vector q = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix jac_matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  bool initialised = false;
  OdeStatistics finished;  // statistics of the segments before the last Reset
  std::string last_message;  // CVODE's own text for the last error

  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (nonlinear_solver) SUNNonlinSolFree(nonlinear_solver);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (jac_matrix) SUNMatDestroy(jac_matrix);
    if (abstol) N_VDestroy(abstol);
    if (q) N_VDestroy(q);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  // CVODE functions: the flag named by CVodeGetReturnFlagName, and CVODE's own message.
  [[noreturn]] void Fail(const char* function, int flag, double t) const {
    char* name = CVodeGetReturnFlagName(flag);
    std::ostringstream os;
    os << function << " failed at t = " << t << " s with " << (name ? name : "unknown flag");
    std::free(name);
    if (!last_message.empty()) os << ": " << last_message;
    throw SolverError(os.str());
  }

  void Check(int flag, const char* function, double t = 0.0) const {
    if (flag < 0) Fail(function, flag, t);
  }

  // Functions outside CVODE (SUNContext_Create, the N_Vector, matrix and solver
  // constructors): a nonzero flag or a null object, named by the function.
  static void CheckSundials(int flag, const char* function) {
    if (flag != 0)
      throw SolverError(std::string(function) + " failed with flag " + std::to_string(flag));
  }
  template <class T>
  static T Created(T object, const char* function) {
    if (!object) throw SolverError(std::string(function) + " returned NULL (out of memory)");
    return object;
  }

  double CurrentTime() const {
    realtype t = 0.0;
    return CVodeGetCurrentTime(cvode, &t) == CV_SUCCESS ? t : NAN;
  }

  OdeStatistics Segment() const {
    OdeStatistics s;
    if (!initialised) return s;
    const double t = CurrentTime();
    Check(CVodeGetNumSteps(cvode, &s.steps), "CVodeGetNumSteps", t);
    Check(CVodeGetNumRhsEvals(cvode, &s.rhs_evaluations), "CVodeGetNumRhsEvals", t);
    Check(CVodeGetNumErrTestFails(cvode, &s.error_test_failures), "CVodeGetNumErrTestFails", t);
    Check(CVodeGetNumNonlinSolvIters(cvode, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters", t);
    Check(CVodeGetNumNonlinSolvConvFails(cvode, &s.nonlinear_convergence_failures),
          "CVodeGetNumNonlinSolvConvFails", t);
    if (problem.num_roots > 0)
      Check(CVodeGetNumGEvals(cvode, &s.root_evaluations), "CVodeGetNumGEvals", t);
    if (linear_solver) Check(CVodeGetNumJacEvals(cvode, &s.jacobian_evaluations), "CVodeGetNumJacEvals", t);
    Check(CVodeGetLastOrder(cvode, &s.last_order), "CVodeGetLastOrder", t);
    Check(CVodeGetLastStep(cvode, &s.last_step), "CVodeGetLastStep", t);
    return s;
  }

  static int RhsCallback(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->problem.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    const double* f = N_VGetArrayPointer(ydot);
    for (size_t i = 0; i < self->problem.num_states; ++i)
      if (!std::isfinite(f[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  }
  static int JacCallback(realtype t, N_Vector y, N_Vector, SUNMatrix jac, void* data, N_Vector,
                         N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    self->problem.jacobian(t, N_VGetArrayPointer(y), SM_DATA_D(jac));
    return 0;
  }
  static int RootCallback(realtype t, N_Vector y, realtype* g, void* data) {
    static_cast<Impl*>(data)->problem.roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  static int QuadCallback(realtype t, N_Vector y, N_Vector qdot, void* data) {
    static_cast<Impl*>(data)->problem.quadrature(t, N_VGetArrayPointer(y),
                                                  N_VGetArrayPointer(qdot));
    return 0;
  }
  static void ErrorCallback(int, const char*, const char*, char* msg, void* data) {
    static_cast<Impl*>(data)->last_message = msg ? msg : "";
  }
};

OdeIntegrator::OdeIntegrator(Problem problem, const OdeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const size_t n = problem.num_states;
  if (const std::string why = options.Validate(n); !why.empty()) throw InputError(why);
  if (options.method == OdeMethod::kBdf && !problem.jacobian)
    throw std::logic_error("OdeIntegrator: BDF needs the model's Jacobian");
  impl_->problem = std::move(problem);
  impl_->options = options;
  Impl& m = *impl_;
  const auto length = static_cast<sunindextype>(n);
  Impl::CheckSundials(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = Impl::Created(N_VNew_Serial(length, m.ctx), "N_VNew_Serial");
  m.abstol = Impl::Created(N_VNew_Serial(length, m.ctx), "N_VNew_Serial");
  for (size_t i = 0; i < n; ++i)
    NV_Ith_S(m.abstol, i) = options.atol.size() == 1 ? options.atol[0] : options.atol[i];
  N_VConst(0.0, m.y);
  m.cvode = Impl::Created(CVodeCreate(options.method == OdeMethod::kBdf ? CV_BDF : CV_ADAMS, m.ctx),
                          "CVodeCreate");
  m.Check(CVodeSetErrHandlerFn(m.cvode, &Impl::ErrorCallback, &m), "CVodeSetErrHandlerFn");
  m.Check(CVodeInit(m.cvode, &Impl::RhsCallback, 0.0, m.y), "CVodeInit");
  m.Check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  m.Check(CVodeSVtolerances(m.cvode, options.rtol, m.abstol), "CVodeSVtolerances");
  m.Check(CVodeSetMaxNumSteps(m.cvode, options.max_steps_between_outputs), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) m.Check(CVodeSetMaxStep(m.cvode, options.max_step), "CVodeSetMaxStep");
  if (options.initial_step > 0.0)
    m.Check(CVodeSetInitStep(m.cvode, options.initial_step), "CVodeSetInitStep");
  if (options.method == OdeMethod::kBdf) {
    m.jac_matrix = Impl::Created(SUNDenseMatrix(length, length, m.ctx), "SUNDenseMatrix");
    m.linear_solver = Impl::Created(SUNLinSol_Dense(m.y, m.jac_matrix, m.ctx), "SUNLinSol_Dense");
    m.Check(CVodeSetLinearSolver(m.cvode, m.linear_solver, m.jac_matrix), "CVodeSetLinearSolver");
    m.Check(CVodeSetJacFn(m.cvode, &Impl::JacCallback), "CVodeSetJacFn");
  } else {
    // Adams–Moulton with fixed-point iteration: no Jacobian, suited to non-stiff problems.
    m.nonlinear_solver = Impl::Created(SUNNonlinSol_FixedPoint(m.y, 0, m.ctx), "SUNNonlinSol_FixedPoint");
    m.Check(CVodeSetNonlinearSolver(m.cvode, m.nonlinear_solver), "CVodeSetNonlinearSolver");
  }
  if (m.problem.num_roots > 0) {
    m.Check(CVodeRootInit(m.cvode, static_cast<int>(m.problem.num_roots), &Impl::RootCallback),
            "CVodeRootInit");
    if (!m.problem.root_directions.empty()) {
      std::vector<int> dirs = m.problem.root_directions;
      m.Check(CVodeSetRootDirection(m.cvode, dirs.data()), "CVodeSetRootDirection");
    }
  }
  if (m.problem.num_quadratures > 0) {
    m.q = Impl::Created(N_VNew_Serial(static_cast<sunindextype>(m.problem.num_quadratures), m.ctx),
                        "N_VNew_Serial");
    N_VConst(0.0, m.q);
    m.Check(CVodeQuadInit(m.cvode, &Impl::QuadCallback, m.q), "CVodeQuadInit");
  }
}

OdeIntegrator::~OdeIntegrator() = default;

void OdeIntegrator::Reset(double t0, const double* x0, const double* q0) {
  Impl& m = *impl_;
  if (m.initialised) {
    OdeStatistics s = m.Segment();
    s.restarts = 1;
    m.finished.Add(s);
  }
  for (size_t i = 0; i < m.problem.num_states; ++i) NV_Ith_S(m.y, i) = x0[i];
  m.last_message.clear();
  m.Check(CVodeReInit(m.cvode, t0, m.y), "CVodeReInit", t0);
  if (m.q) {
    for (size_t i = 0; i < m.problem.num_quadratures; ++i) NV_Ith_S(m.q, i) = q0 ? q0[i] : 0.0;
    m.Check(CVodeQuadReInit(m.cvode, m.q), "CVodeQuadReInit", t0);
  }
  m.initialised = true;
}

bool OdeIntegrator::AdvanceTo(double tout, double* t, double* x, double* q,
                              std::vector<int>* fired) {
  Impl& m = *impl_;
  if (!m.initialised) throw std::logic_error("OdeIntegrator::AdvanceTo before Reset");
  realtype t_reached = 0.0;
  const int flag = CVode(m.cvode, tout, m.y, &t_reached, CV_NORMAL);
  if (flag < 0) m.Fail("CVode", flag, m.CurrentTime());
  *t = t_reached;
  for (size_t i = 0; i < m.problem.num_states; ++i) x[i] = NV_Ith_S(m.y, i);
  if (q && m.q) {
    realtype tq = 0.0;
    m.Check(CVodeGetQuad(m.cvode, &tq, m.q), "CVodeGetQuad", t_reached);
    for (size_t i = 0; i < m.problem.num_quadratures; ++i) q[i] = NV_Ith_S(m.q, i);
  }
  if (flag == CV_ROOT_RETURN) {
    if (fired) {
      fired->assign(m.problem.num_roots, 0);
      m.Check(CVodeGetRootInfo(m.cvode, fired->data()), "CVodeGetRootInfo", t_reached);
    }
    return false;
  }
  return true;
}

OdeStatistics OdeIntegrator::Statistics() const {
  OdeStatistics s = impl_->finished;
  s.Add(impl_->Segment());
  return s;
}

}  // namespace maglev
