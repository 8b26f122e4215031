#!/usr/bin/python3
"""Peer baseline for bench/simulate: the same jumping-ring model (Maximov et al. 2020, eqs 5-7,
Table 1, exponential M(z)) with scipy.integrate.solve_ivp(DOP853), the same tolerances and the
same contact logic (resting on the coil until the lifting force exceeds the weight, landing as
an event). Best honest configuration: a scalar right-hand side on Python floats (math, not
numpy, for 4 states), terminal events, and t_eval for the outputs (SciPy then evaluates its
7th-order dense output only in the steps that hold an output).

Usage: simulate_scipy.py REPEATS [REFERENCE.csv]. Two configurations, each the best of REPEATS
(time of the solve only, imports excluded): "trace", samples at 5 kHz over the whole run (what
`maglev simulate` writes), and "mean", samples only over the last 6 cycles. The mean height
over the last 6 cycles is the trapezoidal mean of the samples there (exact to ~1e-13 m for a
smooth periodic signal over whole periods). With REFERENCE.csv (t,i1,z at 5 kHz, written by
simulate_bench), also prints the largest error of the 5 kHz samples of i1 and z against it."""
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


RATE = 5000.0


def simulate(whole_trace):
    t, x, flying = 0.0, [0.0, 0.0, 0.0, 0.0], False
    window = 6 / f
    if whole_trace:
        t_eval = np.arange(0, int(round(DURATION * RATE)) + 1) / RATE
    else:
        t_eval = np.linspace(DURATION - window, DURATION, 6 * 400 + 1)
    ts, ys = [], []
    while t < DURATION:
        ev = [landing] if flying else [liftoff]
        sol = solve_ivp(rhs, (t, DURATION), x, method="DOP853", rtol=RTOL, atol=ATOL,
                        events=ev, args=(flying,), t_eval=t_eval[t_eval >= t])
        if len(sol.t):
            ts.append(sol.t)
            ys.append(sol.y)
        t = sol.t_events[0][0] if sol.status == 1 else DURATION
        x = list(sol.y_events[0][0]) if sol.status == 1 else x
        if sol.status == 1:
            if flying:  # inelastic landing
                x[2], x[3] = 0.0, 0.0
                flying = x[0] * x[1] * mz(0.0)[1] > m * g
            else:
                flying, x[3] = True, 0.0
    ts, ys = np.concatenate(ts), np.concatenate(ys, axis=1)
    keep = ts >= DURATION - window - 1e-12
    return np.trapz(ys[2][keep], ts[keep]) / window, ts, ys


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    for config, whole in (("trace", True), ("mean", False)):
        best = math.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            mean, ts, ys = simulate(whole)
            best = min(best, time.perf_counter() - t0)
        print(f"scipy_{config}_seconds {best:.6f}\nscipy_{config}_mean_height {mean:.13f}")
        if whole and len(sys.argv) > 2:
            ref = np.loadtxt(sys.argv[2], delimiter=",")
            n = min(len(ref), len(ts))
            assert np.allclose(ref[:n, 0], ts[:n], rtol=0, atol=1e-12), "sample times differ"
            print(f"scipy_trace_i1_max_error {np.max(np.abs(ys[0][:n] - ref[:n, 1])):.3e}")
            print(f"scipy_trace_z_max_error {np.max(np.abs(ys[2][:n] - ref[:n, 2])):.3e}")


if __name__ == "__main__":
    main()
