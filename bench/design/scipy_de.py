#!/usr/bin/python3
"""SciPy baseline for bench/design: differential_evolution on the same objective and bounds as
`maglev design` (spectral abscissa of the true closed-loop modes of the tuned-LC polynomial, as
derived in docs/tuned_lc.md; K_p in [0, 20], log10 T in [-4, 0], n integer in [2, 20]; both signs).
Reads the model's Table I values from the TOML file. Prints one JSON line."""
import json, sys, time, tomllib
import numpy as np
from numpy.polynomial import polynomial as P
from scipy.optimize import differential_evolution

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

def abscissa(x, sign, p):
    Kp, T, n = x[0], 10.0 ** x[1], round(x[2])
    w, Le, Kx, R, rho, Ae, Be = p["w"], p["Le"], p["Kx"], p["R"], p["rho"], p["Ae"], p["Be"]
    kap = -sign
    Nc, Dc = [Kp + 1, (Kp + n) * T], [1, T]
    Z = [rho * w, R, Le]; a, b = 2 * Le * w, R * w
    c, d, e = -Ae * Kx, 2 * w * Be * Kx, w * w * Ae * Kx
    f, g, h = -Be * Kx, -2 * w * Ae * Kx, w * w * Be * Kx
    mul, add = P.polymul, P.polyadd
    sNc = mul([0, 1], Nc)
    th = add(mul(Dc, Z), kap * 2 * Ae * sNc); chi = add(mul(Dc, [-b, -a]), kap * 2 * Be * sNc)
    de = mul(Dc, [e, d, c])
    tau = add(mul(Dc, [b, a]), kap * 2 * w * Ae * np.array(Nc))
    psi = add(mul(Dc, Z), kap * 2 * w * Be * np.array(Nc)); sg = mul(Dc, [h, g, f])
    gam = P.polysub(mul(th, psi), mul(chi, tau))
    pk = P.polysub(mul(de, psi), mul(chi, sg)); eta = P.polysub(mul(th, sg), mul(de, tau))
    q1, q2, q3 = Kx * Ae / 2, Kx * Be / 2, p["K2x"] * (Ae**2 + Be**2) / 4
    al = P.polysub(mul([p["Ks"], 0, p["m"]], gam), add(add(q1 * pk, q2 * eta), q3 * gam))
    r = P.polyroots(al)
    r = np.delete(r, np.argmin(abs(r + 1 / T)))  # the spurious root -1/T
    return r.real.max()

def main():
    p = load(sys.argv[1])
    out = {"tool": "scipy.optimize.differential_evolution", "by_sign": {}}
    t0 = time.perf_counter()
    for sign in (-1, 1):
        res = differential_evolution(abscissa, [(0, 20), (-4, 0), (2, 20)], args=(sign, p),
                                     integrality=[False, False, True], seed=1, polish=True, tol=1e-8)
        out["by_sign"][str(sign)] = {"spectral_abscissa": float(res.fun), "Kp": float(res.x[0]),
                                     "T": float(10 ** res.x[1]), "n": int(round(res.x[2])),
                                     "evaluations": int(res.nfev)}
    out["seconds"] = time.perf_counter() - t0
    print(json.dumps(out))

if __name__ == "__main__":
    main()
