// Physical parameters of Thomson's jumping ring (Maximov et al. 2020, Table 1), as one vector
// so that the same templated model code serves simulation, Jacobians and identification.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace maglev {

enum RingParameter : int {
  kR1,       // coil resistance, Ω
  kL1,       // coil self-inductance l1, H
  kR2,       // ring resistance, Ω
  kL2,       // ring self-inductance l2, H
  kMass,     // ring mass m, kg
  kBeta,     // viscous friction β, N·s/m
  kGravity,  // g, m/s²
  kMz0,      // M(z) parameters: alpha1 | gamma (V/m)
  kMz1,      //                  alpha2 | delta (V)
  kMz2,      //                  beta1
  kMz3,      //                  beta2
  kNumRingParameters
};

template <typename T>
using RingParameters = std::array<T, kNumRingParameters>;

template <typename T, typename S>
RingParameters<T> CastParameters(const RingParameters<S>& p) {
  RingParameters<T> out;
  for (size_t i = 0; i < p.size(); ++i) out[i] = T(p[i]);
  return out;
}

}  // namespace maglev
