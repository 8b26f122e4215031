// Models for the ring tests: Table 1 of Maximov et al. (2020) as bundled, and variants.
#pragma once

#include "ring/ring_model.h"
#include "test_support.h"

namespace maglev::testing {

inline RingModel Table1Model() {
  return LoadRingModel(SourcePath("datasets/thomson_ring/maximov2020.toml"));
}
inline RingModel Table1SemiEmpiricalModel() {
  return LoadRingModel(SourcePath("datasets/thomson_ring/maximov2020_semi_empirical.toml"));
}

// Weak coupling: M(z) scaled by s (α1, α2 → s α1, s α2) and the voltage by 1/s, which keeps the
// first-order mean force ∝ M M' V² — and so the perturbation height — unchanged, while the
// neglected terms, of relative order ω²M²/|Z1 Z2|, shrink as s².
inline RingModel WeakCoupling(RingModel m, double s) {
  m.parameters[kMz0] *= s;
  m.parameters[kMz1] *= s;
  m.supply.V_rms /= s;
  return m;
}

}  // namespace maglev::testing
