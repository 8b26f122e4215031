// Gauss–Legendre nodes and weights on [-1, 1] for any order, computed once by Boost.Math
// (legendre_p_zeros, legendre_p_prime) and cached.
#pragma once

#include <vector>

namespace maglev::special {

struct GaussRule {
  std::vector<double> x;  // nodes in (-1, 1), ascending
  std::vector<double> w;  // weights, sum 2
};

// The n-point rule (n >= 1). Thread-safe; the reference stays valid for the program's life.
const GaussRule& GaussLegendre(int n);

}  // namespace maglev::special
