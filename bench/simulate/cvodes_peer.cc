// The compiled peer of `maglev simulate` (bench/README.md, "Compiled CVODES peer"): the
// switch-on transient of the Table 1 ring (Maximov et al. 2020, eqs 5-7, exponential M(z) of
// eq 12; the values of datasets/thomson_ring/maximov2020.toml, as in simulate_scipy.py) as an
// expert would write it in C++ against Debian's SUNDIALS 6, independent of maglev's code:
//   - CVODES Adams-Moulton with the fixed-point iteration (no Jacobian: the problem is not
//     stiff), or BDF with Newton, a dense linear solver and the analytic Jacobian;
//   - rtol 1e-9, atol 1e-10 on every state (maglev's bench settings), no maximum step;
//   - lift-off (m g - i1 i2 M'(z) falling through 0 while resting), landing (z falling through
//     0, inelastic: z = zdot = 0, then resting unless the lifting force already exceeds m g)
//     and the apex (zdot falling through 0, for the peak height) as CVODES root functions,
//     CVodeReInit after each mode change;
//   - the mean height over the last 6 supply cycles and the energies (eq 5-7 power balance)
//     as CVODES quadratures (not error-controlled, as maglev's);
//   - samples at `rate` from CVODES' interpolant (CV_NORMAL to each output time), streamed to
//     the CSV file (t, v, i1, i2, z, zdot) through a 64 kB buffer, each number either in its
//     shortest round-trip form (std::to_chars, what maglev writes) or with printf's %.17g.
// Usage: cvodes_peer [--method adams|bdf] [--duration S] [--rate HZ] [--rtol R] [--atol A]
//                    [--out FILE.csv] [--format shortest|printf] [--repeats N]
// Prints the summary as `key value` lines; with --repeats N the integration alone (samples kept
// in memory, no file) is also timed in-process, best of N.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// Table 1 of Maximov et al. (2020), SI units (datasets/thomson_ring/maximov2020.toml).
constexpr double R1 = 10.2, l1 = 36.303e-3, R2 = 61.277e-6, l2 = 58.2e-6;
constexpr double mass = 0.053, beta = 0.404, g = 9.81;
constexpr double a1 = 464e-6, a2 = 88e-6, b1 = 4.77562, b2 = 22.74612;
constexpr double V_rms = 120.0, f = 60.0;
const double omega = 2.0 * M_PI * f, V_peak = std::sqrt(2.0) * V_rms;

enum { I1 = 0, I2 = 1, Z = 2, ZDOT = 3, kStates = 4 };
enum { QZ = 0, QSUPPLY, QCOIL, QRING, QFRICTION, kQuadratures };

struct Mz {
  double M, dM, d2M;  // H, H/m, H/m^2
};
Mz EvaluateMz(double z) {
  const double e1 = a1 * std::exp(-b1 * z), e2 = a2 * std::exp(-b2 * z);
  return {e1 + e2, -b1 * e1 - b2 * e2, b1 * b1 * e1 + b2 * b2 * e2};
}
double Voltage(double t) { return V_peak * std::cos(omega * t); }

struct Ring {
  bool flying = false;
  long rhs_calls = 0;
};

// Eqs 5-7: l1 i1' + M i2' = V - R1 i1 - M' zdot i2, M i1' + l2 i2' = -R2 i2 - M' zdot i1,
// m z'' = i1 i2 M' - beta zdot - m g; resting: z and zdot held (zdot = 0 in the circuit).
int Rhs(double t, N_Vector y, N_Vector ydot, void* data) {
  Ring& ring = *static_cast<Ring*>(data);
  ++ring.rhs_calls;
  const double* x = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  const Mz m = EvaluateMz(x[Z]);
  const double w = ring.flying ? x[ZDOT] : 0.0;
  const double e1 = Voltage(t) - R1 * x[I1] - m.dM * w * x[I2];
  const double e2 = -R2 * x[I2] - m.dM * w * x[I1];
  const double det = l1 * l2 - m.M * m.M;
  d[I1] = (l2 * e1 - m.M * e2) / det;
  d[I2] = (l1 * e2 - m.M * e1) / det;
  d[Z] = w;
  d[ZDOT] = ring.flying ? (x[I1] * x[I2] * m.dM - beta * w) / mass - g : 0.0;
  return 0;
}

