#!/usr/bin/env bash
# Simulation benchmark: maglev (DOP853, the default, and CVODES Adams) vs SciPy
# solve_ivp(DOP853) on 10 s of the Table 1 ring at 120 V, rtol 1e-9, atol 1e-10, in one run.
# Two configurations: the 5 kHz trace and the mean height only. Checks that the mean heights
# agree to 1e-6 m and that maglev's 5 kHz samples are no less accurate than SciPy's (both
# against CVODES Adams at rtol 1e-13), prints the ratios, then Octave's ode45 when octave is
# installed (simulate_octave.m), the well-kept explicit integrators (explicit_candidates.cc)
# and the SUNDIALS survey (sundials_methods.cc).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh" --target simulate_bench --target sundials_methods --target explicit_candidates
cd "$root"
reference="$(mktemp)"
table="$(mktemp)"
trap 'rm -f "$reference" "$table"' EXIT
m=$("$build/bench/simulate/simulate_bench" datasets/thomson_ring/maximov2020.toml "$reference")
s=$(/usr/bin/python3 bench/simulate/simulate_scipy.py 3 "$reference")  # best of 3
echo "$m"
echo "$s"
/usr/bin/python3 - "$m" "$s" <<'PY'
import sys
v = {}
for line in (sys.argv[1] + "\n" + sys.argv[2]).splitlines():
    k, x = line.split()
    v[k] = float(x)
ok = True
for config in ("trace", "mean"):
    diff = abs(v[f"maglev_dop853_{config}_mean_height"] - v[f"scipy_{config}_mean_height"])
    ok &= diff <= 1e-6
    print(f"{config}: mean-height difference {diff:.3e} m "
          f"({'agree' if diff <= 1e-6 else 'DISAGREE'} to 1e-6 m); speed ratio scipy/maglev: "
          f"dop853 {v[f'scipy_{config}_seconds'] / v[f'maglev_dop853_{config}_seconds']:.0f}x, "
          f"adams {v[f'scipy_{config}_seconds'] / v[f'maglev_adams_{config}_seconds']:.1f}x")
for name in ("i1", "z"):
    a, b = v[f"maglev_dop853_trace_{name}_max_error"], v[f"scipy_trace_{name}_max_error"]
    good = a <= b * 1.5  # the same method and rtol: equal up to the scatter of round-off
    ok &= good
    print(f"5 kHz {name} max error vs rtol 1e-13: maglev dop853 {a:.2e}, scipy {b:.2e} "
          f"({'no less accurate' if good else 'LESS ACCURATE'})")
sys.exit(0 if ok else 1)
PY

# The Octave peer (MATLAB-like): ode45, Dormand-Prince 5(4), events refined by fzero
# (simulate_octave.m). One run per configuration (each takes minutes).
if command -v octave > /dev/null; then
  o=$(octave --no-gui -q bench/simulate/simulate_octave.m 1 "$reference")
  echo "$o"
  /usr/bin/python3 - "$m" "$o" <<'PY'
import sys
v = {}
for line in (sys.argv[1] + "\n" + sys.argv[2]).splitlines():
    k, x = line.split()
    v[k] = float(x)
ref = v["reference_mean_height"]
for config in ("trace", "mean"):
    print(f"octave {config}: mean height {v[f'octave_{config}_mean_height']:.13f} m (error "
          f"{abs(v[f'octave_{config}_mean_height'] - ref):.1e} m vs the rtol 1e-13 reference, "
          f"maglev dop853 {abs(v[f'maglev_dop853_{config}_mean_height'] - ref):.1e} m); speed ratio "
          f"octave/maglev dop853 {v[f'octave_{config}_seconds'] / v[f'maglev_dop853_{config}_seconds']:.0f}x")
print(f"octave 5 kHz max error vs rtol 1e-13: i1 {v['octave_trace_i1_max_error']:.2e} A, "
      f"z {v['octave_trace_z_max_error']:.2e} m (maglev dop853 {v['maglev_dop853_trace_i1_max_error']:.2e} A, "
      f"{v['maglev_dop853_trace_z_max_error']:.2e} m)")
PY
else
  echo "octave not found: its ode45 peer is skipped (bash scripts/setup.sh --bench installs it)"
fi

# The well-kept explicit integrators (Boost.Odeint; GSL rk8pd when libgsl-dev is installed).
"$build/bench/simulate/explicit_candidates" datasets/thomson_ring/maximov2020.toml

# How close any SUNDIALS integrator comes: CVODES Adams, ARKODE ERK Fehlberg 13-7-8, and ARKODE
# ERK with DOP853's own tableau (written here from Debian's SciPy, the peer's coefficients).
/usr/bin/python3 - > "$table" <<'PY'
import scipy.integrate._ivp.dop853_coefficients as c
for v in list(c.C[:12]) + list(c.A[:12, :12].ravel()) + list(c.B) + list(c.E5[:13]):
    print(repr(float(v)))
PY
survey=$("$build/bench/simulate/sundials_methods" datasets/thomson_ring/maximov2020.toml "$table")
echo "$survey"
/usr/bin/python3 - "$s" "$survey" <<'PY'
import sys
# the survey keeps no 5 kHz trace: compared with SciPy's mean-height-only configuration
scipy = float(dict(l.split() for l in sys.argv[1].splitlines())["scipy_mean_seconds"])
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
