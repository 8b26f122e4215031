// The state of a sensitivity-augmented integration, X = (x, S column by column) for S states
// and P parameters (S_ij = ∂x_i/∂θ_j at X[S + i + S j]), to and from ceres::Jet values
// x_i + Σ_j S_ij ε_j — the one packing of the ring's and the generic sensitivity integrators.
#pragma once

#include <cstddef>

namespace maglev {

inline constexpr size_t SensitivityIndex(size_t S, size_t i, size_t j) { return S + i + S * j; }

// xj[i] = X_i + Σ_j S_ij ε_j (the parameter parts beyond P are left zero).
template <typename Jet>
void LoadAugmented(const double* X, size_t S, size_t P, Jet* xj) {
  for (size_t i = 0; i < S; ++i) {
    xj[i] = Jet(X[i]);
    for (size_t j = 0; j < P; ++j) xj[i].v[static_cast<int>(j)] = X[SensitivityIndex(S, i, j)];
  }
}

// The inverse: X_i = fj[i].a, S_ij = fj[i].v[j].
template <typename Jet>
void StoreAugmented(const Jet* fj, size_t S, size_t P, double* X) {
  for (size_t i = 0; i < S; ++i) {
    X[i] = fj[i].a;
    for (size_t j = 0; j < P; ++j) X[SensitivityIndex(S, i, j)] = fj[i].v[static_cast<int>(j)];
  }
}

}  // namespace maglev