// The Jacobian of Rhs (BDF's Newton iteration), by hand from the same equations.
int Jacobian(double t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  const Ring& ring = *static_cast<Ring*>(data);
  const double* x = N_VGetArrayPointer(y);
  const Mz m = EvaluateMz(x[Z]);
  const double i1 = x[I1], i2 = x[I2], w = ring.flying ? x[ZDOT] : 0.0;
  const double e1 = Voltage(t) - R1 * i1 - m.dM * w * i2, e2 = -R2 * i2 - m.dM * w * i1;
  const double det = l1 * l2 - m.M * m.M, ddet_dz = -2.0 * m.M * m.dM;
  const double di1 = (l2 * e1 - m.M * e2) / det, di2 = (l1 * e2 - m.M * e1) / det;
  // Partial derivatives of e1, e2 by (i1, i2, z, zdot); zdot enters only while flying.
  const double fly = ring.flying ? 1.0 : 0.0;
  const double de1[4] = {-R1, -m.dM * w, -m.d2M * w * i2, -fly * m.dM * i2};
  const double de2[4] = {-m.dM * w, -R2, -m.d2M * w * i1, -fly * m.dM * i1};
  for (int k = 0; k < 4; ++k) {
    const double dM = k == Z ? m.dM : 0.0, dd = k == Z ? ddet_dz : 0.0;
    SM_ELEMENT_D(J, I1, k) = (l2 * de1[k] - m.M * de2[k] - dM * e2 - di1 * dd) / det;
    SM_ELEMENT_D(J, I2, k) = (l1 * de2[k] - m.M * de1[k] - dM * e1 - di2 * dd) / det;
    SM_ELEMENT_D(J, Z, k) = k == ZDOT ? fly : 0.0;
  }
  SM_ELEMENT_D(J, ZDOT, I1) = fly * i2 * m.dM / mass;
  SM_ELEMENT_D(J, ZDOT, I2) = fly * i1 * m.dM / mass;
  SM_ELEMENT_D(J, ZDOT, Z) = fly * i1 * i2 * m.d2M / mass;
  SM_ELEMENT_D(J, ZDOT, ZDOT) = -fly * beta / mass;
  return 0;
}

// The hand-written Jacobian against central differences of Rhs at a flying and a resting
// state (step 1e-6 of each component's scale): throws unless every entry agrees to 1e-6 of its
// row's largest entry.
void CheckJacobian() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector y = N_VNew_Serial(kStates, ctx), f1 = N_VNew_Serial(kStates, ctx), f2 = N_VNew_Serial(kStates, ctx);
  SUNMatrix J = SUNDenseMatrix(kStates, kStates, ctx);
  const double state[kStates] = {20.0, -300.0, 0.08, 0.5}, scale[kStates] = {20.0, 300.0, 0.1, 1.0};
  double worst = 0.0;
  for (bool flying : {true, false}) {
    Ring ring;
    ring.flying = flying;
    double* x = N_VGetArrayPointer(y);
    std::copy(state, state + kStates, x);
    Jacobian(0.003, y, nullptr, J, &ring, nullptr, nullptr, nullptr);
    for (int k = 0; k < kStates; ++k) {
      const double h = 1e-6 * scale[k];
      x[k] = state[k] + h;
      Rhs(0.003, y, f1, &ring);
      x[k] = state[k] - h;
      Rhs(0.003, y, f2, &ring);
      x[k] = state[k];
      for (int i = 0; i < kStates; ++i) {
        double row = 1e-300;
        for (int j = 0; j < kStates; ++j) row = std::max(row, std::fabs(SM_ELEMENT_D(J, i, j)) * scale[j]);
        const double fd = (NV_Ith_S(f1, i) - NV_Ith_S(f2, i)) / (2.0 * h);
        worst = std::max(worst, std::fabs(fd - SM_ELEMENT_D(J, i, k)) * scale[k] / row);
      }
    }
  }
  SUNMatDestroy(J);
  N_VDestroy(y);
  N_VDestroy(f1);
  N_VDestroy(f2);
  SUNContext_Free(&ctx);
  if (worst > 1e-6) throw std::runtime_error("the Jacobian disagrees with central differences: " + std::to_string(worst));
}

