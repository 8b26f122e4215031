#!/usr/bin/python3
"""Peer baseline: the air part of the coil-ring mutual inductance (eq 9 of seed 000), written the
way a careful SciPy user would: Maxwell's filament formula (K/E form, eq 10) averaged over both
rectangular cross-sections, with one analytic reduction and a fixed-order vectorised rule.

  * Axial: the coil spans za in [-w_a, 0], the ring zb in [z, z + w_b]; the kernel depends on
    d = zb - za only, so the double axial integral is exactly  int f(d) T(d) dd  with T the
    overlap length of the two boxes, a trapezoid in d on [z, z + w_a + w_b] (4-D -> 3-D).
    T is linear on three pieces, split at its kinks z + min(w) and z + max(w).
  * The kernel has a log singularity where the filaments meet: ra = rb and d = 0, i.e. on the
    edge of the domain at contact (z = 0) and within a few mm of it for small z. The near piece
    d in [z, z + min(w)] gets Gauss-Legendre nodes graded towards d = z (t -> t^3); the radii
    are split where the singular line ra = rb enters (the ring's radii at the coil's edges, the
    coil's radii at rb) and graded towards it. The two far pieces (d >= z + min(w)) are smooth:
    plain Gauss-Legendre products.
  * K from scipy.special.ellipkm1(p), p = 1 - k^2 = ((ra-rb)^2 + d^2) / ((ra+rb)^2 + d^2)
    computed without cancellation (the log singularity lives in p -> 0); E from ellipe(1 - p).
  * The rule order is chosen once per run, at the hardest point z = 0 (contact): the level n is
    raised through LEVELS until the rules of two successive levels agree to --rtol there; the
    lower of the two (whose error the difference estimates) then evaluates all z in one
    vectorised pass.

Prints "z M_air n" lines (n: the level used) and "scipy_seconds T": the best of 3 runs of the
order choice plus the evaluation (imports and file reading excluded).

usage: /usr/bin/python3 air_scipy.py GEOMETRY.toml Z1 [Z2 ...] [--rtol 1e-9]
"""
import sys
import time
import tomllib

import numpy as np
from scipy.special import ellipe, ellipkm1

MU0 = 4e-7 * np.pi  # H/m
LEVELS = (8, 10, 12, 14, 16, 20, 24, 32)  # level n: n nodes along d (near) and along ra, n/2 else
GRADING = 3  # t -> t^3 towards the singular end


def gauss(n, lo, hi, cluster=None):
    """n-point Gauss-Legendre nodes and weights on [lo, hi] (lo, hi broadcast, nodes on a new
    last axis), graded by t -> t^GRADING towards lo (cluster="lo") or hi (cluster="hi")."""
    x, w = np.polynomial.legendre.leggauss(n)
    t, wt = 0.5 * (x + 1.0), 0.5 * w
    if cluster is not None:
        t, wt = t ** GRADING, GRADING * t ** (GRADING - 1) * wt
    lo, hi = np.asarray(lo, float)[..., None], np.asarray(hi, float)[..., None]
    if cluster == "hi":
        return hi - (hi - lo) * t, (hi - lo) * wt
    return lo + (hi - lo) * t, (hi - lo) * wt


def filament(ra, rb, d):
    """Mutual inductance of two coaxial circular filaments, H (eq 10, K/E form)."""
    s = (ra + rb) ** 2 + d ** 2
    p = ((ra - rb) ** 2 + d ** 2) / s  # complementary parameter 1 - k^2
    k = np.sqrt(1.0 - p)
    return MU0 * np.sqrt(ra * rb) * ((2.0 / k - k) * ellipkm1(p) - 2.0 / k * ellipe(1.0 - p))


