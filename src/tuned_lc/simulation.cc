#include "tuned_lc/simulation.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <sstream>

#include "common/errors.h"
#include "sim/ode_integrator.h"
#include "tuned_lc/dynamics.h"
#include "tuned_lc/polynomial.h"
#include "tuned_lc/static_state.h"

namespace maglev {

std::string TunedLcSimOptions::Validate() const {
  if (!(duration > 0.0)) return "duration must be > 0";
  if (!std::isfinite(initial_gap_offset)) return "initial gap offset must be finite";
  if (samples_per_period < 1) return "samples per period must be >= 1";
  if (!(rtol > 0.0 && rtol < 1e-3)) return "rtol must be in (0, 1e-3)";
  return "";
}

size_t TunedLcSampleCount(const TunedLcParameters& p, const TunedLcSimOptions& o) {
  const double dt = 1.0 / (p.f * o.samples_per_period);
  return static_cast<size_t>(std::floor(o.duration / dt + 1e-9)) + 1;
}

TunedLcTrace SimulateTunedLc(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains,
                             const TunedLcSimOptions& opt, const TunedLcSampleSink& sink) {
  if (const std::string why = opt.Validate(); !why.empty())
    throw InputError("tuned-LC simulation: " + why);
  const TunedLcStatic st = ComputeTunedLcStatic(p);
  const double w = st.omega;
  const double H_e = st.A_e * st.A_e + st.B_e * st.B_e;
  const size_t n = gains ? 5 : 4;

  auto demodulate = [&](const double* y, double i) { return i * i + w * y[0] * w * y[0] - H_e; };
  auto supply = [&](double t, const double* y, double i) {
    double E = p.E + (opt.excitation ? opt.excitation(t) : 0.0);
    if (gains) {
      const double H = demodulate(y, i);
      E += gains->sign * ((gains->Kp + gains->n) * H + (1.0 - gains->n) * y[4]);
    }
    return E;
  };
  OdeIntegrator::Problem problem;
  problem.num_states = n;
  const TunedLcDynamics<double> dyn = MakeTunedLcDynamics<double>(p);
  problem.rhs = [&](double t, const double* y, double* yd) {
    const double i = TunedLcCurrent(dyn, y);
    TunedLcRhs(dyn, st.x_0, supply(t, y, i) * std::sin(w * t), y, yd);
    if (gains) yd[4] = (demodulate(y, i) - y[4]) / gains->T;
  };
  OdeOptions options;
  options.method = OdeMethod::kAdams;
  options.rtol = opt.rtol;
  // Absolute tolerances near 1e-10 of each state's scale.
  options.atol = {1e-10 * st.A_e / w, 1e-10 * st.L_e * st.A_e, 1e-10 * p.x_e, 1e-10 * p.x_e * w};
  if (gains) options.atol.push_back(1e-10 * H_e);
  options.max_step = 1.0 / (20.0 * p.f);
  OdeIntegrator integrator(std::move(problem), options);

  std::vector<double> y(n, 0.0);
  // On the equilibrium orbit at t = 0: i(0) = B_e, omega q(0) = -A_e.
  TunedLcOrbitState(dyn, TunedLcEquilibriumOrbit(dyn), 0.0, p.x_e + opt.initial_gap_offset, y.data());
  integrator.Reset(0.0, y.data());

  TunedLcTrace trace;
  const double dt = 1.0 / (p.f * opt.samples_per_period);
  const long samples = static_cast<long>(TunedLcSampleCount(p, opt)) - 1;
  auto record = [&](double t) {
    const double i = y[1] / p.inductance.L(y[2]);
    const TunedLcSample s{t, y[2], i, supply(t, y.data(), i) * std::sin(w * t), demodulate(y.data(), i)};
    if (opt.keep_trace) {
      trace.t.push_back(s.t);
      trace.x.push_back(s.x);
      trace.i.push_back(s.i);
      trace.e.push_back(s.e);
      trace.H.push_back(s.H);
    }
    if (sink) sink(s);
  };
  record(0.0);
  double t = 0.0;
  for (long k = 1; k <= samples; ++k) {
    integrator.AdvanceTo(static_cast<double>(k) * dt, &t, y.data());
    if (!(y[2] > 0.0)) {
      throw SolverError("tuned-LC simulation: the body reached the magnet (gap <= 0) at t = " +
                        std::to_string(t) + " s");
    }
    record(t);
  }
  return trace;
}

std::vector<double> TunedLcPlannedSupply(const TunedLcParameters& p, const std::optional<TunedLcGains>& gains,
                                         const std::function<double(double)>& excitation, double rate,
                                         size_t rows, double gap_offset) {
  const double per_period = rate / p.f;
  if (!(per_period >= 10.0 - 1e-9) || std::fabs(per_period - std::round(per_period)) > 1e-9 * per_period) {
    std::ostringstream os;
    os << "the rate " << rate << " Hz must be an integer multiple of the supply frequency f = " << p.f
       << " Hz, at least 10 f = " << 10.0 * p.f << " Hz (the identification resolves the carrier)";
    throw InputError(os.str());
  }
  TunedLcSimOptions o;
  o.samples_per_period = static_cast<int>(std::lround(per_period));
  o.duration = (static_cast<double>(rows) - 0.5) / rate;  // rows - 1 steps after t = 0
  o.initial_gap_offset = gap_offset;
  o.excitation = excitation;
  std::vector<double> e = SimulateTunedLc(p, gains, o).e;
  e.resize(rows);  // the run has exactly `rows` samples: floor((rows - 0.5) + 1e-9) steps
  return e;
}

MeasuredOscillation MeasureOscillation(const TunedLcTrace& trace, double x_e, double skip,
                                       int pairs) {
  std::vector<double> y;
  double dt = 0.0;
  for (size_t k = 0; k < trace.t.size(); ++k) {
    if (trace.t[k] < skip) continue;
    if (y.size() == 1) dt = trace.t[k] - trace.t[k - 1];
    y.push_back(trace.x[k] - x_e);
  }
  const int order = 2 * pairs;
  MeasuredOscillation out;
  if (y.size() < static_cast<size_t>(4 * order + 4))
    throw SolverError("too few samples to measure the oscillation");
  double scale = 0.0;  // rescale to O(1) for the least-squares fits
  for (double v : y) scale = std::max(scale, std::abs(v));
  if (!(scale > 0.0)) return out;
  for (double& v : y) v /= scale;
  const long rows = static_cast<long>(y.size()) - order;
  Eigen::MatrixXd M(rows, order + 1);
  Eigen::VectorXd rhs(rows);
  for (long k = 0; k < rows; ++k) {
    for (int j = 1; j <= order; ++j) M(k, j - 1) = y[k + order - j];
    M(k, order) = 1.0;
    rhs(k) = y[k + order];
  }
  const Eigen::VectorXd c = M.colPivHouseholderQr().solve(rhs);
  out.fit_rms = (M * c - rhs).norm() / rhs.norm();
  Polynomial characteristic(order + 1, 0.0);  // ascending: z^order - sum c_j z^(order-j)
  characteristic[order] = 1.0;
  for (int j = 1; j <= order; ++j) characteristic[order - j] = -c(j - 1);
  std::vector<std::complex<double>> z;
  for (const auto& r : PolynomialRoots(characteristic))
    if (r.imag() > 0.0) z.push_back(r);  // one member of each complex pair
  if (z.empty()) return out;
  // Amplitudes: y_k = sum_pairs (a Re z^k + b Im z^k) + constant.
  const long n = static_cast<long>(y.size());
  Eigen::MatrixXd V(n, 2 * static_cast<long>(z.size()) + 1);
  for (long k = 0; k < n; ++k) {
    for (size_t p = 0; p < z.size(); ++p) {
      const std::complex<double> zk = std::pow(z[p], static_cast<double>(k));
      V(k, 2 * static_cast<long>(p)) = zk.real();
      V(k, 2 * static_cast<long>(p) + 1) = zk.imag();
    }
    V(k, V.cols() - 1) = 1.0;
  }
  const Eigen::VectorXd a =
      V.colPivHouseholderQr().solve(Eigen::Map<const Eigen::VectorXd>(y.data(), n));
  std::vector<double> amplitude(z.size());
  double largest = 0.0;
  for (size_t p = 0; p < z.size(); ++p) {
    // Amplitude at the first sample of the window, the pair's largest if it decays.
    amplitude[p] = std::hypot(a(2 * static_cast<long>(p)), a(2 * static_cast<long>(p) + 1));
    largest = std::max(largest, amplitude[p]);
  }
  out.rate = -HUGE_VAL;
  for (size_t p = 0; p < z.size(); ++p) {
    if (amplitude[p] < 0.05 * largest) continue;
    const std::complex<double> s = std::log(z[p]) / dt;
    if (s.real() > out.rate) {
      out.rate = s.real();
      out.omega = s.imag();
      out.oscillatory = true;
    }
  }
  return out;
}

}  // namespace maglev
