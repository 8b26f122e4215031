#!/usr/bin/python3
"""Peer baseline for bench/simulate: the same jumping-ring model (Maximov et al. 2020, eqs 5-7,
Table 1, exponential M(z)) with scipy.integrate.solve_ivp(DOP853), the same tolerances and the
same contact logic (resting on the coil until the lifting force exceeds the weight, landing as
an event). Prints the best wall time of the solve and the mean height over the last 6 cycles."""
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

R1, l1, R2, l2 = 10.2, 36.303e-3, 61.277e-6, 58.2e-6
m, beta, g = 0.053, 0.404, 9.81
a1, a2, b1, b2 = 464e-6, 88e-6, 4.77562, 22.74612
V_rms, f = 120.0, 60.0
w = 2 * math.pi * f
DURATION, RTOL, ATOL = 10.0, 1e-9, 1e-10


def mz(z):
    e1, e2 = a1 * math.exp(-b1 * z), a2 * math.exp(-b2 * z)
    return e1 + e2, -b1 * e1 - b2 * e2


def rhs(t, x, flying):
    i1, i2, z, v = x
    M, dM = mz(z)
    vz = v if flying else 0.0
    V = math.sqrt(2) * V_rms * math.cos(w * t)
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


def landing(t, x, flying):
    return x[2]


landing.terminal, landing.direction = True, -1


def simulate():
    t, x, flying = 0.0, [0.0, 0.0, 0.0, 0.0], False
    window = 6 / f
    t_eval = np.linspace(DURATION - window, DURATION, 6 * 400 + 1)
    zs = []
    ts = []
    while t < DURATION:
        ev = [landing] if flying else [liftoff]
        sol = solve_ivp(rhs, (t, DURATION), x, method="DOP853", rtol=RTOL, atol=ATOL,
                        events=ev, args=(flying,), t_eval=t_eval[t_eval >= t])
        if len(sol.t):
            ts.extend(sol.t)
            zs.extend(sol.y[2])
        t = sol.t_events[0][0] if sol.status == 1 else DURATION
        x = list(sol.y_events[0][0]) if sol.status == 1 else x
        if sol.status == 1:
            if flying:  # inelastic landing
                x[2], x[3] = 0.0, 0.0
                flying = x[0] * x[1] * mz(0.0)[1] > m * g
            else:
                flying, x[3] = True, 0.0
    ts, zs = np.array(ts), np.array(zs)
    keep = ts >= DURATION - window - 1e-12
    return np.trapz(zs[keep], ts[keep]) / window


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        mean = simulate()
        best = min(best, time.perf_counter() - t0)
    print(f"scipy_seconds {best:.6f}\nscipy_mean_height {mean:.12f}")


if __name__ == "__main__":
    main()
