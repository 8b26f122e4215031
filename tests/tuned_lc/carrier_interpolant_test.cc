// The supply interpolation of the tuned-LC identification (carrier_interpolant.h,
// docs/tuned_lc.md section 11): the cubic spline's carrier gain against eq 11.1, the carrier
// interpolant exact for a linearly modulated carrier (eq 11.2) and within eq 11.3 for a curved
// envelope. (The R bias it removes: tests/identify/calibration_test.cc.)
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/waveform.h"
#include "tuned_lc/carrier_interpolant.h"

namespace maglev {
namespace {

constexpr double kOmega = 2.0 * M_PI * 400.0;  // the Table I carrier [rad/s]

// Samples of `e` at N per carrier period over `periods` periods, from t = 0.
Waveform Sampled(const std::function<double(double)>& e, int N, int periods) {
  Waveform w;
  for (int k = 0; k <= N * periods; ++k) {
    const double t = 2.0 * M_PI / kOmega * k / N;
    w.t.push_back(t);
    w.v.push_back(e(t));
  }
  return w;
}

// 2/T ∫ u(t) sin(wt) dt over periods [p0, p1) by the midpoint rule with 2000 points per period
// (error ~1e-13 for a smooth u): the in-phase amplitude of u at the carrier.
double InPhase(const std::function<double(double)>& u, int p0, int p1) {
  const double T = 2.0 * M_PI / kOmega;
  const int m = 2000;
  double sum = 0.0;
  for (int k = p0 * m; k < p1 * m; ++k) {
    const double t = (k + 0.5) * T / m;
    sum += u(t) * std::sin(kOmega * t);
  }
  return 2.0 * sum / ((p1 - p0) * m);
}

TEST(CarrierInterpolant, CubicSplineShrinksTheCarrierAsEq11_1) {
  // Eq 11.1: the cardinal cubic spline passes a sampled sinusoid with the gain
  // sinc^4(wh/2) 3/(2 + cos wh) = 1 - (wh)^4/720 + O((wh)^6). Measured away from the spline's
  // ends (periods 10..30 of 40; the natural end conditions are exact here anyway, sin'' = 0 at
  // t = 0): the deficit within 1e-3 of the closed form (quadrature error ~1e-13 absolute), and
  // within 3 % of its leading term (the O((wh)^6) part is 2.4 % of it at N = 20, 0.6 % at 40).
  for (int N : {20, 40}) {
    Waveform w = Sampled([](double t) { return std::sin(kOmega * t); }, N, 40);
    w.FitCubicSpline();
    const double gain = InPhase([&w](double t) { return w.Evaluate(t); }, 10, 30);
    const double xi = 2.0 * M_PI / N;
    const double exact = std::pow(std::sin(xi / 2.0) / (xi / 2.0), 4) * 3.0 / (2.0 + std::cos(xi));
    EXPECT_NEAR(1.0 - gain, 1.0 - exact, 1e-3 * (1.0 - exact)) << N;
    EXPECT_NEAR(1.0 - gain, std::pow(xi, 4) / 720.0, 0.03 * std::pow(xi, 4) / 720.0) << N;
  }
}

TEST(CarrierInterpolant, ReproducesALinearlyModulatedCarrierExactly) {
  // Eq 11.2 spans (a0 + a1 t) sin wt + (b0 + b1 t) cos wt, so such an e is reproduced to
  // rounding (1e-12 of its size; the basis' condition is ~(wh)^-3 <= 1e3) at any rate, at the
  // ends too, and between the samples, where the cubic spline errs by ~(5/384)(wh)^4.
  auto e = [](double t) { return (42.4 + 80.0 * t) * std::sin(kOmega * t + 0.3) + (1.5 - 9.0 * t) * std::cos(kOmega * t); };
  for (int N : {10, 40, 160}) {
    const Waveform w = Sampled(e, N, 20);
    const CarrierInterpolant c(w.t, w.v, kOmega);
    double worst = 0.0;
    for (int k = 0; k < 20 * 97; ++k) {
      const double t = w.t.back() * k / (20 * 97 - 1);
      worst = std::max(worst, std::fabs(c(t) - e(t)));
    }
    EXPECT_LT(worst, 1e-12 * 50.0) << N;
  }
}

TEST(CarrierInterpolant, ErrOnACurvedEnvelopeAsEq11_3) {
  // Eq 11.3: with the envelope E(t) = E0 (1 + d sin(W t)), the four-point interpolation error
  // is ~ max|(D^2 + w^2)^2 e| h^4 max|prod (s - s_j)| / 4! = 4 w^2 E0 d W^2 h^4 (9/16) / 24
  // to leading order in W/w and wh. The measured worst error must lie within a factor 2 of
  // it (the other terms of (D^2 + w^2)^2 e add O(W/w)); and below 1e-2 of the spline's
  // (measured 2.7e-3: 1.9e-7 V against 7.1e-5 V).
  const double E0 = 42.4, d = 0.05, W = 2.0 * M_PI * 16.0;
  auto e = [&](double t) { return E0 * (1.0 + d * std::sin(W * t)) * std::sin(kOmega * t); };
  const int N = 40;
  const Waveform w = Sampled(e, N, 80);
  const CarrierInterpolant c(w.t, w.v, kOmega);
  Waveform spline = w;
  spline.FitCubicSpline();
  double worst = 0.0, worst_spline = 0.0;
  for (int k = 0; k < 80 * N * 10; ++k) {  // ten points per interval, away from the ends
    const double t = w.t[N] + (w.t[79 * N] - w.t[N]) * k / (80 * N * 10 - 1.0);
    worst = std::max(worst, std::fabs(c(t) - e(t)));
    worst_spline = std::max(worst_spline, std::fabs(spline.Evaluate(t) - e(t)));
  }
  const double h = 2.0 * M_PI / kOmega / N;
  const double predicted = 4.0 * kOmega * kOmega * E0 * d * W * W * std::pow(h, 4) * (9.0 / 16.0) / 24.0;
  EXPECT_GT(worst, 0.5 * predicted);
  EXPECT_LT(worst, 2.0 * predicted);
  EXPECT_LT(worst, 1e-2 * worst_spline);
}

}  // namespace
}  // namespace maglev
