// The measured supply e(t) = E(t) sin(wt + phase) between its samples, interpolated so that a
// carrier at the known supply frequency w with a linearly varying envelope is reproduced
// exactly (docs/tuned_lc.md section 11). On [t_i, t_i+1], with t_m its midpoint, h its width,
// s = (t - t_m)/h and phi = w (t - t_m):
//   e(t) = (a0 + a1 s) sin(phi) + (b0 + b1 s) cos(phi)                              (11.2)
// through the four samples i-1 .. i+2 (the first and last intervals use the nearest four).
// A cubic spline instead shrinks the carrier by (w h)^4/720 (eq 11.1), which moves the gap.
#pragma once

#include <array>
#include <vector>

namespace maglev {

class CarrierInterpolant {
 public:
  // t strictly increasing, at least 4 samples; omega [rad/s] > 0. Throws std::invalid_argument.
  CarrierInterpolant(std::vector<double> t, const std::vector<double>& v, double omega);
  // e at `time`; outside [t.front(), t.back()] the end interval's eq 11.2 continued (an
  // integrator may step a little past the last sample).
  double operator()(double time) const;

 private:
  std::vector<double> t_;
  std::vector<std::array<double, 4>> c_;  // a0, a1, b0, b1 per interval
  double omega_;
};

}  // namespace maglev
