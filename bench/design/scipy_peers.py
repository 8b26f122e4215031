#!/usr/bin/python3
"""SciPy peers for bench/design, each in its best honest configuration, on the objective and bounds
of `maglev design` (spectral abscissa of the true closed-loop modes of the tuned-LC polynomial, as
derived in docs/tuned_lc.md, the spurious root -1/T removed; K_p in [0, 20], log10 T in [-4, 0],
n integer in [2, 20]; both signs). Prints one JSON line per peer, each the best of `repeats` runs.

  de-tight     differential_evolution, tol 1e-8, polish, integrality for n (the original peer)
  de-default   differential_evolution with its default tol (0.01), vectorised: the population's
               polynomials built with array operations and their roots from one batched eigvals
  de-workers   differential_evolution, default tol, workers=2 (two processes)
  direct       scipy.optimize.direct (locally biased DIRECT, the algorithm maglev uses) over
               (K_p, log10 T) for every n with maglev's budget (150 evaluations per n), then
               Nelder-Mead polish of the three best n (maglev: Subplex)

Usage: scipy_peers.py MODEL.toml PEER [REPEATS]"""
import json, sys, time, tomllib
import numpy as np
from scipy.optimize import differential_evolution, direct, minimize

BOUNDS = [(0.0, 20.0), (-4.0, 0.0), (2, 20)]


def load(path):
    with open(path, "rb") as f:
        d = tomllib.load(f)
    c, ind, mech = d["circuit"], d["inductance"], d["mechanics"]
    w = 2 * np.pi * c["f"]
    Le, Kx, K2x = ind["L_e"], ind["K_x"], ind["K_2x"]
    rho = 1 / (c["C"] * w) - Le * w
    Ae = c["E"] * c["R"] / (rho**2 + c["R"]**2)
    Be = c["E"] * rho / (rho**2 + c["R"]**2)
    return dict(w=w, Le=Le, Kx=Kx, K2x=K2x, R=c["R"], rho=rho, Ae=Ae, Be=Be, m=mech["m"], Ks=mech["K_s"])


def conv(a, b):
    """Products of batches of ascending polynomials: a (S, m), b (S, k) -> (S, m + k - 1)."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1))
    for j in range(b.shape[1]):
        out[:, j:j + a.shape[1]] += a * b[:, j:j + 1]
    return out


def pad(a, n):
    return np.pad(a, ((0, 0), (0, n - a.shape[1])))


def add(*ps):
    n = max(p.shape[1] for p in ps)
    return sum(pad(p, n) for p in ps)


def abscissa_batch(X, sign, p):
    """X: (3, S) population (K_p, log10 T, n) -> (S,) spectral abscissae (vectorised DE)."""
    X = np.asarray(X, dtype=float)
    if X.ndim == 1:  # the polish calls with one point
        X = X[:, None]
    Kp, T, n = X[0], 10.0 ** X[1], np.round(X[2])
    S = Kp.size
    w, Le, Kx, R, rho, Ae, Be = p["w"], p["Le"], p["Kx"], p["R"], p["rho"], p["Ae"], p["Be"]
    kap = -sign
    const = lambda *c: np.tile(np.array(c, dtype=float), (S, 1))
    Nc, Dc = np.stack([Kp + 1, (Kp + n) * T], 1), np.stack([np.ones(S), T], 1)
    Z = const(rho * w, R, Le)
    a, b = 2 * Le * w, R * w
    c, d, e = -Ae * Kx, 2 * w * Be * Kx, w * w * Ae * Kx
    f, g, h = -Be * Kx, -2 * w * Ae * Kx, w * w * Be * Kx
    sNc = conv(const(0, 1), Nc)
    th = add(conv(Dc, Z), kap * 2 * Ae * sNc)
    chi = add(conv(Dc, const(-b, -a)), kap * 2 * Be * sNc)
    de = conv(Dc, const(e, d, c))
    tau = add(conv(Dc, const(b, a)), kap * 2 * w * Ae * Nc)
    psi = add(conv(Dc, Z), kap * 2 * w * Be * Nc)
    sg = conv(Dc, const(h, g, f))
    gam = add(conv(th, psi), -conv(chi, tau))
    pk = add(conv(de, psi), -conv(chi, sg))
    eta = add(conv(th, sg), -conv(de, tau))
    q1, q2, q3 = Kx * Ae / 2, Kx * Be / 2, p["K2x"] * (Ae**2 + Be**2) / 4
    al = add(conv(const(p["Ks"], 0, p["m"]), gam), -(q1 * pk), -(q2 * eta), -(q3 * gam))
    N = al.shape[1] - 1  # companion matrices of the monic polynomials, one eigvals call
    comp = np.zeros((S, N, N))
    comp[:, 0, :] = -al[:, N - 1::-1] / al[:, N:N + 1]
    comp[:, np.arange(1, N), np.arange(N - 1)] = 1.0
    r = np.linalg.eigvals(comp)
    spurious = np.argmin(np.abs(r + (1 / T)[:, None]), axis=1)
    re = r.real.copy()
    re[np.arange(S), spurious] = -np.inf
    return re.max(axis=1)


def abscissa(x, sign, p):
    return float(abscissa_batch(np.asarray(x, dtype=float)[:, None], sign, p)[0])


def run_de(p, sign, **kw):
    res = differential_evolution(abscissa_batch if kw.get("vectorized") else abscissa, BOUNDS,
                                 args=(sign, p), integrality=[False, False, True], seed=1, **kw)
    return float(res.fun), res.x, int(res.nfev)


def run_direct(p, sign):
    by_n, evaluations = [], 0
    for n in range(2, 21):
        f = lambda u, n=n: abscissa([u[0], u[1], n], sign, p)
        res = direct(f, BOUNDS[:2], maxfun=150, locally_biased=True)
        by_n.append((float(res.fun), n, res.x))
        evaluations += int(res.nfev)
    best = (np.inf, None, None)
    for fun, n, x in sorted(by_n, key=lambda t: t[0])[:3]:
        f = lambda u, n=n: abscissa([np.clip(u[0], 0, 20), np.clip(u[1], -4, 0), n], sign, p)
        res = minimize(f, x, method="Nelder-Mead", options={"xatol": 1e-9, "fatol": 1e-12, "maxfev": 400})
        evaluations += int(res.nfev)
        if min(res.fun, fun) < best[0]:
            u = np.clip(res.x, [0, -4], [20, 0]) if res.fun < fun else x
            best = (min(res.fun, fun), n, u)
    fun, n, u = best
    return fun, np.array([u[0], u[1], n]), evaluations


def main():
    model, peer = sys.argv[1], sys.argv[2]
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    p = load(model)
    configs = {
        "de-tight": lambda s: run_de(p, s, polish=True, tol=1e-8),
        "de-default": lambda s: run_de(p, s, vectorized=True, updating="deferred"),
        "de-workers": lambda s: run_de(p, s, workers=2, updating="deferred"),
        "direct": lambda s: run_direct(p, s),
    }
    best_seconds, by_sign = np.inf, {}
    for _ in range(repeats):
        t0 = time.perf_counter()
        results = {str(s): configs[peer](s) for s in (-1, 1)}
        best_seconds = min(best_seconds, time.perf_counter() - t0)
    for s, (fun, x, nfev) in results.items():
        by_sign[s] = {"spectral_abscissa": fun, "Kp": float(x[0]), "T": float(10 ** x[1]),
                      "n": int(round(x[2])), "evaluations": nfev}
    print(json.dumps({"tool": f"scipy {peer}", "seconds": best_seconds, "repeats": repeats, "by_sign": by_sign}))


if __name__ == "__main__":
    main()
