#include "inductance/geometry_curve.h"

#include <algorithm>
#include <array>
#include <boost/math/special_functions/chebyshev.hpp>
#include <cmath>
#include <complex>
#include <map>
#include <sstream>

#include "common/errors.h"
#include "common/progress.h"
#include "inductance/chebyshev_fourier.h"
#include "inductance/gauss_kronrod_panel.h"
#include "inductance/spectral_table.h"
#include "inductance/spectrum.h"

namespace maglev {
namespace {

constexpr double kMu0 = 4e-7 * M_PI;  // H/m
// Components of the k integrand: M_air remainder, Re M_core, Im M_core, and their z slopes.
constexpr size_t kDim = 6;
using Vec = std::array<double, kDim>;

double Sinc(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

struct Panel {
  double priority;
  double lo, hi;
  detail::PanelResult<kDim> r;
  bool operator<(const Panel& o) const { return priority < o.priority; }
};

// Everything that does not depend on z: the spectrum table and the error bounds that come
// from it (interpolation, truncation at k_hi).
// A table panel above k_split, re-expanded for the Filon rule: Chebyshev coefficients of
// G = (table value)/k^2 and of k G, per component.
struct FilonPanel {
  double lo, hi;
  std::array<std::vector<double>, SpectralTable::kComponents> g, kg;
};

struct Setup {
  const CoilRingSpectrum& spectrum;
  const SpectralTable& table;
  double prefactor;  // 2 mu0 N_a N_b / (h_a h_b), H/m^5
  double wa, wb;
  double interp_error_M, interp_error_dM;  // bounds on the k integral (before the prefactor)
  double tail_M, tail_dM;
  double k_split;  // below: S(k) cos(kd) form, adaptive; above: four cosines, Filon panels
  std::vector<FilonPanel> filon;
};

// Chebyshev coefficients (Lobatto interpolation, degree n) of f on [lo, hi], in Boost's
// convention f = c_0/2 + sum_{m>=1} c_m T_m (chebyshev_clenshaw_recurrence).
template <class F>
std::vector<double> Chebyshev(double lo, double hi, int n, const F& f) {
  std::vector<double> v(static_cast<size_t>(n + 1)), c(static_cast<size_t>(n + 1));
  for (int j = 0; j <= n; ++j) v[j] = f(0.5 * (lo + hi) + 0.5 * (hi - lo) * std::cos(M_PI * j / n));
  for (int m = 0; m <= n; ++m) {
    double sum = 0.0;
    for (int j = 0; j <= n; ++j) sum += (j == 0 || j == n ? 0.5 : 1.0) * std::cos(M_PI * m * j / n) * v[j];
    c[m] = (m == n ? 1.0 : 2.0) / n * sum;
  }
  return c;
}

FilonPanel MakeFilonPanel(const SpectralTable& table, double lo, double hi) {
  FilonPanel p{lo, hi, {}, {}};
  const int n = 32;
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  for (int c = 0; c < SpectralTable::kComponents; ++c) {
    p.g[c] = Chebyshev(lo, hi, n, [&](double k) { return table(k)[c] / (k * k); });
    // k G = (mid + half t) G: t T_m = (T_{m+1} + T_{|m-1|}) / 2, on the coefficients a_m of
    // G = sum a_m T_m (a_0 = c_0/2); kg is stored in the c_0/2 convention again.
    p.kg[c].assign(static_cast<size_t>(n + 2), 0.0);
    for (int m = 0; m <= n; ++m) {
      const double a = m == 0 ? 0.5 * p.g[c][0] : p.g[c][m];
      p.kg[c][m] += mid * a;
      p.kg[c][m + 1] += 0.5 * half * a;
      p.kg[c][m == 0 ? 1 : m - 1] += 0.5 * half * a;
    }
    p.kg[c][0] *= 2.0;
  }
  return p;
}

// Adds sigma * int G cos(k s) and sigma * d/ds of it (= -sigma int k G sin(k s)) over the
// panel to value[0..2] and value[3..5]; errors of the direct fallback to error[].
void FilonTerm(const FilonPanel& p, double s, double sigma, Vec& value, Vec& error,
               std::vector<std::complex<double>>& mu, int& evaluations) {
  const double a = std::abs(s), sign = s < 0 ? -1.0 : 1.0;
  const double mid = 0.5 * (p.lo + p.hi), half = 0.5 * (p.hi - p.lo);
  const int count = static_cast<int>(p.kg[0].size());
  const double omega = half * a;
  if (omega >= 1.2 * count) {
    detail::ChebyshevFourierMoments(omega, count, &mu);
    const std::complex<double> phase = half * std::polar(1.0, mid * a);
    for (int c = 0; c < SpectralTable::kComponents; ++c) {
      // sum a_m mu_m with a_0 = c_0/2.
      std::complex<double> j0 = 0.5 * p.g[c][0] * mu[0], j1 = 0.5 * p.kg[c][0] * mu[0];
      for (size_t m = 1; m < p.g[c].size(); ++m) j0 += p.g[c][m] * mu[m];
      for (size_t m = 1; m < p.kg[c].size(); ++m) j1 += p.kg[c][m] * mu[m];
      value[c] += sigma * (phase * j0).real();
      value[3 + c] -= sigma * sign * (phase * j1).imag();
    }
    return;
  }
  // Few oscillations: Gauss–Kronrod on sub-panels of at most ~8 radians each.
  const int pieces = std::max(1, static_cast<int>(std::ceil(omega / 8.0)));
  auto f = [&](double k, Vec& out) {
    ++evaluations;
    const double t = (k - mid) / half;
    const double cs = std::cos(k * s), sn = -k * std::sin(k * s);
    for (int c = 0; c < SpectralTable::kComponents; ++c) {
      const double g = boost::math::chebyshev_clenshaw_recurrence(p.g[c].data(), p.g[c].size(), t);
      out[c] = sigma * g * cs;
      out[3 + c] = sigma * g * sn;
    }
  };
  const double w = (p.hi - p.lo) / pieces;
  for (int i = 0; i < pieces; ++i) {
    const auto r = detail::GaussKronrod31<kDim>(f, p.lo + i * w, p.lo + (i + 1) * w);
    for (size_t c = 0; c < kDim; ++c) value[c] += r.value[c], error[c] += r.error[c];
  }
}

// S(k) times the table values at the 31 Kronrod nodes of every panel met below k_split,
// shared by all z: the panels are dyadic refinements of the same breaks, so different z
// reuse most of them, and only cos(kd), sin(kd) remain per z.
class NodeCache {
 public:
  using Nodes = std::array<SpectralTable::Values, 31>;
  NodeCache(const SpectralTable& table, double wa, double wb) : table_(table), wa_(wa), wb_(wb) {}
  const Nodes& Get(double lo, double hi) {
    auto [it, inserted] = cache_.try_emplace({lo, hi});
    if (inserted) {
      const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
      for (size_t j = 0; j < 31; ++j) {
        const double k = mid + half * KronrodNode(j);
        const double S = Sinc(0.5 * k * wa_) * Sinc(0.5 * k * wb_);
        it->second[j] = table_(k);
        for (double& v : it->second[j]) v *= S;
      }
    }
    return it->second;
  }
  // Node j of the 31-point rule on [-1, 1], ascending.
  static double KronrodNode(size_t j) {
    static const auto& x = boost::math::quadrature::gauss_kronrod<double, 31>::abscissa();
    return j < 15 ? -x[15 - j] : x[j - 15];
  }

 private:
  const SpectralTable& table_;
  double wa_, wb_;
  std::map<std::pair<double, double>, Nodes> cache_;
};

// The 31-point Gauss–Kronrod panel of the S(k) cos(kd) form, from cached table values.
detail::PanelResult<kDim> LowPanel(NodeCache& cache, double lo, double hi, double d, int& evaluations) {
  using Kronrod = boost::math::quadrature::gauss_kronrod<double, 31>;
  using Gauss = boost::math::quadrature::gauss<double, 15>;
  static const auto& wk = Kronrod::weights();
  static const auto& wg = Gauss::weights();
  const NodeCache::Nodes& v = cache.Get(lo, hi);
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  Vec kron{}, gauss{};
  for (size_t j = 0; j < 31; ++j) {
    const size_t i = j < 15 ? 15 - j : j - 15;  // index into the symmetric weight arrays
    const double k = mid + half * NodeCache::KronrodNode(j);
    const double c = std::cos(k * d), sn = -k * std::sin(k * d);
    const Vec f = {c * v[j][0], c * v[j][1], c * v[j][2], sn * v[j][0], sn * v[j][1], sn * v[j][2]};
    for (size_t q = 0; q < kDim; ++q) {
      kron[q] += wk[i] * f[q];
      if (i % 2 == 0) gauss[q] += wg[i / 2] * f[q];
    }
  }
  evaluations += 31;
  detail::PanelResult<kDim> r;
  for (size_t q = 0; q < kDim; ++q) {
    r.value[q] = half * kron[q];
    r.error[q] = half * std::abs(kron[q] - gauss[q]);
  }
  return r;
}

struct PointResult {
  double M_air, M_core, M_core_imag, dM_air, dM_core, rel_error;
  int evaluations;
};

PointResult Integrate(const Setup& s, NodeCache& cache, double z, const GeometryCurveOptions& options) {
  const double d = z + 0.5 * (s.wa + s.wb);  // centre-to-centre distance
  int evaluations = 0;
  auto panel = [&](double lo, double hi) { return LowPanel(cache, lo, hi, d, evaluations); };

  // Analytic part: the large-k model of W, transformed exactly (sum over the four distances
  // s_i of the box-box convolution with signs sigma_i, divided by w_a w_b).
  const double s_i[4] = {z + s.wa, z + s.wb, z, z + s.wa + s.wb};
  const double sign[4] = {1.0, 1.0, -1.0, -1.0};
  double model = 0.0, model_slope = 0.0;
  for (int i = 0; i < 4; ++i) {
    model += sign[i] * s.spectrum.ModelTransform(s_i[i]);
    model_slope += sign[i] * s.spectrum.ModelTransformSlope(s_i[i]);
  }
  model /= s.wa * s.wb;
  model_slope /= s.wa * s.wb;

  // Above k_split: S(k) cos(kd) = sum_i sigma_i cos(k s_i) / (w_a w_b k^2), each cosine by
  // the Filon rule on the table's panels (exact for the interpolant, any number of periods).
  Vec high{}, high_error{};
  std::vector<std::complex<double>> mu;
  for (const FilonPanel& p : s.filon) {
    for (int i = 0; i < 4; ++i) FilonTerm(p, s_i[i], sign[i], high, high_error, mu, evaluations);
  }
  for (size_t c = 0; c < kDim; ++c) {
    high[c] /= s.wa * s.wb;
    high_error[c] /= s.wa * s.wb;
  }

  std::vector<double> breaks = {0.0};
  for (double b : s.table.Breaks()) {
    if (b <= s.k_split) breaks.push_back(b);
  }
  std::vector<Panel> heap;
  Vec total{}, error{};
  for (size_t i = 0; i + 1 < breaks.size(); ++i) {
    Panel p{0.0, breaks[i], breaks[i + 1], panel(breaks[i], breaks[i + 1])};
    for (size_t c = 0; c < kDim; ++c) total[c] += p.r.value[c], error[c] += p.r.error[c];
    heap.push_back(p);
  }
  const double max_length = s.spectrum.max_length();
  auto targets = [&]() {
    const double M = std::abs(total[0] + high[0] + model + total[1] + high[1]);
    const double dM = std::max(std::abs(total[3] + high[3] + model_slope + total[4] + high[4]), M / max_length);
    return std::pair<double, double>{0.5 * options.rel_tol * M, 0.5 * options.rel_tol * dM};
  };
  // Plain variables, not a structured binding: C++17 lets no lambda capture a binding (Clang refuses).
  double target_M = 0.0, target_dM = 0.0;
  std::tie(target_M, target_dM) = targets();
  auto priority = [&](const detail::PanelResult<kDim>& r) {
    return std::max((r.error[0] + r.error[1] + r.error[2]) / target_M,
                    (r.error[3] + r.error[4] + r.error[5]) / target_dM);
  };
  for (Panel& p : heap) p.priority = priority(p.r);
  std::make_heap(heap.begin(), heap.end());
  auto done = [&]() {
    std::tie(target_M, target_dM) = targets();
    return error[0] + error[1] + error[2] + high_error[0] + high_error[1] + high_error[2] <= target_M &&
           error[3] + error[4] + error[5] + high_error[3] + high_error[4] + high_error[5] <= target_dM;
  };
  while (!done() && static_cast<int>(heap.size()) < options.max_panels) {
    std::pop_heap(heap.begin(), heap.end());
    const Panel worst = heap.back();
    heap.pop_back();
    const double mid = 0.5 * (worst.lo + worst.hi);
    for (const auto& [lo, hi] : {std::pair{worst.lo, mid}, std::pair{mid, worst.hi}}) {
      Panel child{0.0, lo, hi, panel(lo, hi)};
      child.priority = priority(child.r);
      for (size_t c = 0; c < kDim; ++c) {
        total[c] += child.r.value[c] - 0.5 * worst.r.value[c];
        error[c] += child.r.error[c] - 0.5 * worst.r.error[c];
      }
      heap.push_back(child);
      std::push_heap(heap.begin(), heap.end());
    }
  }
  // Re-sum from the final panels (no drift from the running updates).
  total = {};
  error = {};
  for (const Panel& p : heap) {
    for (size_t c = 0; c < kDim; ++c) total[c] += p.r.value[c], error[c] += p.r.error[c];
  }
  for (size_t c = 0; c < kDim; ++c) total[c] += high[c], error[c] += high_error[c];

  PointResult out{};
  const double C = s.prefactor;
  out.M_air = C * (total[0] + model);
  out.M_core = C * total[1];
  out.M_core_imag = C * total[2];
  out.dM_air = C * (total[3] + model_slope);
  out.dM_core = C * total[4];
  const double err_M = C * (error[0] + error[1] + s.interp_error_M + s.tail_M);
  const double err_dM = C * (error[3] + error[4] + s.interp_error_dM + s.tail_dM);
  const double M = std::abs(out.M_air + out.M_core);
  const double dM = std::max(std::abs(out.dM_air + out.dM_core), M / max_length);
  out.rel_error = std::max(err_M / M, err_dM / dM);
  out.evaluations = evaluations;
  return out;
}

std::string Format(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

GeometryCurve ComputeGeometryCurve(const CoilRingGeometry& geometry, const std::vector<double>& z,
                                   const GeometryCurveOptions& options) {
  const std::string where = geometry.source.empty() ? "geometry" : geometry.source;
  ValidateGeometry(geometry, where);
  for (double zi : z) {
    if (!std::isfinite(zi)) throw InputError(where + ": z must be finite");
    if (CrossSectionsIntersect(geometry, zi)) {
      throw InputError(where + ": at z = " + Format(zi) +
                       " m the ring cross-section intersects the coil (z is the gap between the "
                       "coil's top face and the ring's bottom face; the coil occupies [-w_a, 0])");
    }
  }

  const CoilRingSpectrum spectrum(geometry);
  // k range: far below the largest extent (and below the core's flux-spreading wavenumber
  // ~ 1/(R sqrt(mu_r ln mu_r))), far above the smallest feature.
  double k_lo = 1e-7 / spectrum.max_length();
  if (geometry.core && geometry.core->mu_r > 1.0) {
    const double mu = geometry.core->mu_r;
    k_lo = std::min(k_lo, 1e-4 / (geometry.core->R * std::sqrt(mu * (1.0 + std::log(mu)))));
  }
  const double k_hi = 1e4 / spectrum.min_length();
  const SpectralTable table(spectrum, k_lo, k_hi, SpectralTable::Options{});

  const double wa = geometry.coil.w, wb = geometry.ring.w;
  // z-independent error bounds: interpolation error times the kernel's L1 norm per panel
  // (|S| <= min(1, 4/(k^2 w_a w_b))), and the truncation at k_hi assuming the remainder
  // decays at least like k^-4 beyond it (it does: the k^-2, k^-3 terms are in the model).
  double interp_M = 0.0, interp_dM = 0.0;
  const std::vector<double> breaks = table.Breaks();
  for (size_t i = 0; i + 1 < breaks.size(); ++i) {
    const SpectralTable::Values e = table.ErrorAt(0.5 * (breaks[i] + breaks[i + 1]));
    const double bound = std::min(1.0, 4.0 / (breaks[i] * breaks[i] * wa * wb));
    const double w = breaks[i + 1] - breaks[i];
    interp_M += (e[0] + e[1]) * w * bound;
    interp_dM += (e[0] + e[1]) * w * bound * breaks[i + 1];
  }
  const SpectralTable::Values at_hi = table(k_hi), at_lo = table(k_lo), at_2lo = table(2.0 * k_lo);
  const double v_hi = std::abs(at_hi[0]) + std::abs(at_hi[1]);
  // Below k_lo the table is held constant: bound that by the change over one octave.
  const double flat = k_lo * (std::abs(at_2lo[0] - at_lo[0]) + std::abs(at_2lo[1] - at_lo[1]));
  Setup setup{spectrum, table, 2.0 * kMu0 * geometry.coil.N * geometry.ring.N / (geometry.coil.h * geometry.ring.h),
              wa, wb, interp_M + flat, interp_dM + flat * k_lo,
              0.8 * v_hi / (wa * wb * k_hi), v_hi / (wa * wb), k_hi, {}};
  // The four-cosine split cancels for k w << 1 (its terms are ~1/(k^2 w_a w_b) each): keep
  // the S(k) cos(kd) form up to the first table break above 8/min(w_a, w_b).
  for (double b : breaks) {
    if (b >= 8.0 / std::min(wa, wb)) {
      setup.k_split = b;
      break;
    }
  }
  for (const SpectralTable::Panel& p : table.panels()) {
    if (p.lo >= setup.k_split) setup.filon.push_back(MakeFilonPanel(table, p.lo, p.hi));
  }

  GeometryCurve curve;
  curve.z = z;
  curve.lossy_core = geometry.core && geometry.core->lossy();
  curve.spectrum_evaluations = table.evaluations();
  NodeCache cache(table, wa, wb);
  Progress progress("inductance", options.progress);
  curve.max_rel_error = 0.0;
  for (size_t i = 0; i < z.size(); ++i) {
    const PointResult p = Integrate(setup, cache, z[i], options);
    if (!(std::isfinite(p.M_air) && std::isfinite(p.M_core) && std::isfinite(p.dM_air) &&
          std::isfinite(p.dM_core) && std::isfinite(p.M_core_imag))) {
      throw SolverError(where + ": non-finite mutual inductance at z = " + Format(z[i]) + " m");
    }
    curve.M_air.push_back(p.M_air);
    curve.M_core.push_back(p.M_core);
    curve.M_core_imag.push_back(p.M_core_imag);
    curve.M.push_back(p.M_air + p.M_core);
    curve.dM_air_dz.push_back(p.dM_air);
    curve.dM_core_dz.push_back(p.dM_core);
    curve.dM_dz.push_back(p.dM_air + p.dM_core);
    curve.rel_error.push_back(p.rel_error);
    curve.max_rel_error = std::max(curve.max_rel_error, p.rel_error);
    curve.integrand_evaluations += p.evaluations;
    progress.Update(static_cast<double>(i + 1) / static_cast<double>(z.size()),
                    "z = " + Format(z[i]) + " m");
  }
  progress.Finish();
  curve.converged = curve.max_rel_error <= options.rel_tol;
  curve.message = curve.converged ? "converged" : "tolerance " + Format(options.rel_tol) +
                                                      " not reached at every z (see rel_error)";
  return curve;
}

std::string GeometryCurve::BriefReport() const {
  std::ostringstream os;
  os.precision(3);
  os << "inductance: " << z.size() << " points, max estimated relative error " << max_rel_error
     << (converged ? "" : " (TOLERANCE NOT MET)") << ", " << spectrum_evaluations
     << " spectrum samples, " << integrand_evaluations << " table lookups"
     << (lossy_core ? ", conducting core (M_core_imag = loss part)" : "");
  return os.str();
}

}  // namespace maglev
