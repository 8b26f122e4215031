#!/usr/bin/python3
"""SciPy peer baseline for bench/identify: the fit `maglev identify` does, written the way a
careful SciPy user would -- scipy.optimize.least_squares (trust-region reflective, bounds, 2-point
finite-difference Jacobian) around scipy.integrate.solve_ivp with the same model, events, input
treatment, weights, bounds, start and stopping tolerances:

  * eqs 5-7 of Maximov et al. (2020) with the eq 12 M(z); the ring rests on the coil until the
    instantaneous lifting force i1 i2 M'(z) reaches m g (event), lands inelastically (event);
  * the measured v smoothed by the same zero-phase Whittaker-Henderson smoother (4th
    differences, half-power point at 10 x the supply frequency), then a natural cubic spline;
  * residuals (x(t_k) - y_k) / sigma on i1 and z (sigma given: i1 0.05 A, z 0.001 m);
  * theta = log p, bounds [p0 / 100, p0 * 100], start = the model file (Table 1);
  * rtol 1e-6 and atol_i = rtol x the peak of state i at the start values (maglev's rule);
  * least_squares' ftol, xtol, gtol = maglev's Ceres function, parameter and gradient
    tolerances for the ring (1e-6, 1e-8, 1e-10; see main() for where the definitions differ).

Its best honest configuration (measured, bench/README.md): RK45 (faster than LSODA and DOP853 at
the same rtol, and it reaches maglev's optimum; DOP853 at rtol 1e-6 stops at a worse one); the
right-hand side as scalar math on Python floats, one function per contact mode, v(t) by bisect
and Horner on the spline's own coefficients (SciPy's CubicSpline.__call__ costs more than the
rest of the right-hand side); the best of --repeats runs, time of least_squares only.

Prints one JSON object: wall time, final cost (1/2 sum r^2, the Ceres definition), the fitted
parameters, the absolute tolerances, and (with --compare maglev.json) the cost of maglev's
optimum under this script's model, so that both optima are measured with the same yardstick.
Run: /usr/bin/python3 identify_scipy.py TRACE_120 TRACE_170 [--compare out.json] [--method M]
     [--repeats N] [--time-evaluations N]
"""
import argparse
import json
import math
import time
from bisect import bisect_right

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
        spline = CubicSpline(tv, whittaker(v, 10.0 * F_SUPPLY, rate), bc_type="natural")
        # its pieces as Python floats: knots and the coefficients of h^3, h^2, h, 1
        self.v_pieces = (spline.x.tolist(), *(row.tolist() for row in spline.c),
                         spline.c.shape[1] - 1)
        self.rows = {c: np.flatnonzero(~np.isnan(d[c])) for c in ("i1", "z")}
        self.data = {c: d[c][self.rows[c]] for c in ("i1", "z")}


def state_peaks(traces):
    """|peak| of each state over both traces in a run at the start values (rtol RTOL, atol
    rtol * 1e-3), floored at 1e-3 A, 1e-3 A, 1e-4 m, 1e-3 m/s: maglev's rule for its absolute
    tolerances (src/ring/ring_rig.cc, RingRig::Prepare), atol_i = rtol * peak_i."""
    peak = np.array([1e-3, 1e-3, 1e-4, 1e-3])
    for tr in traces:
        x = simulate(dict(TABLE1), tr, np.full(4, RTOL * 1e-3), "LSODA")
        peak = np.maximum(peak, np.abs(x).max(axis=0))
    return peak


