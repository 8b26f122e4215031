// Helpers that let templated model code run on double and on ceres::Jet alike.
#pragma once

#include <type_traits>

namespace maglev {

// The plain value of a scalar: x itself for double, x.a for a Jet.
inline double ValueOf(double x) { return x; }
template <typename JetT>
double ValueOf(const JetT& x) {
  return x.a;
}

// f(z) for a function known only through its value f and slope df at ValueOf(z) (a tabulated
// curve): first-order chain rule, exact for the derivative parts of a Jet.
inline double Lift(double f, double /*df*/, double /*z*/) { return f; }
template <typename JetT>
JetT Lift(double f, double df, const JetT& z) {
  JetT out = z * df;
  out.a = f;
  return out;
}

}  // namespace maglev
