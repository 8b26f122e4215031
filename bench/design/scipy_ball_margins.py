#!/usr/bin/python3
"""SciPy peer of maglev's margins of the ball levitator's sampled-data loop (bench/design): from the
discretised plant and the designed controller that bench_ball_design prints, the loop broken at the
plant input, L(z) = -z^-d K(z) P(z) with P(z) = z^-1 [C Phi_r (zI - Phi)^-1 Gamma + C Gamma_r] and
K(z) = (Kp + Ki Ts/(z - 1) + beta (z - 1)/(z - alpha))/g_c, evaluated with numpy on a uniform grid
of 20000 frequencies over (0, pi/Ts]; crossings refined with scipy.optimize.brentq, the sensitivity
peak with scipy.optimize.minimize_scalar (bounded) around the grid's maximum. The same definitions
as design/frequency_margins.cc, an independent implementation. Prints one JSON line: the figures and the
best of `repeats` timings.

Usage: scipy_ball_margins.py MAGLEV_JSON [REPEATS]"""
import json, sys, time
import numpy as np
from scipy.optimize import brentq, minimize_scalar


def loop_fn(d):
    Phi, Gam = np.array(d["Phi"]), np.array(d["Gamma"])
    PhiR, GamR, C = np.array(d["PhiRead"]), np.array(d["GammaRead"]), np.array(d["C"])
    Ts, Kp, Ki, Kd, Tf, gc, delay = (d[k] for k in ("Ts", "Kp", "Ki", "Kd", "Tf", "calibration_gain", "delay_samples"))
    alpha, beta = Tf / (Tf + Ts), Kd / (Tf + Ts)
    n = Phi.shape[0]

    def L(theta):
        theta = np.atleast_1d(theta)
        z = np.exp(1j * theta)
        M = z[:, None, None] * np.eye(n)[None] - Phi[None]
        s = np.linalg.solve(M, np.broadcast_to(Gam, (theta.size, n))[..., None])[..., 0]
        P = (s @ (C @ PhiR) + C @ GamR) / z
        K = (Kp + Ki * Ts / (z - 1) + beta * (z - 1) / (z - alpha)) / gc
        return -z ** (-delay) * K * P, K

    return L, Ts


def margins(d):
    L, Ts = loop_fn(d)
    theta = np.linspace(np.pi / 20000, np.pi, 20000)
    l, k = L(theta)
    out = {}
    s = 1 / np.abs(1 + l)
    i = int(np.argmax(s))
    res = minimize_scalar(lambda t: -1 / abs(1 + L(t)[0][0]), bounds=(theta[max(i - 1, 0)], theta[min(i + 1, len(theta) - 1)]),
                          method="bounded", options={"xatol": 1e-12})
    out["Ms"] = max(float(-res.fun), float(s[i]))
    gain = np.log(np.abs(l))
    pm, dm = np.inf, np.inf
    for j in np.nonzero(np.sign(gain[:-1]) != np.sign(gain[1:]))[0]:
        t = brentq(lambda t: np.log(abs(L(t)[0][0])), theta[j], theta[j + 1], xtol=1e-14)
        psi = np.angle(L(t)[0][0])
        pm = min(pm, abs((psi + np.pi + np.pi) % (2 * np.pi) - np.pi) * 180 / np.pi)
        dm = min(dm, ((psi - np.pi) % (2 * np.pi)) / (t / Ts))
    out["phase_margin_deg"], out["delay_margin_s"] = pm, dm
    up, down = np.inf, 0.0
    im = l.imag
    for j in np.nonzero(np.sign(im[:-2]) != np.sign(im[1:-1]))[0]:
        t = brentq(lambda t: L(t)[0][0].imag, theta[j], theta[j + 1], xtol=1e-14)
        re = L(t)[0][0].real
        if re < 0:
            kk = -1 / re
            if kk > 1: up = min(up, kk)
            else: down = max(down, kk)
    re = L(np.pi)[0][0].real
    if re < 0:
        kk = -1 / re
        if kk > 1: up = min(up, kk)
        else: down = max(down, kk)
    out["gain_margin_up_db"] = 20 * np.log10(up)
    out["gain_margin_down_db"] = -20 * np.log10(down)
    return out


def main():
    d = json.loads(open(sys.argv[1]).read())["loop"]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = margins(d)
        best = min(best, time.perf_counter() - t0)
    out["tool"], out["seconds"] = "scipy margins", best
    print(json.dumps(out))


if __name__ == "__main__":
    main()