def simulate(p, trace, atol, method):
    """States at every row of the trace, from rest at t0, with lift-off/landing events.
    Right-hand side on Python floats (math, not numpy: 4 states), one function per contact mode;
    the input v(t) from the spline's own piecewise-cubic coefficients (bisect + Horner)."""
    R1, l1, R2, l2, m, beta, g = (p[k] for k in ("R1", "l1", "R2", "l2", "m", "beta", "g"))
    a1, a2, b1, b2 = (p[k] for k in ("alpha1", "alpha2", "beta1", "beta2"))
    knots, c3, c2, c1, c0, last = trace.v_pieces
    exp, bisect = math.exp, bisect_right
    mg = m * g

    def v_of(t):
        k = min(max(bisect(knots, t) - 1, 0), last)
        h = t - knots[k]
        return ((c3[k] * h + c2[k]) * h + c1[k]) * h + c0[k]

    M0, dM0 = a1 + a2, -b1 * a1 - b2 * a2  # eq 12 and its slope at z = 0
    det0 = l1 * l2 - M0 * M0

    def resting(t, x):  # eqs 5-6 with z = dz/dt = 0
        i1, i2 = x[0], x[1]
        e1 = v_of(t) - R1 * i1
        e2 = -R2 * i2
        return [(l2 * e1 - M0 * e2) / det0, (l1 * e2 - M0 * e1) / det0, 0.0, 0.0]

    def flying(t, x):  # eqs 5-7
        i1, i2, z, zd = x
        e1, e2 = a1 * exp(-b1 * z), a2 * exp(-b2 * z)
        M, dM = e1 + e2, -b1 * e1 - b2 * e2
        u1 = v_of(t) - R1 * i1 - dM * zd * i2
        u2 = -R2 * i2 - dM * zd * i1
        det = l1 * l2 - M * M
        return [(l2 * u1 - M * u2) / det, (l1 * u2 - M * u1) / det, zd,
                (i1 * i2 * dM - beta * zd) / m - g]

    def liftoff(t, x):  # the lifting force i1 i2 M'(0) reaches the weight
        return mg - x[0] * x[1] * dM0

    def landing(t, x):
        return x[2]

    for ev in (liftoff, landing):
        ev.terminal = True
        ev.direction = -1
    t, x, is_flying = trace.t[0], np.zeros(4), False
    out = np.zeros((trace.t.size, 4))
    done = 1
    while done < trace.t.size:
        sol = solve_ivp(flying if is_flying else resting, (t, trace.t[-1]), x, method=method,
                        t_eval=trace.t[done:], events=[landing if is_flying else liftoff],
                        rtol=RTOL, atol=atol)
        if sol.status < 0:
            raise RuntimeError(sol.message)
        out[done:done + sol.t.size] = sol.y.T
        done += sol.t.size
        if sol.status == 1:  # an event: switch the contact mode
            t, x = sol.t_events[0][0], sol.y_events[0][0].copy()
            if is_flying:  # inelastic landing; lifts again at once if the force exceeds m g
                x[2] = x[3] = 0.0
                is_flying = x[0] * x[1] * dM0 > mg
            else:
                x[3] = 0.0
                is_flying = True
    return out


def residuals(theta, traces, atol, method):
    p = dict(TABLE1)
    for name, th in zip(FREE, theta):
        p[name] = math.exp(th)
    r = []
    for tr in traces:
        x = simulate(p, tr, atol, method)
        r.append((x[tr.rows["i1"], 0] - tr.data["i1"]) / SIGMA["i1"])
        r.append((x[tr.rows["z"], 2] - tr.data["z"]) / SIGMA["z"])
    return np.concatenate(r)


