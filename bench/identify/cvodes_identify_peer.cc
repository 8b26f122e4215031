// The compiled peer of `maglev identify` on the identify bench (bench/README.md, "Compiled
// CVODES peer"): what CasADi's cvodes plugin would do, in C++ against Debian's SUNDIALS 6 and
// Ceres, independent of maglev's code. The fit of identify_scipy.py:
//   - eqs 5-7 of Maximov et al. (2020) with eq 12's M(z); resting on the coil until the
//     lifting force i1 i2 M'(z) reaches m g (a CVODES root), inelastic landing (a root);
//   - the measured v smoothed by the zero-phase Whittaker-Henderson smoother (4th differences,
//     half-power point at 10 f), then a natural cubic spline;
//   - residuals (x(t_k) - y_k) / sigma on i1 (sigma 0.05 A) and z (0.001 m) at the rows where
//     they are sampled; theta = log p of R1, l1, R2, beta, alpha1, alpha2, beta1, beta2 (l2, m, g
//     fixed), bounds [p0 / 100, 100 p0], start Table 1;
//   - CVODES Adams (fixed-point iteration) at rtol 1e-7, atol_i
//     = rtol x the peak of state i in a run at the start values (maglev's rule), with CVODES'
//     forward sensitivities dx/dtheta (staggered, in the error test, the state's tolerances),
//     their right-hand side (df/dx) S + df/dtheta from one forward-mode AD evaluation
//     (ceres::Jet, 8 directions) of the templated right-hand side;
//   - at each event at tau(theta) with reset x+ = h(x-), the sensitivity jump
//     dtau/dtheta = -(g_x S- + g_theta) / (g_x f-),  S+ = h_x (S- + f- dtau) - f+ dtau,
//     then CVodeReInit / CVodeSensReInit;
//   - Ceres' Levenberg-Marquardt (DENSE_QR, one residual block per trace evaluated on two
//     threads) with maglev's stopping tolerances for the ring (function 1e-6, parameter 1e-8,
//     gradient 1e-10); a trial point costs a run without sensitivities.
// Its best honest configuration (bench/README.md): rtol 1e-7 (at 1e-6 the cost's integration
// noise, ~0.1, keeps Levenberg-Marquardt rejecting steps for 13 more iterations after the
// optimum; at 1e-8 the same 5 iterations take longer), S in the error test (without it 15
// iterations at 1e-7), staggered corrector (simultaneous: 6 iterations, 1.5x the time), fused
// vector kernels (-30 %).
// Usage: cvodes_identify_peer TRACE.csv... [--repeats N] [--compare v1,...,v8] [--rtol R]
//          [--sens-errcon 0|1] [--ism staggered|simultaneous] [--check-gradient]
// (--check-gradient: the Jacobian against central differences at the start, then exit;
// PEER_LOG=1 prints Ceres' iterations and each run's CVODES statistics on stderr.)
// Prints `key value` lines: the fit's time (best of N, in-process, traces read and smoothed
// beforehand), iterations, final cost (1/2 sum r^2), the fitted values; with --compare
// (maglev's optimum, in the order above) the cost of that point and of the peer's own optimum
// under this model at the fit's rtol and, as the accurate yardstick, at rtol 1e-10.
#include <ceres/ceres.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// Parameter slots; Table 1 (datasets/thomson_ring/maximov2020.toml) is the start.
enum { R1, L1, R2, L2, MASS, BETA, G, A1, A2, B1, B2, kSlots };
constexpr double kTable1[kSlots] = {10.2, 36.303e-3, 61.277e-6, 58.2e-6, 0.053, 0.404, 9.81,
                                    464e-6, 88e-6, 4.77562, 22.74612};
constexpr int kFree = 8;
constexpr int kFreeSlots[kFree] = {R1, L1, R2, BETA, A1, A2, B1, B2};
constexpr const char* kFreeNames[kFree] = {"R1", "l1", "R2", "beta", "alpha1", "alpha2", "beta1", "beta2"};
constexpr double kSupplyF = 60.0, kSigmaI1 = 0.05, kSigmaZ = 0.001;
enum { I1 = 0, I2 = 1, Z = 2, ZDOT = 3, kStates = 4 };
using Jet = ceres::Jet<double, kFree>;

