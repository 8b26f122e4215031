#!/usr/bin/python3
"""SciPy peer baseline for bench/identify: the fit `maglev identify` does, written the way a
SciPy user would -- scipy.optimize.least_squares (trust-region reflective, bounds, 2-point
finite-difference Jacobian) around scipy.integrate.solve_ivp (LSODA, i.e. Adams/BDF as CVODES
Adams) with the same model, events, input treatment, weights, bounds and starting point:

  * eqs 5-7 of Maximov et al. (2020) with the eq 12 M(z); the ring rests on the coil until the
    instantaneous lifting force i1 i2 M'(z) reaches m g (event), lands inelastically (event);
  * the measured v smoothed by the same zero-phase Whittaker-Henderson smoother (4th
    differences, half-power point at 10 x the supply frequency), then a natural cubic spline;
  * residuals (x(t_k) - y_k) / sigma on i1 and z (sigma given: i1 0.05 A, z 0.001 m);
  * theta = log p, bounds [p0 / 100, p0 * 100], start = the model file (Table 1).

Prints one JSON object: wall time, final cost (1/2 sum r^2, the Ceres definition), the fitted
parameters, and (with --compare maglev.json) the cost of maglev's optimum under this script's
model, so that both optima are measured with the same yardstick.
Run: /usr/bin/python3 identify_scipy.py TRACE_120 TRACE_170 [--compare out.json]
"""
import argparse
import json
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.linalg import solveh_banded
from scipy.optimize import least_squares

# Table 1 (datasets/thomson_ring/maximov2020.toml): the start, and the fixed values.
TABLE1 = dict(R1=10.2, l1=36.303e-3, R2=61.277e-6, l2=58.2e-6, m=0.053, beta=0.404, g=9.81,
              alpha1=464e-6, alpha2=88e-6, beta1=4.77562, beta2=22.74612)
FREE = ["R1", "l1", "R2", "beta", "alpha1", "alpha2", "beta1", "beta2"]
SIGMA = {"i1": 0.05, "z": 0.001}
F_SUPPLY = 60.0
RTOL = 1e-6


def read_trace(path):
    """Columns by name; an empty cell (not sampled) becomes NaN."""
    with open(path) as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    rows = [[float(c) if c else np.nan for c in ln.split(",")] for ln in lines[1:]]
    data = np.array(rows)
    return {name: data[:, k] for k, name in enumerate(names)}


def whittaker(y, cutoff, rate):
    """(I + lam D'D) s = y with D the 4th-difference operator; half-power point at cutoff."""
    lam = 1.0 / (2.0 * np.sin(np.pi * cutoff / rate)) ** 8
    n = y.size
    c = np.array([1.0, -4.0, 6.0, -4.0, 1.0])
    ab = np.zeros((5, n))  # upper banded form: ab[4 + i - j, j] = A[i, j]
    ab[4] = 1.0
    k = np.arange(n - 4)
    for a in range(5):
        for b in range(a, 5):
            np.add.at(ab[4 - (b - a)], k + b, lam * c[a] * c[b])
    return solveh_banded(ab, y)


class Trace:
    def __init__(self, path):
        d = read_trace(path)
        self.t = d["t"]
        ok = ~np.isnan(d["v"])
        tv, v = self.t[ok], d["v"][ok]
        rate = (tv.size - 1) / (tv[-1] - tv[0])
        self.v = CubicSpline(tv, whittaker(v, 10.0 * F_SUPPLY, rate), bc_type="natural")
        self.rows = {c: np.flatnonzero(~np.isnan(d[c])) for c in ("i1", "z")}
        self.data = {c: d[c][self.rows[c]] for c in ("i1", "z")}