def simulate_batch(P, trace, atol, method):
    """simulate() for K parameter sets at once (P: name -> array of K values), as one ODE system
    of 4 K states [i1, i2, z, dz/dt] on numpy arrays; each member has its own contact mode and
    its own lift-off/landing event (a restart at each). Returns states (rows, 4, K)."""
    K = next(iter(P.values())).size
    R1, l1, R2, l2, m, beta, g = (P[k] for k in ("R1", "l1", "R2", "l2", "m", "beta", "g"))
    a1, a2, b1, b2 = (P[k] for k in ("alpha1", "alpha2", "beta1", "beta2"))
    knots, c3, c2, c1, c0, last = trace.v_pieces
    mg, dM0 = m * g, -b1 * a1 - b2 * a2
    fly = np.zeros(K)  # 1.0 where the member is flying

    def v_of(t):
        k = min(max(bisect_right(knots, t) - 1, 0), last)
        h = t - knots[k]
        return ((c3[k] * h + c2[k]) * h + c1[k]) * h + c0[k]

    def rhs(t, y):
        i1, i2, z, zd = y[:K], y[K:2 * K], y[2 * K:3 * K], y[3 * K:]
        e1, e2 = a1 * np.exp(-b1 * z), a2 * np.exp(-b2 * z)
        M, dM = e1 + e2, -b1 * e1 - b2 * e2
        w = fly * zd
        u1 = v_of(t) - R1 * i1 - dM * w * i2
        u2 = -R2 * i2 - dM * w * i1
        det = l1 * l2 - M * M
        return np.concatenate(((l2 * u1 - M * u2) / det, (l1 * u2 - M * u1) / det, w,
                               fly * ((i1 * i2 * dM - beta * zd) / m - g)))

    def member_event(k):
        if fly[k]:
            def ev(t, y):  # landing
                return y[2 * K + k]
        else:
            def ev(t, y):  # lift-off
                return mg[k] - y[k] * y[K + k] * dM0[k]
        ev.terminal, ev.direction = True, -1
        return ev

    t, y = trace.t[0], np.zeros(4 * K)
    out = np.zeros((trace.t.size, 4 * K))
    done = 1
    big_atol = np.repeat(atol, K)
    while done < trace.t.size:
        events = [member_event(k) for k in range(K)]
        sol = solve_ivp(rhs, (t, trace.t[-1]), y, method=method, t_eval=trace.t[done:],
                        events=events, rtol=RTOL, atol=big_atol)
        if sol.status < 0:
            raise RuntimeError(sol.message)
        if len(sol.t):  # (no output row between two members' events: solve_ivp gives lists)
            out[done:done + sol.t.size] = sol.y.T
            done += sol.t.size
        if sol.status == 1:
            k = next(j for j, te in enumerate(sol.t_events) if te.size)
            t, y = sol.t_events[k][0], sol.y_events[k][0].copy()
            if fly[k]:  # inelastic landing; lifts again at once if the force exceeds m g
                y[2 * K + k] = y[3 * K + k] = 0.0
                fly[k] = float(y[k] * y[K + k] * dM0[k] > mg[k])
            else:
                y[3 * K + k] = 0.0
                fly[k] = 1.0
            # members whose event falls on the same instant (e.g. beta's perturbation lifts off
            # with theta itself): switch them too, else their crossing is behind the restart
            for j in range(K):
                if not fly[j] and mg[j] - y[j] * y[K + j] * dM0[j] <= 0.0:
                    y[3 * K + j], fly[j] = 0.0, 1.0
                elif fly[j] and y[2 * K + j] <= 0.0 and y[3 * K + j] < 0.0:
                    y[2 * K + j] = y[3 * K + j] = 0.0
                    fly[j] = float(y[j] * y[K + j] * dM0[j] > mg[j])
    return out.reshape(trace.t.size, 4, K)