// q' = (z, V i1, R1 i1^2, R2 i2^2, beta zdot^2).
int Quadrature(double t, N_Vector y, N_Vector qdot, void* data) {
  const Ring& ring = *static_cast<Ring*>(data);
  const double* x = N_VGetArrayPointer(y);
  double* q = N_VGetArrayPointer(qdot);
  q[QZ] = x[Z];
  q[QSUPPLY] = Voltage(t) * x[I1];
  q[QCOIL] = R1 * x[I1] * x[I1];
  q[QRING] = R2 * x[I2] * x[I2];
  q[QFRICTION] = ring.flying ? beta * x[ZDOT] * x[ZDOT] : 0.0;
  return 0;
}

// Flying: g0 = z (landing), g1 = zdot (apex); resting: g0 = m g - i1 i2 M'(z) (lift-off).
int Roots(double, N_Vector y, double* gout, void* data) {
  const Ring& ring = *static_cast<Ring*>(data);
  const double* x = N_VGetArrayPointer(y);
  if (ring.flying) {
    gout[0] = x[Z];
    gout[1] = x[ZDOT];
  } else {
    gout[0] = mass * g - x[I1] * x[I2] * EvaluateMz(x[Z]).dM;
    gout[1] = 1.0;
  }
  return 0;
}

void Check(int flag, const char* what, double t = 0.0) {
  if (flag >= 0) return;
  char* name = CVodeGetReturnFlagName(flag);
  const std::string text = std::string(what) + " failed at t = " + std::to_string(t) + " s: " + name;
  std::free(name);
  throw std::runtime_error(text);
}
template <class T>
T Created(T object, const char* what) {
  if (!object) throw std::runtime_error(std::string(what) + " returned NULL");
  return object;
}

struct Options {
  std::string method = "adams", out, format = "shortest";
  double duration = 10.0, rate = 5000.0, rtol = 1e-9, atol = 1e-10;
  int repeats = 0;
};

// Rows of six numbers into a 64 kB buffer, flushed to `file` (null: kept nowhere).
class CsvOut {
 public:
  CsvOut(FILE* file, bool shortest) : file_(file), shortest_(shortest) { buffer_.reserve(kFlush + 512); }
  void Row(const double* v) {
    if (!file_) return;
    char cell[32];
    for (int c = 0; c < 6; ++c) {
      if (c) buffer_.push_back(',');
      const int n = shortest_ ? static_cast<int>(std::to_chars(cell, cell + sizeof cell, v[c]).ptr - cell)
                              : std::snprintf(cell, sizeof cell, "%.17g", v[c]);
      buffer_.append(cell, static_cast<size_t>(n));
    }
    buffer_.push_back('\n');
    if (buffer_.size() >= kFlush) Flush();
  }
  void Flush() {
    if (file_ && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw std::runtime_error("write failed");
    buffer_.clear();
  }

 private:
  static constexpr size_t kFlush = 1 << 16;
  FILE* file_;
  bool shortest_;
  std::string buffer_;
};

struct Result {
  long steps = 0, rhs = 0, root_returns = 0, rows = 0;
  double liftoff = -1.0, peak = 0.0, mean_height = 0.0, supply = 0.0, imbalance = 0.0;
  std::vector<double> samples;  // t, v, i1, i2, z, zdot per row (only with `keep`)
};

// One run: samples to `csv` and (keep) into the result.
Result Simulate(const Options& o, CsvOut& csv, bool keep) {
  Ring ring;
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector y = Created(N_VNew_Serial(kStates, ctx), "N_VNew_Serial");
  N_Vector q = Created(N_VNew_Serial(kQuadratures, ctx), "N_VNew_Serial");
  N_VConst(0.0, y);
  N_VConst(0.0, q);
  const bool adams = o.method == "adams";
  void* mem = Created(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx), "CVodeCreate");
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  Check(CVodeInit(mem, Rhs, 0.0, y), "CVodeInit");
  Check(CVodeSetUserData(mem, &ring), "CVodeSetUserData");
  Check(CVodeSStolerances(mem, o.rtol, o.atol), "CVodeSStolerances");
  Check(CVodeSetMaxNumSteps(mem, 10000000), "CVodeSetMaxNumSteps");
  if (adams) {
    nls = Created(SUNNonlinSol_FixedPoint(y, 0, ctx), "SUNNonlinSol_FixedPoint");
    Check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver");
  } else {
    A = Created(SUNDenseMatrix(kStates, kStates, ctx), "SUNDenseMatrix");
    ls = Created(SUNLinSol_Dense(y, A, ctx), "SUNLinSol_Dense");
    Check(CVodeSetLinearSolver(mem, ls, A), "CVodeSetLinearSolver");
    Check(CVodeSetJacFn(mem, Jacobian), "CVodeSetJacFn");
  }
  Check(CVodeQuadInit(mem, Quadrature, q), "CVodeQuadInit");
  Check(CVodeRootInit(mem, 2, Roots), "CVodeRootInit");
  int directions[2] = {-1, -1};
  Check(CVodeSetRootDirection(mem, directions), "CVodeSetRootDirection");