def simulate(p, trace):
    """States at every row of the trace, from rest at t0, with lift-off/landing events."""
    R1, l1, R2, l2, m, beta, g = (p[k] for k in ("R1", "l1", "R2", "l2", "m", "beta", "g"))
    a1, a2, b1, b2 = (p[k] for k in ("alpha1", "alpha2", "beta1", "beta2"))
    vfun = trace.v

    def mz(z):
        e1, e2 = a1 * np.exp(-b1 * z), a2 * np.exp(-b2 * z)
        return e1 + e2, -b1 * e1 - b2 * e2

    def rhs(t, x, flying):
        i1, i2, z, zd = x
        zd = zd if flying else 0.0
        M, dM = mz(z)
        e1 = vfun(t) - R1 * i1 - dM * zd * i2
        e2 = -R2 * i2 - dM * zd * i1
        det = l1 * l2 - M * M
        out = [(l2 * e1 - M * e2) / det, (l1 * e2 - M * e1) / det, 0.0, 0.0]
        if flying:
            out[2] = zd
            out[3] = (i1 * i2 * dM - beta * zd) / m - g
        return out

    def liftoff(t, x, flying):
        return m * g - x[0] * x[1] * mz(x[2])[1]

    def landing(t, x, flying):
        return x[2]

    for ev in (liftoff, landing):
        ev.terminal = True
        ev.direction = -1
    t, x, flying = trace.t[0], np.zeros(4), False
    out = np.zeros((trace.t.size, 4))
    done = 1
    atol = RTOL * np.array([10.0, 100.0, 0.1, 1.0])
    while done < trace.t.size:
        sol = solve_ivp(rhs, (t, trace.t[-1]), x, method="LSODA", t_eval=trace.t[done:],
                        events=[landing if flying else liftoff], args=(flying,),
                        rtol=RTOL, atol=atol)
        if sol.status < 0:
            raise RuntimeError(sol.message)
        out[done:done + sol.t.size] = sol.y.T
        done += sol.t.size
        if sol.status == 1:  # an event: switch the contact mode
            t, x = sol.t_events[0][0], sol.y_events[0][0].copy()
            if flying:
                x[2] = x[3] = 0.0
                flying = x[0] * x[1] * mz(0.0)[1] > m * g
            else:
                x[3] = 0.0
                flying = True
    return out


def residuals(theta, traces):
    p = dict(TABLE1)
    for name, th in zip(FREE, theta):
        p[name] = np.exp(th)
    r = []
    for tr in traces:
        x = simulate(p, tr)
        r.append((x[tr.rows["i1"], 0] - tr.data["i1"]) / SIGMA["i1"])
        r.append((x[tr.rows["z"], 2] - tr.data["z"]) / SIGMA["z"])
    return np.concatenate(r)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("traces", nargs="+")
    ap.add_argument("--compare", help="maglev results JSON: evaluate its optimum here too")
    args = ap.parse_args()
    traces = [Trace(p) for p in args.traces]
    theta0 = np.log([TABLE1[k] for k in FREE])
    lo, hi = theta0 - np.log(100.0), theta0 + np.log(100.0)
    t0 = time.perf_counter()
    fit = least_squares(residuals, theta0, bounds=(lo, hi), args=(traces,), method="trf",
                        jac="2-point", diff_step=1e-3, ftol=1e-8, xtol=1e-8, gtol=1e-10)
    wall = time.perf_counter() - t0
    result = {
        "wall_seconds": wall,
        "final_cost": float(fit.cost),
        "initial_cost": float(0.5 * np.sum(residuals(theta0, traces) ** 2)),
        "status": int(fit.status),
        "message": fit.message,
        "nfev": int(fit.nfev),
        "njev": int(fit.njev) if fit.njev is not None else None,
        "parameters": {k: float(np.exp(v)) for k, v in zip(FREE, fit.x)},
    }
    if args.compare:
        with open(args.compare) as f:
            mj = json.load(f)
        theta_m = np.log([mj["parameters"][k]["value"] for k in FREE])
        result["maglev_optimum_cost_here"] = float(0.5 * np.sum(residuals(theta_m, traces) ** 2))
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