// Eqs 5-7 and eq 12, for double and Jet: l1 i1' + M i2' = V - R1 i1 - M' zdot i2,
// M i1' + l2 i2' = -R2 i2 - M' zdot i1, m z'' = i1 i2 M' - beta zdot - m g (resting: z, zdot held).
template <class T>
void RingRhs(const T* p, bool flying, double v, const T* x, T* d) {
  using std::exp;
  const T e1 = p[A1] * exp(-p[B1] * x[Z]), e2 = p[A2] * exp(-p[B2] * x[Z]);
  const T M = e1 + e2, dM = -p[B1] * e1 - p[B2] * e2;
  const T w = flying ? x[ZDOT] : T(0.0);
  const T u1 = v - p[R1] * x[I1] - dM * w * x[I2];
  const T u2 = -p[R2] * x[I2] - dM * w * x[I1];
  const T det = p[L1] * p[L2] - M * M;
  d[I1] = (p[L2] * u1 - M * u2) / det;
  d[I2] = (p[L1] * u2 - M * u1) / det;
  d[Z] = w;
  d[ZDOT] = flying ? (x[I1] * x[I2] * dM - p[BETA] * w) / p[MASS] - p[G] : T(0.0);
}
// The event function of the mode: flying g = z (landing), resting g = m g - i1 i2 M'(z).
template <class T>
T EventFunction(const T* p, bool flying, const T* x) {
  using std::exp;
  if (flying) return x[Z];
  const T dM = -p[B1] * p[A1] * exp(-p[B1] * x[Z]) - p[B2] * p[A2] * exp(-p[B2] * x[Z]);
  return p[MASS] * p[G] - x[I1] * x[I2] * dM;
}

// A natural cubic spline through (x, y): y_k + b_k h + c_k h^2 + d_k h^3 on [x_k, x_k+1].
struct Spline {
  std::vector<double> x, a, b, c, d;
  double x0 = 0.0, h_mean = 1.0;
  Spline() = default;
  Spline(std::vector<double> xs, const std::vector<double>& ys) : x(std::move(xs)), a(ys) {
    const size_t n = x.size();
    std::vector<double> h(n - 1), m(n, 0.0), diag(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
    for (size_t k = 0; k + 1 < n; ++k) h[k] = x[k + 1] - x[k];
    for (size_t k = 1; k + 1 < n; ++k) {  // the second derivatives m, m_0 = m_n-1 = 0
      diag[k] = 2.0 * (h[k - 1] + h[k]);
      upper[k] = h[k];
      rhs[k] = 6.0 * ((a[k + 1] - a[k]) / h[k] - (a[k] - a[k - 1]) / h[k - 1]);
    }
    for (size_t k = 2; k + 1 < n; ++k) {  // Thomas' algorithm (sub-diagonal h[k-1])
      const double w = h[k - 1] / diag[k - 1];
      diag[k] -= w * upper[k - 1];
      rhs[k] -= w * rhs[k - 1];
    }
    for (size_t k = n - 2; k >= 1; --k) m[k] = (rhs[k] - upper[k] * m[k + 1]) / diag[k];
    b.resize(n - 1);
    c.resize(n - 1);
    d.resize(n - 1);
    for (size_t k = 0; k + 1 < n; ++k) {
      b[k] = (a[k + 1] - a[k]) / h[k] - h[k] * (2.0 * m[k] + m[k + 1]) / 6.0;
      c[k] = 0.5 * m[k];
      d[k] = (m[k + 1] - m[k]) / (6.0 * h[k]);
    }
    x0 = x.front();
    h_mean = (x.back() - x.front()) / static_cast<double>(n - 1);
  }
  double operator()(double t) const {
    const long last = static_cast<long>(b.size()) - 1;
    long k = std::clamp(static_cast<long>((t - x0) / h_mean), 0L, last);  // uniform samples: O(1)
    while (k < last && t >= x[k + 1]) ++k;
    while (k > 0 && t < x[k]) --k;
    const double u = t - x[k];
    return a[k] + u * (b[k] + u * (c[k] + u * d[k]));
  }
};

// (I + lambda D'D) s = y, D the 4th-difference operator, lambda = 1 / (2 sin(pi fc / rate))^8
// (half-power point at fc): a banded Cholesky factorisation, half-bandwidth 4.
std::vector<double> Whittaker(const std::vector<double>& y, double cutoff, double rate) {
  const double lambda = 1.0 / std::pow(2.0 * std::sin(M_PI * cutoff / rate), 8);
  const long n = static_cast<long>(y.size());
  const double c[5] = {1.0, -4.0, 6.0, -4.0, 1.0};
  std::vector<std::array<double, 5>> A(static_cast<size_t>(n));  // A[i][k] = A(i, i - k)
  for (auto& row : A) row = {1.0, 0.0, 0.0, 0.0, 0.0};
  for (long r = 0; r + 4 < n; ++r)
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b <= a; ++b) A[static_cast<size_t>(r + a)][static_cast<size_t>(a - b)] += lambda * c[a] * c[b];
  std::vector<std::array<double, 5>> L(static_cast<size_t>(n));  // L[i][k] = L(i, i - k)
  for (long i = 0; i < n; ++i) {
    for (long k = std::min(4L, i); k >= 0; --k) {
      const long j = i - k;
      double s = A[static_cast<size_t>(i)][static_cast<size_t>(k)];
      for (long m = std::max(0L, i - 4); m < j; ++m)
        if (j - m <= 4) s -= L[static_cast<size_t>(i)][static_cast<size_t>(i - m)] * L[static_cast<size_t>(j)][static_cast<size_t>(j - m)];
      L[static_cast<size_t>(i)][static_cast<size_t>(k)] = k == 0 ? std::sqrt(s) : s / L[static_cast<size_t>(j)][0];
    }
  }
  std::vector<double> s(y);
  for (long i = 0; i < n; ++i) {  // L w = y
    for (long k = 1; k <= std::min(4L, i); ++k) s[static_cast<size_t>(i)] -= L[static_cast<size_t>(i)][static_cast<size_t>(k)] * s[static_cast<size_t>(i - k)];
    s[static_cast<size_t>(i)] /= L[static_cast<size_t>(i)][0];
  }
  for (long i = n - 1; i >= 0; --i) {  // L' s = w
    for (long k = 1; k <= std::min(4L, n - 1 - i); ++k) s[static_cast<size_t>(i)] -= L[static_cast<size_t>(i + k)][static_cast<size_t>(k)] * s[static_cast<size_t>(i + k)];
    s[static_cast<size_t>(i)] /= L[static_cast<size_t>(i)][0];
  }
  return s;
}

