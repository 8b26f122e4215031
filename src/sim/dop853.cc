#include "sim/dop853.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/errors.h"

namespace maglev {
namespace {

// The coefficients of DOP853 (Hairer, Nørsett & Wanner, Solving ODEs I, §II.5, and the dop853
// code), with the decimal digits as printed in Debian SciPy's dop853_coefficients.py. Stages
// 0–11 are the method, stage 12 is f at the new point (FSAL), stages 13–15 serve only the
// continuous extension.
constexpr double kC[16] = {0.0, 0.526001519587677318785587544488e-01, 0.789002279381515978178381316732e-01, 0.118350341907227396726757197510, 0.281649658092772603273242802490, 0.333333333333333333333333333333, 0.25, 0.307692307692307692307692307692, 0.651282051282051282051282051282, 0.6, 0.857142857142857142857142857142, 1.0, 1.0, 0.1, 0.2, 0.777777777777777777777777777778};
// Row s holds a_{s,j}, j < s (zeros omitted in the source are 0 here).
constexpr double kA[16][16] = {
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {5.26001519587677318785587544488e-2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {2.95875854768068491816892993775e-2, 0, 8.87627564304205475450678981324e-2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {2.41365134159266685502369798665e-1, 0, -8.84549479328286085344864962717e-1, 9.24834003261792003115737966543e-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {3.7037037037037037037037037037e-2, 0, 0, 1.70828608729473871279604482173e-1, 1.25467687566822425016691814123e-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {3.7109375e-2, 0, 0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {3.70920001185047927108779319836e-2, 0, 0, 1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {6.24110958716075717114429577812e-1, 0, 0, -3.36089262944694129406857109825, -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1, 0, 0, 0, 0, 0, 0, 0, 0},
    {4.77662536438264365890433908527e-1, 0, 0, -2.48811461997166764192642586468, -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1, -2.03312017085086261358222928593e-2, 0, 0, 0, 0, 0, 0, 0},
    {-9.3714243008598732571704021658e-1, 0, 0, 5.18637242884406370830023853209, 1.09143734899672957818500254654, -8.14978701074692612513997267357, -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1, 2.49360555267965238987089396762, -3.0467644718982195003823669022, 0, 0, 0, 0, 0, 0},
    {2.27331014751653820792359768449, 0, 0, -1.05344954667372501984066689879e1, -2.00087205822486249909675718444, -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1, -2.85899827713502369474065508674, -8.87285693353062954433549289258, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1, 0, 0, 0, 0, 0},
    {5.42937341165687622380535766363e-2, 0, 0, 0, 0, 4.45031289275240888144113950566, 1.89151789931450038304281599044, -5.8012039600105847814672114227, 3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1, 2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2, 0, 0, 0, 0},
    {5.61675022830479523392909219681e-2, 0, 0, 0, 0, 0, 2.53500210216624811088794765333e-1, -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3, -8.298e-3, 0, 0, 0},
    {3.18346481635021405060768473261e-2, 0, 0, 0, 0, 2.83009096723667755288322961402e-2, 5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0, 0, -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4, -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1, 0, 0},
    {-4.28896301583791923408573538692e-1, 0, 0, 0, 0, -4.69762141536116384314449447206, 7.68342119606259904184240953878, 4.06898981839711007970213554331, 3.56727187455281109270669543021e-1, 0, 0, 0, -1.39902416515901462129418009734e-3, 2.9475147891527723389556272149, -9.15095847217987001081870187138, 0},
};
// b_i - bhh_i with HNW's 3rd-order weights bhh (nonzero at i = 0, 8, 11).
constexpr double kBhh[12] = {0.244094488188976377952755905512, 0, 0, 0, 0, 0, 0, 0, 0.733846688281611857341361741547, 0, 0, 0.220588235294117647058823529412e-1};
constexpr double kE5[13] = {0.1312004499419488073250102996e-1, 0, 0, 0, 0, -0.1225156446376204440720569753e+1, -0.4957589496572501915214079952, 0.1664377182454986536961530415e+1, -0.3503288487499736816886487290, 0.3341791187130174790297318841, 0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1, 0};
constexpr double kD[4][16] = {
    {-0.84289382761090128651353491142e+1, 0, 0, 0, 0, 0.56671495351937776962531783590, -0.30689499459498916912797304727e+1, 0.23846676565120698287728149680e+1, 0.21170345824450282767155149946e+1, -0.87139158377797299206789907490, 0.22404374302607882758541771650e+1, 0.63157877876946881815570249290, -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e+2, -0.91946323924783554000451984436e+1, -0.44360363875948939664310572000e+1},
    {0.10427508642579134603413151009e+2, 0, 0, 0, 0, 0.24228349177525818288430175319e+3, 0.16520045171727028198505394887e+3, -0.37454675472269020279518312152e+3, -0.22113666853125306036270938578e+2, 0.77334326684722638389603898808e+1, -0.30674084731089398182061213626e+2, -0.93321305264302278729567221706e+1, 0.15697238121770843886131091075e+2, -0.31139403219565177677282850411e+2, -0.93529243588444783865713862664e+1, 0.35816841486394083752465898540e+2},
    {0.19985053242002433820987653617e+2, 0, 0, 0, 0, -0.38703730874935176555105901742e+3, -0.18917813819516756882830838328e+3, 0.52780815920542364900561016686e+3, -0.11573902539959630126141871134e+2, 0.68812326946963000169666922661e+1, -0.10006050966910838403183860980e+1, 0.77771377980534432092869265740, -0.27782057523535084065932004339e+1, -0.60196695231264120758267380846e+2, 0.84320405506677161018159903784e+2, 0.11992291136182789328035130030e+2},
    {-0.25693933462703749003312586129e+2, 0, 0, 0, 0, -0.15418974869023643374053993627e+3, -0.23152937917604549567536039109e+3, 0.35763911791061412378285349910e+3, 0.93405324183624310003907691704e+2, -0.37458323136451633156875139351e+2, 0.10409964950896230045147246184e+3, 0.29840293426660503123344363579e+2, -0.43533456590011143754432175058e+2, 0.96324553959188282948394950600e+2, -0.39177261675615439165231486172e+2, -0.14972683625798562581422125276e+3},
};

constexpr int kStages = 12;        // stages of the 8th-order step
constexpr int kStagesDense = 16;   // with f(t + h) and the three extra stages of the extension
constexpr double kSafety = 0.9;    // SciPy's SAFETY
constexpr double kMinFactor = 0.2;  // SciPy's MIN_FACTOR: largest decrease of h in one rejection
constexpr double kMaxFactor = 10.0;  // SciPy's MAX_FACTOR: largest increase of h after a step
constexpr double kErrorExponent = -1.0 / 8.0;  // −1/(q+1), the error estimate being O(h^8)

// The 3rd-order error weights: b_i − bhh_i (zero where bhh_i is).
constexpr double kE3(size_t i) { return i < kStages ? kA[kStages][i] - kBhh[i] : 0.0; }

// Combinations of the stages k[0..] of one component, unrolled at compile time over the
// nonzero coefficients, summed in ascending order (as SciPy's np.dot; a zero term adds nothing).
// k[J · stride] is stage J of the component.
template <int S, size_t... J>
inline double StageDot(const double* k, size_t stride, std::index_sequence<J...>) {  // Σ a_Sj k_j
  double sum = 0.0;
  ((kA[S][J] != 0.0 ? (void)(sum += k[J * stride] * kA[S][J]) : (void)0), ...);
  return sum;
}
template <int R, size_t... J>
inline double DenseDot(const double* k, size_t stride, std::index_sequence<J...>) {  // Σ d_Rj k_j
  double sum = 0.0;
  ((kD[R][J] != 0.0 ? (void)(sum += k[J * stride] * kD[R][J]) : (void)0), ...);
  return sum;
}
template <size_t... J>
inline void ErrorDots(const double* k, size_t stride, double* e5, double* e3,
                      std::index_sequence<J...>) {
  double s5 = 0.0, s3 = 0.0;
  ((kE5[J] != 0.0 ? (void)(s5 += k[J * stride] * kE5[J]) : (void)0), ...);
  ((kE3(J) != 0.0 ? (void)(s3 += k[J * stride] * kE3(J)) : (void)0), ...);
  *e5 = s5;
  *e3 = s3;
}

}  // namespace

struct Dop853Integrator::Impl {
  Problem problem;
  OdeOptions options;
  double stop_time = INFINITY;
  size_t n = 0;  // error-controlled states
  size_t c = 0;  // states + carried components (formed at every stage)
  size_t m = 0;  // states + carried + quadratures
  std::vector<double> atol;

  // The current step [t_old, t]: y_old, y and f(t, y), f_old = f(t_old, y_old). K holds the
  // stages, K[s·m + i] = k_s[i]; every combination of stages is summed in the order of SciPy's
  // np.dot and then scaled by h.
  bool initialised = false;
  bool have_step = false;    // [t_old, t] is a step whose end has not been passed yet
  bool dense_ready = false;  // F holds this step's continuous extension of the states
  bool dense_quadratures_ready = false;  // ... and of the quadratures
  double t_old = 0.0, t = 0.0, h_abs = 0.0, last_h = 0.0;
  double t_reached = 0.0;    // the time AdvanceTo last delivered
  std::vector<double> y_old, y, f, f_old, y_stage, K, F, out;

  // Events: g at the point up to which the current step was searched (t_lo), and at t.
  double t_lo = 0.0;
  std::vector<double> g_lo, g_new, g_trial;
  bool no_crossing = false;  // no g crosses between g_lo and g_new (checked once per bracket)

  std::vector<double> step_times;
  bool record_steps = false;
  OdeStatistics stats;

  double* Stage(int s) { return K.data() + static_cast<size_t>(s) * m; }

  void Eval(double time, const double* state, double* derivative) {
    problem.rhs(time, state, derivative);
    ++stats.rhs_evaluations;
  }
  void EvalStage(int s, double time, const double* state) { Eval(time, state, Stage(s)); }
  void Roots(const double* state, double time, double* g) {
    problem.roots(time, state, g);
    ++stats.root_evaluations;
  }

  // RMS norm of v / (atol + rtol |y|) over the error-controlled states.
  double ScaledNorm(const double* v, const double* state) const {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double r = v[i] / (atol[i] + options.rtol * std::fabs(state[i]));
      sum += r * r;
    }
    return std::sqrt(sum / static_cast<double>(n));
  }

  // SciPy's select_initial_step (HNW §II.4, "starting step size"), error order 7.
  double InitialStep() {
    const double d0 = ScaledNorm(y.data(), y.data());
    const double d1 = ScaledNorm(f.data(), y.data());
    const double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    for (size_t i = 0; i < m; ++i) y_stage[i] = y[i] + h0 * f[i];
    double* f1 = Stage(1);  // scratch
    Eval(t + h0, y_stage.data(), f1);
    for (size_t i = 0; i < m; ++i) f1[i] -= f[i];
    const double d2 = ScaledNorm(f1, y.data()) / h0;
    const double h1 = (d1 <= 1e-15 && d2 <= 1e-15) ? std::max(1e-6, h0 * 1e-3)
                                                   : std::pow(0.01 / std::max(d1, d2), 1.0 / 8.0);
    return std::min(100.0 * h0, h1);
  }

  // y_stage = base + (Σ_{j<S} a_Sj k_j) h from the step start `base`, for the first `count`
  // components: the states and carried components for an inner stage (the right-hand side
  // does not read the quadratures), all of them for the solution at the step's end.
  template <int S>
  void StageStateFor(double h, const double* base, size_t count) {
    for (size_t i = 0; i < count; ++i)
      y_stage[i] = base[i] + StageDot<S>(K.data() + i, m, std::make_index_sequence<S>()) * h;
  }
  void StageState(int s, double h, const double* base) { StageState(s, h, base, c); }
  void StageState(int s, double h, const double* base, size_t count) {
    switch (s) {
      case 1: return StageStateFor<1>(h, base, count);
      case 2: return StageStateFor<2>(h, base, count);
      case 3: return StageStateFor<3>(h, base, count);
      case 4: return StageStateFor<4>(h, base, count);
      case 5: return StageStateFor<5>(h, base, count);
      case 6: return StageStateFor<6>(h, base, count);
      case 7: return StageStateFor<7>(h, base, count);
      case 8: return StageStateFor<8>(h, base, count);
      case 9: return StageStateFor<9>(h, base, count);
      case 10: return StageStateFor<10>(h, base, count);
      case 11: return StageStateFor<11>(h, base, count);
      case 12: return StageStateFor<12>(h, base, count);
      case 13: return StageStateFor<13>(h, base, count);
      case 14: return StageStateFor<14>(h, base, count);
      case 15: return StageStateFor<15>(h, base, count);
      default: throw std::logic_error("DOP853: no stage " + std::to_string(s));
    }
  }

  [[noreturn]] void Fail(const std::string& why) const {
    std::ostringstream os;
    os.precision(12);
    os << "DOP853 failed at t = " << t << " s: " << why;
    throw SolverError(os.str());
  }

  // One accepted step from (t, y, f); on return [t_old, t] is the new step.
  void TakeStep() {
    const double min_step = 10.0 * std::fabs(std::nextafter(t, INFINITY) - t);
    if (options.max_step > 0.0) h_abs = std::min(h_abs, options.max_step);
    h_abs = std::max(h_abs, min_step);
    std::copy(f.begin(), f.end(), Stage(0));
    bool rejected = false;
    double* y_new = out.data();
    for (;;) {
      if (h_abs < min_step) Fail("step size below the spacing of floating-point times");
      double t_new = t + h_abs;
      if (t_new > stop_time) t_new = stop_time;
      const double h = t_new - t;
      h_abs = std::fabs(h);
      for (int s = 1; s < kStages; ++s) {
        StageState(s, h, y.data());
        EvalStage(s, t + kC[s] * h, y_stage.data());
      }
      StageState(kStages, h, y.data(), m);  // row 12 of A is b: the 8th-order solution
      std::copy(y_stage.begin(), y_stage.end(), y_new);
      EvalStage(kStages, t_new, y_new);
      // Blended error estimate over the controlled states (HNW's dop853, SciPy identical).
      double e5 = 0.0, e3 = 0.0;
      for (size_t i = 0; i < n; ++i) {
        double s5 = 0.0, s3 = 0.0;
        ErrorDots(K.data() + i, m, &s5, &s3, std::make_index_sequence<kStages + 1>());
        const double scale = atol[i] + options.rtol * std::max(std::fabs(y[i]), std::fabs(y_new[i]));
        e5 += (s5 / scale) * (s5 / scale);
        e3 += (s3 / scale) * (s3 / scale);
      }
      double err = 0.0;
      if (e5 != 0.0 || e3 != 0.0)
        err = h_abs * e5 / std::sqrt((e5 + 0.01 * e3) * static_cast<double>(n));
      if (err < 1.0) {
        double factor = err == 0.0 ? kMaxFactor
                                   : std::min(kMaxFactor, kSafety * std::pow(err, kErrorExponent));
        if (rejected) factor = std::min(1.0, factor);
        last_h = h;
        h_abs *= factor;
        t_old = t;
        t = t_new;
        y_old.swap(y);
        std::copy(y_new, y_new + m, y.begin());
        f_old.swap(f);
        std::copy(Stage(kStages), Stage(kStages) + m, f.begin());
        ++stats.steps;
        if (record_steps) step_times.push_back(t);
        dense_ready = dense_quadratures_ready = false;
        have_step = true;
        return;
      }
      // Rejected (a non-finite estimate counts as the largest decrease).
      ++stats.error_test_failures;
      const double factor = std::isfinite(err) ? kSafety * std::pow(err, kErrorExponent) : 0.0;
      h_abs *= std::max(kMinFactor, factor);
      rejected = true;
    }
  }

  // The 7th-order continuous extension of the current step (HNW's contd8), computed once:
  // the states and carried components at the first interpolation, the quadratures only when
  // they are asked for (their rows need no further stages).
  void Dense(bool with_quadratures) {
    const double h = t - t_old;
    if (!dense_ready) {
      for (int s = kStages + 1; s < kStagesDense; ++s) {
        StageState(s, h, y_old.data());
        EvalStage(s, t_old + kC[s] * h, y_stage.data());
      }
      DenseRows(h, 0, c);
      dense_ready = true;
    }
    if (with_quadratures && !dense_quadratures_ready) {
      DenseRows(h, c, m);
      dense_quadratures_ready = true;
    }
  }
  // Rows F_0..F_6 of components [begin, end).
  void DenseRows(double h, size_t begin, size_t end) {
    double* F0 = F.data();
    for (size_t i = begin; i < end; ++i) {
      const double dy = y[i] - y_old[i];
      F0[i] = dy;
      F0[m + i] = h * f_old[i] - dy;
      F0[2 * m + i] = 2.0 * dy - h * (f[i] + f_old[i]);
    }
    for (size_t i = begin; i < end; ++i) {
      const double* k = K.data() + i;
      const auto all = std::make_index_sequence<kStagesDense>();
      F0[3 * m + i] = h * DenseDot<0>(k, m, all);
      F0[4 * m + i] = h * DenseDot<1>(k, m, all);
      F0[5 * m + i] = h * DenseDot<2>(k, m, all);
      F0[6 * m + i] = h * DenseDot<3>(k, m, all);
    }
  }

  // Components [begin, end) of the solution at `time` in [t_old, t] into out[0, end - begin).
  void InterpolateRange(double time, size_t begin, size_t end, double* out_values) {
    if (time == t) {
      std::copy(y.begin() + static_cast<std::ptrdiff_t>(begin), y.begin() + static_cast<std::ptrdiff_t>(end),
                out_values);
      return;
    }
    Dense(end > c);
    const double s = (time - t_old) / (t - t_old), s1 = 1.0 - s;
    const double* Fp = F.data();
    for (size_t i = begin; i < end; ++i) {
      // y_old + s (F0 + s1 (F1 + s (F2 + s1 (F3 + s (F4 + s1 (F5 + s F6))))))
      double v = Fp[5 * m + i] + s * Fp[6 * m + i];
      v = Fp[4 * m + i] + s1 * v;
      v = Fp[3 * m + i] + s * v;
      v = Fp[2 * m + i] + s1 * v;
      v = Fp[m + i] + s * v;
      v = Fp[i] + s1 * v;
      out_values[i - begin] = y_old[i] + s * v;
    }
  }
  // The first `count_x` components (the states, or the states and the carried ones) into x,
  // the quadratures into q if not null.
  void Interpolate(double time, double* x, double* q, size_t count_x) {
    InterpolateRange(time, 0, count_x, x);
    if (q) InterpolateRange(time, c, m, q);
  }

  int Direction(size_t k) const {
    return problem.root_directions.empty() ? 0 : problem.root_directions[k];
  }
  // Has g_k crossed from its value `from` at the bracket start (in the allowed direction)?
  bool Crossed(size_t k, double from, double g) const {
    if (from == 0.0) return false;  // a root at the start is not an event (it must leave 0 first)
    const int dir = Direction(k);
    if (from > 0.0) return dir <= 0 && g <= 0.0;
    return dir >= 0 && g >= 0.0;
  }

  // Earliest event in (t_lo, t]: its time (on the crossed side of a bracket no wider than
  // kRootTolerance) in *t_event and the events crossed there in `fired`; false if none.
  bool LocateEvent(double* t_event, std::vector<int>* fired) {
    if (no_crossing) return false;
    const size_t nr = problem.num_roots;
    double best = INFINITY;
    size_t first = nr;
    for (size_t k = 0; k < nr; ++k) {
      if (!Crossed(k, g_lo[k], g_new[k])) continue;
      // Illinois (modified regula falsi) on g_k along the dense output.
      double a = t_lo, b = t, ga = g_lo[k], gb = g_new[k];
      int retained = 0;  // +1: a kept last time, −1: b kept
      for (int it = 0; it < 200 && b - a > kRootTolerance; ++it) {
        double tc = b - gb * (b - a) / (gb - ga);
        if (!(tc > a && tc < b)) tc = 0.5 * (a + b);
        Interpolate(tc, out.data(), nullptr, n);  // the event functions read the states only
        Roots(out.data(), tc, g_trial.data());
        const double gc = g_trial[k];
        if (Crossed(k, g_lo[k], gc)) {
          b = tc;
          gb = gc;
          if (retained == 1) ga *= 0.5;
          retained = 1;
        } else {
          a = tc;
          ga = gc;
          if (retained == -1) gb *= 0.5;
          retained = -1;
        }
      }
      if (b < best) {
        best = b;
        first = k;
      }
    }
    if (first == nr) {
      no_crossing = true;  // until g_lo or g_new changes
      return false;
    }
    *t_event = best;
    Interpolate(best, out.data(), nullptr, n);
    Roots(out.data(), best, g_trial.data());
    fired->assign(nr, 0);
    for (size_t k = 0; k < nr; ++k)
      if (k == first || Crossed(k, g_lo[k], g_trial[k])) (*fired)[k] = g_lo[k] > 0.0 ? -1 : 1;
    return true;
  }
};

Dop853Integrator::Dop853Integrator(Problem problem, const OdeOptions& options, double stop_time)
    : impl_(std::make_unique<Impl>()) {
  const size_t n = problem.num_states;
  if (n == 0) throw std::logic_error("Dop853Integrator: no states");
  if (const std::string why = options.Validate(n); !why.empty()) throw InputError(why);
  if (problem.num_roots > 0 && !problem.roots)
    throw std::logic_error("Dop853Integrator: num_roots without a roots function");
  if (!problem.root_directions.empty() && problem.root_directions.size() != problem.num_roots)
    throw std::logic_error("Dop853Integrator: one root direction per root");
  Impl& d = *impl_;
  d.problem = std::move(problem);
  d.options = options;
  d.stop_time = stop_time;
  d.n = n;
  d.c = n + d.problem.num_carried;
  d.m = d.c + d.problem.num_quadratures;
  d.atol.resize(n);
  for (size_t i = 0; i < n; ++i) d.atol[i] = options.atol.size() == 1 ? options.atol[0] : options.atol[i];
  for (auto* v : {&d.y_old, &d.y, &d.f, &d.f_old, &d.y_stage, &d.out}) v->assign(d.m, 0.0);
  d.K.assign(static_cast<size_t>(kStagesDense) * d.m, 0.0);
  d.F.assign(7 * d.m, 0.0);
  d.g_lo.assign(d.problem.num_roots, 0.0);
  d.g_new = d.g_lo;
  d.g_trial = d.g_lo;
}

Dop853Integrator::~Dop853Integrator() = default;

void Dop853Integrator::Reset(double t0, const double* x0, const double* q0) {
  Impl& d = *impl_;
  if (d.initialised) ++d.stats.restarts;
  if (t0 > d.stop_time) throw std::logic_error("Dop853Integrator::Reset after the stop time");
  std::copy(x0, x0 + d.c, d.y.begin());
  for (size_t i = d.c; i < d.m; ++i) d.y[i] = q0 ? q0[i - d.c] : 0.0;
  d.t = d.t_old = d.t_lo = t0;
  d.Eval(t0, d.y.data(), d.f.data());
  d.h_abs = d.options.initial_step > 0.0 ? d.options.initial_step : d.InitialStep();
  if (d.problem.num_roots > 0) d.Roots(d.y.data(), t0, d.g_lo.data());
  d.have_step = false;
  d.dense_ready = d.dense_quadratures_ready = false;
  d.no_crossing = false;
  d.t_reached = t0;
  d.step_times.clear();
  d.initialised = true;
}

bool Dop853Integrator::AdvanceTo(double tout, double* t, double* x, double* q,
                                 std::vector<int>* fired) {
  Impl& d = *impl_;
  if (!d.initialised) throw std::logic_error("Dop853Integrator::AdvanceTo before Reset");
  if (tout > d.stop_time) throw std::logic_error("Dop853Integrator: tout beyond the stop time");
  std::vector<int> fired_local;
  std::vector<int>* events = fired ? fired : &fired_local;
  auto deliver = [&](double time) {
    *t = d.t_reached = time;
    d.Interpolate(time, x, q, d.c);
  };
  long steps = 0;
  for (;;) {
    if (!d.have_step) {
      if (d.t >= d.stop_time) d.Fail("cannot step past the stop time");
      if (++steps > d.options.max_steps_between_outputs) {
        d.Fail("more than " + std::to_string(d.options.max_steps_between_outputs) +
               " steps before the next output");
      }
      d.TakeStep();
      if (d.problem.num_roots > 0) d.Roots(d.y.data(), d.t, d.g_new.data());
      d.no_crossing = false;
    }
    double t_event = 0.0;
    if (d.problem.num_roots > 0 && d.LocateEvent(&t_event, events) && t_event <= tout) {
      deliver(t_event);
      // Continue the search after the event, from the crossed side.
      d.t_lo = t_event;
      std::copy(d.g_trial.begin(), d.g_trial.end(), d.g_lo.begin());
      d.no_crossing = false;
      return false;
    }
    if (tout <= d.t) {
      deliver(tout);
      return true;
    }
    d.t_lo = d.t;
    std::copy(d.g_new.begin(), d.g_new.end(), d.g_lo.begin());
    d.have_step = false;
  }
}

void Dop853Integrator::Quadratures(double* q) {
  Impl& d = *impl_;
  if (!d.initialised) throw std::logic_error("Dop853Integrator::Quadratures before Reset");
  d.InterpolateRange(d.t_reached, d.c, d.m, q);
}

OdeStatistics Dop853Integrator::Statistics() const {
  OdeStatistics s = impl_->stats;
  s.last_order = 8;
  s.last_step = impl_->last_h;
  return s;
}

void Dop853Integrator::RecordSteps(bool on) { impl_->record_steps = on; }
const std::vector<double>& Dop853Integrator::StepTimes() const { return impl_->step_times; }

}  // namespace maglev
