#!/usr/bin/env bash
# Mutual-inductance benchmark: maglev's 301-point M(z) curve (air + core, z = 0 ... 0.3 m, rel_tol 1e-9)
# for datasets/thomson_ring/maximov2020_geometry.toml, and the air part beside the careful SciPy
# peer (air_scipy.py: the filament formula over both sections, axial box-box convolution done
# analytically, a graded fixed-order Gauss-Legendre rule chosen once at contact z = 0 to 1e-9,
# all 301 z in one vectorised pass). Checks agreement of M_air to 1e-8 relative at every z,
# prints both times (best of 3 each) and the ratio. Not part of the CI tests.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh" --target inductance_bench
cd "$root"
geometry=datasets/thomson_ring/maximov2020_geometry.toml
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
m=$("$build/bench/inductance/inductance_bench" "$geometry" "$tmp/maglev_air.txt")
zs=$(cut -d' ' -f1 "$tmp/maglev_air.txt")
# shellcheck disable=SC2086
/usr/bin/python3 bench/inductance/air_scipy.py "$geometry" $zs --rtol 1e-9 > "$tmp/scipy_air.txt"
echo "$m"
grep scipy_seconds "$tmp/scipy_air.txt"
/usr/bin/python3 - "$tmp/maglev_air.txt" "$tmp/scipy_air.txt" "$m" <<'PY'
import sys
maglev = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
scipy, t_scipy = [], None
for line in open(sys.argv[2]):
    parts = line.split()
    if parts[0] == "scipy_seconds":
        t_scipy = float(parts[1])
    else:
        scipy.append((float(parts[0]), float(parts[1]), int(parts[2])))
vals = dict(l.split() for l in sys.argv[3].splitlines())
worst = max(abs(a[1] - b[1]) / abs(a[1]) for a, b in zip(maglev, scipy))
at = max(zip(maglev, scipy), key=lambda p: abs(p[0][1] - p[1][1]) / abs(p[0][1]))[0][0]
print(f"M_air max relative difference {worst:.2e} (at z = {at:g} m; "
      f"{'agree' if worst <= 1e-8 else 'DISAGREE'} to 1e-8); SciPy rule level n = {max(s[2] for s in scipy)} (chosen at z = 0)")
t_full, t_air = float(vals["maglev_seconds"]), float(vals["maglev_air_seconds"])
print(f"whole curve (air + core) {t_full:.3f} s ({'under' if t_full < 1 else 'OVER'} 1 s)")
print(f"air part: maglev {t_air:.4f} s, SciPy {t_scipy:.4f} s, ratio {t_scipy / t_air:.1f}x")
sys.exit(0 if worst <= 1e-8 else 1)
PY