  Result r;
  const double window = 6.0 / f, t_window = o.duration - window;
  const long rows = static_cast<long>(std::floor(o.duration * o.rate + 1e-9));
  if (keep) r.samples.reserve(6 * static_cast<size_t>(rows + 1));
  double* x = N_VGetArrayPointer(y);
  double* qv = N_VGetArrayPointer(q);
  auto record = [&](double t) {
    const double row[6] = {t, Voltage(t), x[I1], x[I2], x[Z], x[ZDOT]};
    csv.Row(row);
    if (keep) r.samples.insert(r.samples.end(), row, row + 6);
    r.peak = std::max(r.peak, x[Z]);
    ++r.rows;
  };
  double t = 0.0, q_window = 0.0, impact = 0.0;
  long steps_before = 0;
  // Integrates to `tout`, handling the events on the way.
  auto advance = [&](double tout) {
    while (t < tout) {
      const int flag = CVode(mem, tout, y, &t, CV_NORMAL);
      Check(flag, "CVode", t);
      if (flag != CV_ROOT_RETURN) return;
      ++r.root_returns;
      int fired[2] = {0, 0};
      Check(CVodeGetRootInfo(mem, fired), "CVodeGetRootInfo", t);
      if (ring.flying && fired[0] == 0) {  // the apex: only the peak height
        r.peak = std::max(r.peak, x[Z]);
        continue;
      }
      Check(CVodeGetQuad(mem, &t, q), "CVodeGetQuad", t);
      if (!ring.flying) {  // lift-off: the state is continuous
        x[ZDOT] = 0.0;
        ring.flying = true;
        if (r.liftoff < 0.0) r.liftoff = t;
      } else {  // landing, inelastic
        impact += 0.5 * mass * x[ZDOT] * x[ZDOT];
        x[Z] = x[ZDOT] = 0.0;
        ring.flying = x[I1] * x[I2] * EvaluateMz(0.0).dM > mass * g;
      }
      long n = 0;
      Check(CVodeGetNumSteps(mem, &n), "CVodeGetNumSteps", t);
      steps_before += n;
      Check(CVodeReInit(mem, t, y), "CVodeReInit", t);
      Check(CVodeQuadReInit(mem, q), "CVodeQuadReInit", t);
    }
  };
  bool window_read = false;
  auto read_window = [&](double tout) {  // ∫z dt at the window's start, once
    if (window_read || t_window > tout) return;
    advance(t_window);
    Check(CVodeGetQuad(mem, &t, q), "CVodeGetQuad", t);
    q_window = qv[QZ];
    window_read = true;
  };
  record(0.0);
  for (long k = 1; k <= rows; ++k) {
    const double tk = std::min(static_cast<double>(k) / o.rate, o.duration);
    read_window(tk);
    advance(tk);
    record(t);
  }
  read_window(o.duration);
  advance(o.duration);
  Check(CVodeGetQuad(mem, &t, q), "CVodeGetQuad", t);
  long n = 0;
  Check(CVodeGetNumSteps(mem, &n), "CVodeGetNumSteps", t);
  r.steps = steps_before + n;
  r.rhs = ring.rhs_calls;
  r.mean_height = (qv[QZ] - q_window) / window;
  const Mz m = EvaluateMz(x[Z]);
  const double kinetic = ring.flying ? 0.5 * mass * x[ZDOT] * x[ZDOT] : 0.0;
  const double magnetic = 0.5 * l1 * x[I1] * x[I1] + 0.5 * l2 * x[I2] * x[I2] + m.M * x[I1] * x[I2];
  r.supply = qv[QSUPPLY];
  r.imbalance = qv[QSUPPLY] - (qv[QCOIL] + qv[QRING] + qv[QFRICTION] + impact + kinetic +
                               mass * g * x[Z] + magnetic);  // all start at 0
  CVodeFree(&mem);
  if (nls) SUNNonlinSolFree(nls);
  if (ls) SUNLinSolFree(ls);
  if (A) SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(q);
  SUNContext_Free(&ctx);
  return r;
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--method") o.method = v;
    else if (a == "--out") o.out = v;
    else if (a == "--format") o.format = v;
    else if (a == "--duration") o.duration = std::stod(v);
    else if (a == "--rate") o.rate = std::stod(v);
    else if (a == "--rtol") o.rtol = std::stod(v);
    else if (a == "--atol") o.atol = std::stod(v);
    else if (a == "--repeats") o.repeats = std::stoi(v);
    else throw std::invalid_argument("unknown option " + a);
  }
  if (o.method != "adams" && o.method != "bdf") throw std::invalid_argument("--method adams|bdf");
  if (o.format != "shortest" && o.format != "printf") throw std::invalid_argument("--format shortest|printf");
  if (!(o.duration > 0.0 && o.rate > 0.0 && o.rtol > 0.0 && o.atol > 0.0))
    throw std::invalid_argument("--duration, --rate, --rtol and --atol must be > 0");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = Parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cvodes_peer: %s\n", e.what());
    return 2;
  }
  try {
    const char* p = o.method.c_str();
    if (o.method == "bdf") CheckJacobian();
    if (o.repeats > 0) {  // the integration alone: samples in memory, no file
      double best = 1e30;
      for (int k = 0; k < o.repeats; ++k) {
        CsvOut none(nullptr, true);
        const auto t0 = std::chrono::steady_clock::now();
        const Result r = Simulate(o, none, true);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        if (r.rows == 0) return 3;
      }
      std::printf("peer_%s_integration_seconds %.6f\n", p, best);
    }
    FILE* file = nullptr;
    if (!o.out.empty() && !(file = std::fopen(o.out.c_str(), "w")))
      throw std::runtime_error(o.out + ": cannot open for writing");
    CsvOut csv(file, o.format == "shortest");
    if (file) std::fputs("t,v,i1,i2,z,zdot\n", file);
    const Result r = Simulate(o, csv, false);
    csv.Flush();
    if (file && std::fclose(file) != 0) throw std::runtime_error(o.out + ": write failed");
    std::printf("peer_%s_steps %ld\npeer_%s_rhs %ld\npeer_%s_rows %ld\npeer_%s_liftoff %.12f\n", p, r.steps, p,
                r.rhs, p, r.rows, p, r.liftoff);
    std::printf("peer_%s_peak_height %.13f\npeer_%s_mean_height %.13f\n", p, r.peak, p, r.mean_height);
    std::printf("peer_%s_energy_supply %.9f\npeer_%s_energy_imbalance %.3e\n", p, r.supply, p, r.imbalance);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cvodes_peer: %s\n", e.what());
    return 1;
  }
  return 0;
}
