#!/usr/bin/env bash
# Simulation benchmark: maglev vs SciPy solve_ivp(DOP853) on 10 s of the Table 1 ring at 120 V,
# rtol 1e-9, atol 1e-10. Checks agreement of the final mean height to 1e-6 m, prints the ratio,
# then surveys the other SUNDIALS integrators on the same problem (sundials_methods.cc).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh" --target simulate_bench --target sundials_methods
cd "$root"
m=$("$build/bench/simulate/simulate_bench" datasets/thomson_ring/maximov2020.toml)
s=$(/usr/bin/python3 bench/simulate/simulate_scipy.py 3)  # best of 3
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

# How close any SUNDIALS integrator comes: CVODES Adams, ARKODE ERK Fehlberg 13-7-8, and ARKODE
# ERK with DOP853's own tableau (written here from Debian's SciPy, the peer's coefficients).
table="$(mktemp)"
trap 'rm -f "$table"' EXIT
/usr/bin/python3 - > "$table" <<'PY'
import scipy.integrate._ivp.dop853_coefficients as c
for v in list(c.C[:12]) + list(c.A[:12, :12].ravel()) + list(c.B) + list(c.E5[:13]):
    print(repr(float(v)))
PY
survey=$("$build/bench/simulate/sundials_methods" datasets/thomson_ring/maximov2020.toml "$table")
echo "$survey"
/usr/bin/python3 - "$s" "$survey" <<'PY'
import sys
scipy = float(sys.argv[1].split()[1])
lines = sys.argv[2].splitlines()
rhs_ns = float(lines[0].split()[1])
print(f"dense output: i1 every 0.2 ms over the first 1 s vs CVODES Adams rtol 1e-13 "
      f"(reference moves {float(lines[1].split()[1]):.1e} A from rtol 1e-12)")
for line in lines[2:]:
    name, rest = line.split(maxsplit=1)
    f = dict(zip(rest.split()[::2], map(float, rest.split()[1::2])))
    overhead = (f["seconds"] - f["rhs"] * rhs_ns * 1e-9) / f["steps"] * 1e6
    print(f"{name:16s} ratio {scipy / f['seconds']:5.1f}x  steps {int(f['steps']):6d}  "
          f"solver overhead {overhead:.2f} us/step  sampled i1 error {f['sampled_i1_max_error']:.1e} A")
print(f"100x needs <= {scipy / 100 * 1e3:.1f} ms in all")
PY
