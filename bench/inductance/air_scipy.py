#!/usr/bin/python3
"""Peer baseline: the air part of the coil-ring mutual inductance (eq 9 of seed 000) by
plain 4-D Gauss-Legendre quadrature of Maxwell's filament formula (K/E form, scipy.special.ellipk
and ellipe) over both rectangular cross-sections. For each z the order n per dimension is raised
through 8, 12, 16, 24, 32, 48, 64, 96 until two successive orders agree to --rtol; the last value
is reported with the order used. Prints "z M_air n" lines and "scipy_seconds T" (the time of the
quadratures only, imports and file reading excluded).

usage: /usr/bin/python3 air_scipy.py GEOMETRY.toml Z1 [Z2 ...] [--rtol 1e-9]
"""
import sys
import time
import tomllib

import numpy as np
from scipy.special import ellipe, ellipk

MU0 = 4e-7 * np.pi
ORDERS = (8, 12, 16, 24, 32, 48, 64, 96)


def nodes(lo, hi, n):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (lo + hi) + 0.5 * (hi - lo) * x, 0.5 * (hi - lo) * w


def air(g, z, n):
    c, r = g["coil"], g["ring"]
    ra, wra = nodes(c["a"], c["a"] + c["h_a"], n)
    rb, wrb = nodes(r["b"], r["b"] + r["h_b"], n)
    za, wza = nodes(-c["w_a"], 0.0, n)
    zb, wzb = nodes(z, z + r["w_b"], n)
    A = ra[:, None, None, None]
    B = rb[None, :, None, None]
    D = zb[None, None, None, :] - za[None, None, :, None]
    m = 4.0 * A * B / ((A + B) ** 2 + D ** 2)  # parameter m = k^2 of eq 10
    k = np.sqrt(m)
    f = MU0 * np.sqrt(A * B) * ((2.0 / k - k) * ellipk(m) - 2.0 / k * ellipe(m))
    W = (wra[:, None, None, None] * wrb[None, :, None, None] * wza[None, None, :, None]
         * wzb[None, None, None, :])
    turns = c["N_a"] * r.get("N_b", 1.0)
    return turns * np.sum(W * f) / (c["h_a"] * c["w_a"] * r["h_b"] * r["w_b"])


def main(argv):
    rtol = 1e-9
    if "--rtol" in argv:
        i = argv.index("--rtol")
        rtol = float(argv[i + 1])
        del argv[i:i + 2]
    with open(argv[1], "rb") as fh:
        g = tomllib.load(fh)
    zs = [float(v) for v in argv[2:]]
    start = time.perf_counter()
    for z in zs:
        prev = None
        for n in ORDERS:
            value = air(g, z, n)
            if prev is not None and abs(value - prev) <= rtol * abs(value):
                break
            prev = value
        print(f"{z:.6f} {value:.17e} {n}")
    print(f"scipy_seconds {time.perf_counter() - start:.6f}")


if __name__ == "__main__":
    main(sys.argv)
