#include "inductance/chebyshev_fourier.h"

#include <cmath>
#include <stdexcept>

namespace maglev::detail {

void ChebyshevFourierMoments(double omega, int count, std::vector<std::complex<double>>* mu) {
  if (!(omega > 0.0 && count >= 3))
    throw std::logic_error("ChebyshevFourierMoments: needs omega > 0 and count >= 3");
  using C = std::complex<double>;
  const C i(0.0, 1.0);
  const C over_i_omega(0.0, -1.0 / omega);  // 1/(i omega), multiplied rather than divided
  const C ep = std::polar(1.0, omega), em = std::conj(ep);
  // E_j = [T_j(t) e^{i omega t}]_{-1}^{1} = e^{i omega} - (-1)^j e^{-i omega}
  auto E = [&](int j) { return (j % 2 == 0) ? ep - em : ep + em; };
  mu->resize(static_cast<size_t>(count));
  std::vector<C>& m = *mu;
  m[0] = 2.0 * std::sin(omega) / omega;
  m[1] = (E(1) - m[0]) * over_i_omega;        // from T_0 = T_1'
  m[2] = (E(2) - 4.0 * m[1]) * over_i_omega;  // from 2 T_1 = T_2'/2
  for (int n = 2; n + 1 < count; ++n) {
    // 2 mu_n = (E_{n+1} - i w mu_{n+1})/(n+1) - (E_{n-1} - i w mu_{n-1})/(n-1)
    m[n + 1] = (E(n + 1) - (n + 1.0) / (n - 1.0) * (E(n - 1) - i * omega * m[n - 1]) -
                2.0 * (n + 1.0) * m[n]) *
               over_i_omega;
  }
}

}  // namespace maglev::detail