struct Trace {
  std::vector<double> t;
  Spline v;
  std::vector<int> rows_i1, rows_z;
  std::vector<double> i1, z;
  size_t Residuals() const { return rows_i1.size() + rows_z.size(); }
};

Trace ReadTrace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.emplace_back();
    if (names.empty()) {
      names = cells;
      cols.resize(names.size());
      continue;
    }
    if (cells.size() != names.size()) throw std::runtime_error(path + ": a row of the wrong length");
    for (size_t c = 0; c < cells.size(); ++c) cols[c].push_back(cells[c].empty() ? NAN : std::stod(cells[c]));
  }
  auto column = [&](const std::string& name) -> const std::vector<double>& {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error(path + ": no column " + name);
    return cols[static_cast<size_t>(it - names.begin())];
  };
  Trace tr;
  tr.t = column("t");
  std::vector<double> tv, v;
  for (size_t k = 0; k < tr.t.size(); ++k)
    if (!std::isnan(column("v")[k])) tv.push_back(tr.t[k]), v.push_back(column("v")[k]);
  const double rate = static_cast<double>(tv.size() - 1) / (tv.back() - tv.front());
  tr.v = Spline(tv, Whittaker(v, 10.0 * kSupplyF, rate));
  for (size_t k = 0; k < tr.t.size(); ++k) {
    if (!std::isnan(column("i1")[k])) tr.rows_i1.push_back(static_cast<int>(k)), tr.i1.push_back(column("i1")[k]);
    if (!std::isnan(column("z")[k])) tr.rows_z.push_back(static_cast<int>(k)), tr.z.push_back(column("z")[k]);
  }
  return tr;
}

void Check(int flag, const char* what, double t) {
  if (flag >= 0) return;
  char* name = CVodeGetReturnFlagName(flag);
  const std::string text = std::string(what) + " failed at t = " + std::to_string(t) + " s: " + name;
  std::free(name);
  throw std::runtime_error(text);
}

struct RunData {
  const Trace* trace;
  const double* p;     // all slots
  const Jet* p_jet;    // all slots, d/dtheta of the free ones
  bool flying = false;
};

