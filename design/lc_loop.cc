#include "design/lc_loop.h"

#include "design/frequency_margins.h"

namespace maglev::design {
namespace {

using cd = std::complex<double>;

constexpr int kGridPerDecade = 100;
constexpr double kGridLowest = 0.1;  // [rad/s]

template <size_t N>
cd Horner(const std::array<double, N>& c, cd s) {
  cd v = 0.0;
  for (size_t k = N; k-- > 0;) v = v * s + c[k];
  return v;
}

}  // namespace

void TunedLcLoopResponse(const TunedLcTrueSplit& split, const TunedLcGains& g, double omega, cd* L, cd* K) {
  const cd s(0.0, omega);
  const cd Nc = (g.Kp + 1.0) + (g.Kp + g.n) * g.T * s, Dc = 1.0 + g.T * s;
  *K = Nc / Dc;
  *L = *K * Horner(split.Q, s) / Horner(split.P, s);
}

LoopMargins TunedLcMargins(const TunedLcTrueSplit& split, const TunedLcGains& gains, bool stable) {
  LoopResponse loop;
  const int count = static_cast<int>(kGridPerDecade * std::log10(split.omega / kGridLowest)) + 1;
  loop.omega = LogGrid(kGridLowest, split.omega, count);
  loop.L.resize(loop.omega.size());
  loop.K.resize(loop.omega.size());
  for (size_t i = 0; i < loop.omega.size(); ++i) TunedLcLoopResponse(split, gains, loop.omega[i], &loop.L[i], &loop.K[i]);
  loop.at = [&](double w, cd* L, cd* K) { TunedLcLoopResponse(split, gains, w, L, K); };
  LoopMargins m;
  m.break_point = "supply amplitude E (the amplifier's input)";
  m.noise_unit = "V/A^2";
  ComputeMargins(loop, stable, &m);
  return m;
}

}  // namespace maglev::design
