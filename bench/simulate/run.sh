#!/usr/bin/env bash
# Issue 2 benchmark: maglev vs SciPy solve_ivp(DOP853) on 10 s of the Table 1 ring at 120 V,
# rtol 1e-9, atol 1e-10. Checks agreement of the final mean height to 1e-6 m, prints the ratio.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh" --target simulate_bench
cd "$root"
m=$("$build/bench/simulate/simulate_bench" datasets/thomson_ring/maximov2020.toml)
s=$(/usr/bin/python3 bench/simulate/simulate_scipy.py 1)
echo "$m"
echo "$s"
/usr/bin/python3 - "$m" "$s" <<'PY'
import sys
vals = {}
for line in (sys.argv[1] + "\n" + sys.argv[2]).splitlines():
    k, v = line.split()
    vals[k] = float(v)
diff = abs(vals["maglev_mean_height"] - vals["scipy_mean_height"])
print(f"mean-height difference {diff:.3e} m ({'agree' if diff <= 1e-6 else 'DISAGREE'} to 1e-6 m)")
print(f"speed ratio scipy/maglev {vals['scipy_seconds'] / vals['maglev_seconds']:.1f}x")
sys.exit(0 if diff <= 1e-6 else 1)
PY