def jacobian_batch(theta, traces, atol, method, lo, hi):
    """least_squares' "2-point" Jacobian (the same steps: h = 1e-3 sign(theta) max(1, |theta|),
    flipped at a bound), its 8 perturbed parameter sets and theta itself integrated together by
    simulate_batch."""
    h = 1e-3 * np.where(theta >= 0, 1.0, -1.0) * np.maximum(1.0, np.abs(theta))
    h = np.where((theta + h > hi) | (theta + h < lo), -h, h)
    h = (theta + h) - theta
    thetas = np.column_stack([theta] + [theta + h[j] * np.eye(theta.size)[j]
                                        for j in range(theta.size)])  # (8, 9)
    P = {k: np.full(thetas.shape[1], v) for k, v in TABLE1.items()}
    for name, row in zip(FREE, thetas):
        P[name] = np.exp(row)
    cols = []
    for tr in traces:
        x = simulate_batch(P, tr, atol, method)
        cols.append(x[tr.rows["i1"], 0, :] / SIGMA["i1"])
        cols.append(x[tr.rows["z"], 2, :] / SIGMA["z"])
    R = np.concatenate(cols)  # residuals plus data / sigma: the data cancel in the differences
    return (R[:, 1:] - R[:, :1]) / h


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("traces", nargs="+")
    ap.add_argument("--compare", help="maglev results JSON: evaluate its optimum here too")
    ap.add_argument("--method", default="RK45", help="solve_ivp method (default: the fastest "
                    "measured, bench/README.md)")
    ap.add_argument("--jacobian", choices=("batch", "2-point"), default="batch",
                    help="batch: jacobian_batch (the default, faster and more accurate); "
                    "2-point: least_squares' own, one integration per column")
    ap.add_argument("--repeats", type=int, default=3, help="least_squares runs; the best time")
    ap.add_argument("--time-evaluations", type=int, default=0, metavar="N",
                    help="only time N evaluations of the residuals at the start (no fit)")
    args = ap.parse_args()
    traces = [Trace(p) for p in args.traces]
    atol = RTOL * state_peaks(traces)
    theta0 = np.log([TABLE1[k] for k in FREE])
    lo, hi = theta0 - np.log(100.0), theta0 + np.log(100.0)
    fargs = (traces, atol, args.method)
    if args.time_evaluations:
        best = math.inf
        for _ in range(args.time_evaluations):
            t0 = time.perf_counter()
            r0 = residuals(theta0, *fargs)
            best = min(best, time.perf_counter() - t0)
        print(json.dumps({"method": args.method, "evaluation_seconds_best": best,
                          "initial_cost": float(0.5 * r0 @ r0)}))
        return
    # Ceres' stopping rules as maglev sets them for the ring (src/rig/rig.h) mapped one to one:
    # ftol <- function_tolerance 1e-6 (Ceres |dcost|/cost; SciPy dF < ftol F of an accepted step
    # that also had a good model ratio), xtol <- parameter_tolerance 1e-8 (both
    # |dx| < xtol (xtol + |x|)), gtol <- gradient_tolerance 1e-10 (Ceres: max|x - P(x - g)|,
    # SciPy trf: max|g| scaled by the bound distances; equal away from the bounds).
    wall = math.inf
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        if args.jacobian == "batch":
            jac, jac_args = (lambda th, *a: jacobian_batch(th, *a, lo, hi)), dict(args=fargs)
        else:
            jac, jac_args = "2-point", dict(args=fargs, diff_step=1e-3)
        fit = least_squares(residuals, theta0, jac=jac, bounds=(lo, hi), method="trf",
                            ftol=1e-6, xtol=1e-8, gtol=1e-10, **jac_args)
        wall = min(wall, time.perf_counter() - t0)
    result = {
        "method": args.method,
        "jacobian": args.jacobian,
        "wall_seconds": wall,
        "repeats": args.repeats,
        "final_cost": float(fit.cost),
        "initial_cost": float(0.5 * np.sum(residuals(theta0, *fargs) ** 2)),
        "status": int(fit.status),
        "message": fit.message,
        "nfev": int(fit.nfev),
        "njev": int(fit.njev) if fit.njev is not None else None,
        "parameters": {k: float(np.exp(v)) for k, v in zip(FREE, fit.x)},
        "atol": atol.tolist(),
    }
    if args.compare:
        with open(args.compare) as f:
            mj = json.load(f)
        theta_m = np.log([mj["parameters"][k]["value"] for k in FREE])
        result["maglev_optimum_cost_here"] = float(0.5 * np.sum(residuals(theta_m, *fargs) ** 2))
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
