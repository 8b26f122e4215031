#!/usr/bin/python3
"""Reference data for tests/ring/dop853_test.cc from SciPy's solve_ivp(method="DOP853"),
written independently of maglev: the Table 1 ring of Maximov et al. (2020), eqs 5-7 with the
exponential M(z) (datasets/thomson_ring/maximov2020.toml), at V_rms = 120 V, rtol 1e-9,
atol 1e-10.

Case "flight": flying from i1 = 5 A, i2 = -28 A, z = 0.08 m, zdot = 0 over [0, 0.1] s, no
  events. Prints `steps N`, then `step t` per accepted step end, `final i1 i2 z zdot`, and
  `sample t i1 i2 z zdot` from the dense output at t = k/5000, k = 1..499.
  Why these limits: the blended error estimate is a sum of terms that cancel to ~1e-7 of their
  size, so its round-off, which each code sums in its own order (numpy's through the installed
  BLAS), moves every step size by ~1e-8 relative. The step grids of two faithful codes then
  drift apart ~10x every 40 ms on this problem (measured over 0.5 s: 1.5e-10 s after 0.09 s,
  5e-7 s after 0.35 s, then one code accepts a step the other rejects). Over 0.1 s they still
  agree to 1e-10 s. From zero currents the scale atol + rtol |y| is atol alone while f is
  large, and the very first estimates are round-off: hence nonzero initial currents.
Case "liftoff": resting on the coil (z' = z'' = 0) from rest, the lift-off event
  m g - i1 i2 M'(z) falling through 0. Prints `liftoff t` and `liftoff_steps N`."""
import math

import numpy as np
from scipy.integrate import solve_ivp

R1, l1, R2, l2 = 10.2, 36.303e-3, 61.277e-6, 58.2e-6
m, beta, g = 0.053, 0.404, 9.81
a1, a2, b1, b2 = 464e-6, 88e-6, 4.77562, 22.74612
V_rms, f = 120.0, 60.0
w = 2 * math.pi * f
RTOL, ATOL = 1e-9, 1e-10


def mz(z):
    e1, e2 = a1 * math.exp(-b1 * z), a2 * math.exp(-b2 * z)
    return e1 + e2, -b1 * e1 - b2 * e2


def rhs(t, x, flying):
    i1, i2, z, v = x
    M, dM = mz(z)
    vz = v if flying else 0.0
    V = math.sqrt(2.0) * V_rms * math.cos(w * t)
    e1 = V - R1 * i1 - dM * vz * i2
    e2 = -R2 * i2 - dM * vz * i1
    det = l1 * l2 - M * M
    di1 = (l2 * e1 - M * e2) / det
    di2 = (l1 * e2 - M * e1) / det
    if flying:
        return [di1, di2, v, (i1 * i2 * dM - beta * v) / m - g]
    return [di1, di2, 0.0, 0.0]


def liftoff(t, x, flying):
    return m * g - x[0] * x[1] * mz(x[2])[1]


liftoff.terminal, liftoff.direction = True, -1


def main():
    sol = solve_ivp(rhs, (0.0, 0.1), [5.0, -28.0, 0.08, 0.0], method="DOP853", rtol=RTOL,
                    atol=ATOL, args=(True,), dense_output=True)
    assert sol.status == 0, sol.message
    out = [f"steps {len(sol.t) - 1}"]
    out += [f"step {t!r}" for t in sol.t[1:]]
    out.append("final " + " ".join(repr(float(v)) for v in sol.y[:, -1]))
    for k in range(1, 500):
        t = k / 5000.0
        out.append(f"sample {t!r} " + " ".join(repr(float(v)) for v in sol.sol(t)))
    lift = solve_ivp(rhs, (0.0, 0.1), [0.0, 0.0, 0.0, 0.0], method="DOP853", rtol=RTOL,
                     atol=ATOL, args=(False,), events=[liftoff])
    assert lift.status == 1, lift.message
    out.append(f"liftoff {lift.t_events[0][0]!r}")
    out.append(f"liftoff_steps {len(lift.t) - 1}")
    print("\n".join(out))


if __name__ == "__main__":
    main()
