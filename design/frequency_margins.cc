#include "design/frequency_margins.h"

#include <algorithm>
#include <cmath>

namespace maglev::design {
namespace {

using cd = std::complex<double>;

// The root of g on [a, b] (g(a), g(b) of opposite signs) by the Illinois variant of regula
// falsi in log ω, to 1e-10 of ω.
double Refine(const std::function<double(double)>& g, double a, double b, double ga, double gb) {
  double la = std::log(a), lb = std::log(b);
  int side = 0;
  for (int it = 0; it < 60 && lb - la > 1e-10; ++it) {
    const double lc = (la * gb - lb * ga) / (gb - ga);
    const double gc = g(std::exp(lc));
    if (gc == 0.0) return std::exp(lc);
    if ((gc > 0) == (gb > 0)) {
      lb = lc, gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      la = lc, ga = gc;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return std::exp(0.5 * (la + lb));
}

// The largest f over [a, b] by golden section in log ω (f unimodal there).
double PeakArg(const std::function<double(double)>& f, double a, double b) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double la = std::log(a), lb = std::log(b);
  double l1 = lb - r * (lb - la), l2 = la + r * (lb - la);
  double f1 = f(std::exp(l1)), f2 = f(std::exp(l2));
  for (int it = 0; it < 16; ++it) {
    if (f1 < f2) {
      la = l1, l1 = l2, f1 = f2;
      l2 = la + r * (lb - la), f2 = f(std::exp(l2));
    } else {
      lb = l2, l2 = l1, f2 = f1;
      l1 = lb - r * (lb - la), f1 = f(std::exp(l1));
    }
  }
  return std::exp(f1 > f2 ? l1 : l2);
}

// The grid maximum of values, refined; returns {value, ω}.
std::pair<double, double> Peak(const LoopResponse& loop, const std::vector<double>& values,
                               const std::function<double(double)>& f) {
  const size_t n = values.size();
  const size_t i = static_cast<size_t>(std::max_element(values.begin(), values.end()) - values.begin());
  if (i == 0 || i + 1 == n) return {values[i], loop.omega[i]};  // at an end of the band
  const double w = PeakArg(f, loop.omega[i - 1], loop.omega[i + 1]);
  const double v = f(w);
  return v > values[i] ? std::pair{v, w} : std::pair{values[i], loop.omega[i]};
}

double WrapPi(double a) {  // into (−π, π]
  a = std::fmod(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  if (a > M_PI) a -= 2.0 * M_PI;
  return a;
}

}  // namespace

std::vector<double> LogGrid(double lo, double hi, int count) {
  std::vector<double> w(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) w[static_cast<size_t>(k)] = lo * std::pow(hi / lo, static_cast<double>(k) / (count - 1));
  w.back() = hi;
  return w;
}

void ComputeMargins(const LoopResponse& loop, bool stable, LoopMargins* m) {
  m->max_rad_s = loop.omega.back();
  if (!stable) {
    m->problem = "the closed loop is unstable: no margins";
    return;
  }
  m->problem.clear();
  const size_t n = loop.omega.size();
  auto L_at = [&](double w) {
    cd L, K;
    loop.at(w, &L, &K);
    return L;
  };
  // Sensitivity and noise peaks.
  std::vector<double> s(n), t(n);
  for (size_t i = 0; i < n; ++i) {
    s[i] = 1.0 / std::abs(1.0 + loop.L[i]);
    t[i] = std::abs(loop.K[i]) * s[i];
  }
  std::tie(m->Ms, m->Ms_rad_s) = Peak(loop, s, [&](double w) { return 1.0 / std::abs(1.0 + L_at(w)); });
  std::tie(m->noise_peak, m->noise_peak_rad_s) = Peak(loop, t, [&](double w) {
    cd L, K;
    loop.at(w, &L, &K);
    return std::abs(K) / std::abs(1.0 + L);
  });
  // Gain crossovers |L| = 1: phase and delay margins.
  m->phase_margin_deg = HUGE_VAL;
  m->delay_margin_s = HUGE_VAL;
  const auto gain = [&](double w) { return std::log(std::abs(L_at(w))); };
  for (size_t i = 0; i + 1 < n; ++i) {
    const double a = std::log(std::abs(loop.L[i])), b = std::log(std::abs(loop.L[i + 1]));
    if (!((a > 0.0) != (b > 0.0))) continue;
    const double w = Refine(gain, loop.omega[i], loop.omega[i + 1], a, b);
    const double psi = std::arg(L_at(w));
    const double pm = std::fabs(WrapPi(psi + M_PI)) * 180.0 / M_PI;
    if (pm < m->phase_margin_deg) m->phase_margin_deg = pm, m->crossover_rad_s = w;
    double lag = std::fmod(psi - M_PI, 2.0 * M_PI);  // the phase lag that puts L on −1, in [0, 2π)
    if (lag < 0.0) lag += 2.0 * M_PI;
    if (lag / w < m->delay_margin_s) m->delay_margin_s = lag / w, m->delay_crossover_rad_s = w;
  }
  m->delay_margin_samples = loop.Ts > 0.0 ? m->delay_margin_s / loop.Ts : NAN;
  // Phase crossovers (L real and negative): the gains k = −1/L at which a pole reaches the
  // boundary; the nearest above and below 1 bound the stable interval around the design.
  double k_up = HUGE_VAL, k_down = 0.0, w_up = NAN, w_down = NAN;
  auto consider = [&](const cd& L, double w) {
    if (!(L.real() < 0.0) || !std::isfinite(L.real())) return;
    const double k = -1.0 / L.real();
    if (k > 1.0 && k < k_up) k_up = k, w_up = w;
    if (k <= 1.0 && k > k_down) k_down = k, w_down = w;
  };
  const auto imag = [&](double w) { return L_at(w).imag(); };
  const size_t last = loop.Ts > 0.0 ? n - 1 : n;  // a sampled loop's L is real at π/Ts: its own case
  for (size_t i = 0; i + 1 < last; ++i) {
    const double a = loop.L[i].imag(), b = loop.L[i + 1].imag();
    if (!((a > 0.0) != (b > 0.0))) continue;
    const double w = Refine(imag, loop.omega[i], loop.omega[i + 1], a, b);
    consider(L_at(w), w);
  }
  if (loop.Ts > 0.0) consider(cd(loop.L.back().real(), 0.0), loop.omega.back());
  consider(L_at(0.0), 0.0);  // dc (an integrator's infinity is skipped)
  m->gain_margin_up_db = std::isfinite(k_up) ? 20.0 * std::log10(k_up) : HUGE_VAL;
  m->gain_margin_down_db = k_down > 0.0 ? -20.0 * std::log10(k_down) : HUGE_VAL;
  m->gain_margin_up_rad_s = w_up;
  m->gain_margin_down_rad_s = w_down;
  m->gain_margin_db = std::min(m->gain_margin_up_db, m->gain_margin_down_db);
}

LoopMargins WorstMargins(const std::vector<LoopMargins>& all) {
  LoopMargins w = all.front();
  for (const LoopMargins& m : all) {
    if (!m.problem.empty()) return m;
    if (m.gain_margin_up_db < w.gain_margin_up_db) w.gain_margin_up_db = m.gain_margin_up_db, w.gain_margin_up_rad_s = m.gain_margin_up_rad_s;
    if (m.gain_margin_down_db < w.gain_margin_down_db)
      w.gain_margin_down_db = m.gain_margin_down_db, w.gain_margin_down_rad_s = m.gain_margin_down_rad_s;
    if (m.phase_margin_deg < w.phase_margin_deg) w.phase_margin_deg = m.phase_margin_deg, w.crossover_rad_s = m.crossover_rad_s;
    if (m.delay_margin_s < w.delay_margin_s)
      w.delay_margin_s = m.delay_margin_s, w.delay_margin_samples = m.delay_margin_samples,
      w.delay_crossover_rad_s = m.delay_crossover_rad_s;
    if (m.Ms > w.Ms) w.Ms = m.Ms, w.Ms_rad_s = m.Ms_rad_s;
    if (m.noise_peak > w.noise_peak) w.noise_peak = m.noise_peak, w.noise_peak_rad_s = m.noise_peak_rad_s;
    if (m.noise_rms > w.noise_rms || std::isnan(w.noise_rms)) w.noise_rms = m.noise_rms;
  }
  w.gain_margin_db = std::min(w.gain_margin_up_db, w.gain_margin_down_db);
  return w;
}

double MarginViolation(const LoopMargins& m, const LoopGoals& g, double slack) {
  const double k = slack / 2e-3;
  double v = 0.0;
  if (std::isfinite(g.max_Ms)) v += std::max(0.0, m.Ms - g.max_Ms * (1.0 - slack)) / g.max_Ms;
  if (g.min_gain_margin_db > 0.0) {
    const double gm = g.min_gain_margin_db + 0.05 * k;
    v += std::max(0.0, gm - m.gain_margin_db) / std::max(gm, 1.0);
  }
  if (g.min_phase_margin_deg > 0.0) {
    const double pm = g.min_phase_margin_deg + 0.2 * k;
    v += std::max(0.0, pm - m.phase_margin_deg) / std::max(pm, 1.0);
  }
  if (std::isfinite(g.max_noise_gain)) v += std::max(0.0, m.noise_peak - g.max_noise_gain * (1.0 - slack)) / g.max_noise_gain;
  return v;
}

}  // namespace maglev::design