def radial_nodes(c, r, n_ring, n_coil, graded):
    """Flat (ra, rb, weight) over the two radial ranges. graded: split and grade at ra = rb."""
    a0, a1, b0, b1 = c["a"], c["a"] + c["h_a"], r["b"], r["b"] + r["h_b"]
    if not graded:
        ra, wa = gauss(n_coil, a0, a1)
        rb, wb = gauss(n_ring, b0, b1)
        return (np.broadcast_to(ra, (n_ring, n_coil)).ravel(), np.repeat(rb, n_coil),
                np.outer(wb, wa).ravel())
    cuts = sorted({b0, b1} | {e for e in (a0, a1) if b0 < e < b1})
    RA, RB, W = [], [], []
    for lo, hi in zip(cuts[:-1], cuts[1:]):  # ring pieces, graded towards a coil edge
        cluster = "hi" if hi in (a0, a1) else "lo" if lo in (a0, a1) else None
        rb, wb = gauss(n_ring, lo, hi, cluster)
        if a0 < 0.5 * (lo + hi) < a1:  # rb inside the coil's radii: split the coil's at rb
            pieces = [gauss(n_coil, np.full(n_ring, a0), rb, "hi"),
                      gauss(n_coil, rb, np.full(n_ring, a1), "lo")]
        else:  # graded towards the coil edge nearest rb
            pieces = [gauss(n_coil, np.full(n_ring, a0), np.full(n_ring, a1),
                            "lo" if hi <= a0 else "hi")]
        for ra, wa in pieces:
            RA.append(ra.ravel())
            RB.append(np.repeat(rb, n_coil))
            W.append((wa * wb[:, None]).ravel())
    return np.concatenate(RA), np.concatenate(RB), np.concatenate(W)


def air(g, zs, n):
    """M_air(z) at every z (z >= 0: ring above the coil), level-n rule, H."""
    c, r = g["coil"], g["ring"]
    w_short, w_long = sorted((c["w_a"], r["w_b"]))
    zs = np.asarray(zs, float)[:, None]
    total = np.zeros(zs.shape[0])
    # near piece d in [z, z + w_short]: T(d) = d - z, graded towards d = z
    ra, rb, wr = radial_nodes(c, r, n // 2, n, graded=True)
    t, wt = gauss(n, 0.0, w_short, "lo")
    d, wd = zs + t, wt * t  # T(d) = t folded into the weight
    for lo in range(0, zs.shape[0], 16):  # blocks of z: a few MB of temporaries at a time
        f = filament(ra[None, :, None], rb[None, :, None], d[lo:lo + 16, None, :])
        total[lo:lo + 16] = np.einsum("zrd,r,d->z", f, wr, wd)
    # far pieces: d in [z + w_short, z + w_long] (T = w_short), [z + w_long, z + w_a + w_b]
    # (T = z + w_a + w_b - d); smooth, plain Gauss-Legendre
    ra, rb, wr = radial_nodes(c, r, n // 2, n // 2, graded=False)
    t2, wt2 = gauss(n // 2, w_short, w_long)
    t3, wt3 = gauss(n // 2, w_long, w_long + w_short)
    d = zs + np.concatenate([t2, t3])
    wd = np.concatenate([wt2 * w_short, wt3 * (w_long + w_short - t3)])
    f = filament(ra[None, :, None], rb[None, :, None], d[:, None, :])
    total += np.einsum("zrd,r,d->z", f, wr, wd)
    turns = c["N_a"] * r.get("N_b", 1.0)
    return turns * total / (c["h_a"] * c["w_a"] * r["h_b"] * r["w_b"])


def choose_level(g, rtol):
    """The lowest level whose value at contact (z = 0) agrees with the next level's to rtol."""
    prev_n, prev = None, None
    for n in LEVELS:
        value = air(g, [0.0], n)[0]
        if prev is not None and abs(value - prev) <= rtol * abs(value):
            return prev_n
        prev_n, prev = n, value
    raise SystemExit(f"air_scipy: no convergence to {rtol} at z = 0 up to level {LEVELS[-1]}")


def main(argv):
    rtol = 1e-9
    if "--rtol" in argv:
        i = argv.index("--rtol")
        rtol = float(argv[i + 1])
        del argv[i:i + 2]
    with open(argv[1], "rb") as fh:
        g = tomllib.load(fh)
    zs = np.array([float(v) for v in argv[2:]])
    if np.any(zs < 0):
        print(f"air_scipy: z must be >= 0 (ring above the coil), got {zs.min()}", file=sys.stderr)
        sys.exit(2)
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        n = choose_level(g, rtol)
        values = air(g, zs, n)
        best = min(best, time.perf_counter() - start)
    for z, value in zip(zs, values):
        print(f"{z:.6f} {value:.17e} {n}")
    print(f"scipy_seconds {best:.6f}")


if __name__ == "__main__":
    main(sys.argv)