int Rhs(double t, N_Vector y, N_Vector ydot, void* user) {
  const RunData& r = *static_cast<RunData*>(user);
  RingRhs<double>(r.p, r.flying, r.trace->v(t), N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

// All sensitivity right-hand sides at once: (df/dx) S_j + df/dtheta_j = the j-th derivative
// of f at (x + eps S, theta + eps e_j), one Jet evaluation.
int SensRhs(int Ns, double t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* user, N_Vector, N_Vector) {
  const RunData& r = *static_cast<RunData*>(user);
  const double* x = N_VGetArrayPointer(y);
  Jet xj[kStates], dj[kStates];
  for (int i = 0; i < kStates; ++i) {
    xj[i] = Jet(x[i]);
    for (int j = 0; j < Ns; ++j) xj[i].v[j] = NV_Ith_S(yS[j], i);
  }
  RingRhs<Jet>(r.p_jet, r.flying, r.trace->v(t), xj, dj);
  for (int j = 0; j < Ns; ++j)
    for (int i = 0; i < kStates; ++i) NV_Ith_S(ySdot[j], i) = dj[i].v[j];
  return 0;
}

int Roots(double, N_Vector y, double* g, void* user) {
  const RunData& r = *static_cast<RunData*>(user);
  g[0] = EventFunction<double>(r.p, r.flying, N_VGetArrayPointer(y));
  return 0;
}

struct Setup {
  double rtol = 1e-6;
  std::array<double, kStates> atol{};
  bool sens_error_control = true;  // S in CVODES' error test (CasADi's default)
  int ism = CV_STAGGERED;          // or CV_SIMULTANEOUS
};

// One run over a trace's rows: residuals r (and, if J, their Jacobian, row-major N x 8).
// Throws on a CVODES failure.
void Run(const Trace& tr, const double* theta, const Setup& s, double* residuals, double* J,
         std::array<double, kStates>* peak = nullptr) {
  double p[kSlots];
  Jet pj[kSlots];
  std::copy(kTable1, kTable1 + kSlots, p);
  for (int k = 0; k < kSlots; ++k) pj[k] = Jet(p[k]);
  for (int j = 0; j < kFree; ++j) {
    p[kFreeSlots[j]] = std::exp(theta[j]);
    pj[kFreeSlots[j]] = Jet(p[kFreeSlots[j]], j);
    pj[kFreeSlots[j]].v[j] = p[kFreeSlots[j]];  // dp/dtheta = p
  }
  RunData data{&tr, p, pj, false};
  const bool sens = J != nullptr;
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector y = N_VNew_Serial(kStates, ctx), atol = N_VNew_Serial(kStates, ctx);
  // Fused vector kernels (one pass per linear combination of the state and all S_j): the
  // integrator's work per step is mostly vector bookkeeping on these 4-element vectors.
  if (N_VEnableFusedOps_Serial(y, SUNTRUE) != 0) throw std::runtime_error("N_VEnableFusedOps_Serial failed");
  N_VConst(0.0, y);
  for (int i = 0; i < kStates; ++i) NV_Ith_S(atol, i) = s.atol[static_cast<size_t>(i)];
  N_Vector* yS = sens ? N_VCloneVectorArray(kFree, y) : nullptr;
  if (sens)
    for (int j = 0; j < kFree; ++j) N_VConst(0.0, yS[j]);
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  const double t0 = tr.t.front();
  Check(CVodeInit(mem, Rhs, t0, y), "CVodeInit", t0);
  Check(CVodeSetUserData(mem, &data), "CVodeSetUserData", t0);
  Check(CVodeSVtolerances(mem, s.rtol, atol), "CVodeSVtolerances", t0);
  Check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps", t0);
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx), nls_sens = nullptr;
  Check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver", t0);
  if (sens) {
    Check(CVodeSensInit(mem, kFree, s.ism, SensRhs, yS), "CVodeSensInit", t0);
    Check(CVodeSensEEtolerances(mem), "CVodeSensEEtolerances", t0);  // S_j carries x's units
    Check(CVodeSetSensErrCon(mem, s.sens_error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon", t0);
    if (s.ism == CV_STAGGERED) {
      nls_sens = SUNNonlinSol_FixedPointSens(kFree, y, 0, ctx);
      Check(CVodeSetNonlinearSolverSensStg(mem, nls_sens), "CVodeSetNonlinearSolverSensStg", t0);
    } else {  // one fixed-point iteration over the state and all S together
      nls_sens = SUNNonlinSol_FixedPointSens(kFree + 1, y, 0, ctx);
      Check(CVodeSetNonlinearSolverSensSim(mem, nls_sens), "CVodeSetNonlinearSolverSensSim", t0);
    }
  }
  Check(CVodeRootInit(mem, 1, Roots), "CVodeRootInit", t0);
  // After a lift-off g = z starts at 0: it is watched once it leaves 0 (no warning for that).
  Check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn", t0);
  int direction = -1;
  Check(CVodeSetRootDirection(mem, &direction), "CVodeSetRootDirection", t0);

  double* x = N_VGetArrayPointer(y);
  const size_t ni = tr.rows_i1.size();
  size_t next_i1 = 0, next_z = 0;
  auto output = [&](size_t k) {  // the residual rows at trace row k
    if (peak)
      for (int i = 0; i < kStates; ++i) (*peak)[static_cast<size_t>(i)] = std::max((*peak)[static_cast<size_t>(i)], std::fabs(x[i]));
    if (!residuals) return;
    for (int state : {I1, Z}) {
      const std::vector<int>& rows = state == I1 ? tr.rows_i1 : tr.rows_z;
      size_t& next = state == I1 ? next_i1 : next_z;
      if (next >= rows.size() || rows[next] != static_cast<int>(k)) continue;
      const double sigma = state == I1 ? kSigmaI1 : kSigmaZ;
      const size_t r = state == I1 ? next : ni + next;
      residuals[r] = (x[state] - (state == I1 ? tr.i1 : tr.z)[next]) / sigma;
      if (J)
        for (int j = 0; j < kFree; ++j) J[r * kFree + static_cast<size_t>(j)] = NV_Ith_S(yS[j], state) / sigma;
      ++next;
    }
  };
  double t = t0;
  output(0);
  for (size_t k = 1; k < tr.t.size(); ++k) {
    while (t < tr.t[k]) {
      const int flag = CVode(mem, tr.t[k], y, &t, CV_NORMAL);
      Check(flag, "CVode", t);
      if (flag != CV_ROOT_RETURN) break;
      // The event: x- and f- in the old mode, the reset, f+ in the new one.
      const double v = tr.v(t);
      double f_minus[kStates], f_plus[kStates];
      RingRhs<double>(p, data.flying, v, x, f_minus);
      if (sens) Check(CVodeGetSens(mem, &t, yS), "CVodeGetSens", t);
      Jet g_j;
      if (sens) {  // g_x S_j + g_theta_j in one Jet evaluation
        Jet xj[kStates];
        for (int i = 0; i < kStates; ++i) {
          xj[i] = Jet(x[i]);
          for (int j = 0; j < kFree; ++j) xj[i].v[j] = NV_Ith_S(yS[j], i);
        }
        g_j = EventFunction<Jet>(pj, data.flying, xj);
      }
      double g_x_f;  // g_x f-: landing g = z; lift-off g = m g - i1 i2 M'(z)
      if (data.flying) {
        g_x_f = f_minus[Z];
      } else {
        const double e1 = p[A1] * std::exp(-p[B1] * x[Z]), e2 = p[A2] * std::exp(-p[B2] * x[Z]);
        const double dM = -p[B1] * e1 - p[B2] * e2, d2M = p[B1] * p[B1] * e1 + p[B2] * p[B2] * e2;
        g_x_f = -(f_minus[I1] * x[I2] * dM + x[I1] * f_minus[I2] * dM + x[I1] * x[I2] * d2M * f_minus[Z]);
      }
      const bool was_flying = data.flying;
      double hx[kStates] = {1.0, 1.0, 1.0, 1.0};
      if (was_flying) {  // inelastic landing: z = zdot = 0; rests unless the force already lifts
        x[Z] = x[ZDOT] = 0.0;
        hx[Z] = hx[ZDOT] = 0.0;
        data.flying = EventFunction<double>(p, false, x) < 0.0;
      } else {  // lift-off: the state is continuous
        x[ZDOT] = 0.0;
        hx[ZDOT] = 0.0;
        data.flying = true;
      }
      if (sens) {
        RingRhs<double>(p, data.flying, v, x, f_plus);
        for (int j = 0; j < kFree; ++j) {
          const double dtau = -g_j.v[j] / g_x_f;
          for (int i = 0; i < kStates; ++i)
            NV_Ith_S(yS[j], i) = hx[i] * (NV_Ith_S(yS[j], i) + f_minus[i] * dtau) - f_plus[i] * dtau;
        }
      }
      Check(CVodeReInit(mem, t, y), "CVodeReInit", t);
      if (sens) Check(CVodeSensReInit(mem, s.ism, yS), "CVodeSensReInit", t);
    }
    if (sens) Check(CVodeGetSens(mem, &t, yS), "CVodeGetSens", t);
    output(k);
  }
  if (std::getenv("PEER_LOG")) {
    long steps = 0, rhs = 0, srhs = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &rhs);
    if (sens) CVodeGetSensNumRhsEvals(mem, &srhs);
    std::fprintf(stderr, "run: sens %d steps %ld rhs %ld sens rhs %ld\n", sens ? 1 : 0, steps, rhs, srhs);
  }
  CVodeFree(&mem);
  SUNNonlinSolFree(nls);
  if (nls_sens) SUNNonlinSolFree(nls_sens);
  if (yS) N_VDestroyVectorArray(yS, kFree);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
}

class TraceCost : public ceres::CostFunction {
 public:
  TraceCost(const Trace& trace, const Setup& setup) : trace_(trace), setup_(setup) {
    set_num_residuals(static_cast<int>(trace.Residuals()));
    mutable_parameter_block_sizes()->push_back(kFree);
  }
  bool Evaluate(double const* const* theta, double* residuals, double** jacobians) const override {
    try {
      Run(trace_, theta[0], setup_, residuals, jacobians && jacobians[0] ? jacobians[0] : nullptr);
      return true;
    } catch (const std::exception&) {
      return false;  // Ceres rejects the step
    }
  }

 private:
  const Trace& trace_;
  const Setup& setup_;
};

double Cost(const std::vector<Trace>& traces, const double* theta, const Setup& s) {
  double cost = 0.0;
  for (const Trace& tr : traces) {
    std::vector<double> r(tr.Residuals());
    Run(tr, theta, s, r.data(), nullptr);
    for (double v : r) cost += 0.5 * v * v;
  }
  return cost;
}

// atol_i = rtol x |peak of state i| in runs at the start values (rtol, atol rtol 1e-3),
// floored at 1e-3 A, 1e-3 A, 1e-4 m, 1e-3 m/s (maglev's rule, RingRig::Prepare).
Setup Tolerances(const std::vector<Trace>& traces, double rtol, const double* theta0, Setup s = {}) {
  s.rtol = rtol;
  s.atol.fill(rtol * 1e-3);
  std::array<double, kStates> peak = {1e-3, 1e-3, 1e-4, 1e-3};
  for (const Trace& tr : traces) Run(tr, theta0, s, nullptr, nullptr, &peak);
  for (int i = 0; i < kStates; ++i) s.atol[static_cast<size_t>(i)] = rtol * peak[static_cast<size_t>(i)];
  return s;
}

// The Jacobian of the residuals (sensitivities and event jumps) against central differences of
// the residuals at theta (step 1e-5, both at rtol 1e-12): the largest difference in each
// column relative to that column's largest entry.
void CheckGradient(const std::vector<Trace>& traces, const double* theta0) {
  const Setup s = Tolerances(traces, 1e-12, theta0);
  for (const Trace& tr : traces) {
    const size_t n = tr.Residuals();
    std::vector<double> r(n), J(n * kFree), rp(n), rm(n);
    Run(tr, theta0, s, r.data(), J.data());
    for (int j = 0; j < kFree; ++j) {
      double th[kFree];
      std::copy(theta0, theta0 + kFree, th);
      th[j] = theta0[j] + 1e-5;
      Run(tr, th, s, rp.data(), nullptr);
      th[j] = theta0[j] - 1e-5;
      Run(tr, th, s, rm.data(), nullptr);
      double big = 0.0, worst = 0.0;
      for (size_t k = 0; k < n; ++k) {
        big = std::max(big, std::fabs(J[k * kFree + static_cast<size_t>(j)]));
        worst = std::max(worst, std::fabs(J[k * kFree + static_cast<size_t>(j)] - (rp[k] - rm[k]) / 2e-5));
      }
      std::printf("gradient_check_%s %.3e\n", kFreeNames[j], worst / big);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  std::vector<double> compare;
  int repeats = 1;
  double rtol = 1e-7;
  bool check_gradient = false;
  Setup config;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--check-gradient") {
        check_gradient = true;
      } else if (a == "--sens-errcon" && i + 1 < argc) {
        config.sens_error_control = std::string(argv[++i]) == "1";
      } else if (a == "--ism" && i + 1 < argc) {
        config.ism = std::string(argv[++i]) == "simultaneous" ? CV_SIMULTANEOUS : CV_STAGGERED;
      } else if (a == "--repeats" && i + 1 < argc) {
        repeats = std::stoi(argv[++i]);
      } else if (a == "--rtol" && i + 1 < argc) {
        rtol = std::stod(argv[++i]);
      } else if (a == "--compare" && i + 1 < argc) {
        std::stringstream ss(argv[++i]);
        for (std::string v; std::getline(ss, v, ',');) compare.push_back(std::stod(v));
        if (compare.size() != kFree) throw std::invalid_argument("--compare needs 8 values");
      } else if (a.rfind("--", 0) == 0) {
        throw std::invalid_argument("unknown option " + a);
      } else {
        paths.push_back(a);
      }
    }
    if (paths.empty()) throw std::invalid_argument("no trace given");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cvodes_identify_peer: %s\n", e.what());
    return 2;
  }
  try {
    std::vector<Trace> traces;
    for (const std::string& p : paths) traces.push_back(ReadTrace(p));
    double theta0[kFree];
    for (int j = 0; j < kFree; ++j) theta0[j] = std::log(kTable1[kFreeSlots[j]]);
    if (check_gradient) {
      CheckGradient(traces, theta0);
      return 0;
    }
    const Setup setup = Tolerances(traces, rtol, theta0, config);
    double best = 1e30;
    double theta[kFree];
    ceres::Solver::Summary summary;
    for (int rep = 0; rep < repeats; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      std::copy(theta0, theta0 + kFree, theta);
      ceres::Problem problem;
      for (const Trace& tr : traces) problem.AddResidualBlock(new TraceCost(tr, setup), nullptr, theta);
      for (int j = 0; j < kFree; ++j) {
        problem.SetParameterLowerBound(theta, j, theta0[j] - std::log(100.0));
        problem.SetParameterUpperBound(theta, j, theta0[j] + std::log(100.0));
      }
      ceres::Solver::Options o;
      o.minimizer_type = ceres::TRUST_REGION;
      o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      o.linear_solver_type = ceres::DENSE_QR;
      o.function_tolerance = 1e-6;
      o.parameter_tolerance = 1e-8;
      o.gradient_tolerance = 1e-10;
      o.max_num_iterations = 200;
      o.num_threads = 2;
      o.logging_type = std::getenv("PEER_LOG") ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
      o.minimizer_progress_to_stdout = std::getenv("PEER_LOG") != nullptr;
      ceres::Solve(o, &problem, &summary);
      if (std::getenv("PEER_LOG")) std::fprintf(stderr, "%s\n", summary.FullReport().c_str());
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    if (!summary.IsSolutionUsable()) throw std::runtime_error("the fit failed: " + summary.message);
    std::printf("peer_fit_seconds %.6f\npeer_iterations %d\npeer_final_cost %.6f\n", best,
                static_cast<int>(summary.iterations.size()) - 1, summary.final_cost);
    std::printf("peer_termination %s\n", ceres::TerminationTypeToString(summary.termination_type));
    for (int j = 0; j < kFree; ++j) std::printf("peer_%s %.10g\n", kFreeNames[j], std::exp(theta[j]));
    if (!compare.empty()) {
      double theta_m[kFree];
      for (int j = 0; j < kFree; ++j) theta_m[j] = std::log(compare[static_cast<size_t>(j)]);
      const Setup accurate = Tolerances(traces, 1e-10, theta0);
      std::printf("peer_cost_at_maglev %.6f\npeer_cost_at_maglev_accurate %.6f\npeer_cost_own_accurate %.6f\n",
                  Cost(traces, theta_m, setup), Cost(traces, theta_m, accurate), Cost(traces, theta, accurate));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cvodes_identify_peer: %s\n", e.what());
    return 1;
  }
  return 0;
}
