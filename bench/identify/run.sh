#!/bin/bash
# Identification benchmark: identify R1, l1, R2, beta, alpha1, alpha2, beta1, beta2 (l2 fixed) from
# the two 2.5 s synthetic switch-on traces in bench/identify/traces (V_rms 120 and 170 V; i1 and v
# at 5 kHz, z at 120 fps, with noise), starting from Table 1 -- with maglev and with the SciPy
# peer (identify_scipy.py: least_squares + solve_ivp, same model, data, weights, start and
# stopping tolerances), then the Octave peer when octave is installed (identify_octave.m).
# Prints both wall times, both final costs, the cost of maglev's optimum under the SciPy
# model, and the speed ratio. First, the gradient alone: the ring's forward sensitivities with
# DOP853 and with CVODES at several rtol (sensitivity_integrators; skipped when a maglev binary
# is given and the build folder has no such program). Usage: bench/identify/run.sh [path/to/maglev]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
maglev="${1:-$build/cli/maglev}"
[ -n "${1:-}" ] || bash "$root/scripts/build.sh" --target maglev sensitivity_integrators
if [ -x "$build/bench/identify/sensitivity_integrators" ]; then
  echo "== the gradient: one 2.5 s switch-on, 8 sensitivity columns, best of 5"
  "$build/bench/identify/sensitivity_integrators" "$root/datasets/thomson_ring/maximov2020.toml"
fi
traces="$here/traces"  # the former synthetic traces, kept for comparable figures (bench/README.md)
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
free="R1,l1,R2,beta,alpha1,alpha2,beta1,beta2"

start=$(date +%s.%N)
"$maglev" identify --model "$root/datasets/thomson_ring/maximov2020.toml" \
  --trace "$traces/switch_on_120V.csv" --trace "$traces/switch_on_170V.csv" \
  --free "$free" --noise i1=0.05,z=0.001 --starts 1 --json "$out/maglev.json" > "$out/maglev.txt"  # as the SciPy peer
stop=$(date +%s.%N)
maglev_wall=$(/usr/bin/python3 -c "print($stop - $start)")

/usr/bin/python3 "$here/identify_scipy.py" "$traces/switch_on_120V.csv" "$traces/switch_on_170V.csv" \
  --compare "$out/maglev.json" --repeats 3 > "$out/scipy.json"  # best of 3

/usr/bin/python3 - "$out/maglev.json" "$out/scipy.json" "$maglev_wall" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2])); wall = float(sys.argv[3])
free = ["R1", "l1", "R2", "beta", "alpha1", "alpha2", "beta1", "beta2"]
print("%-8s %14s %14s %14s" % ("", "maglev", "+- std error", "scipy"))
for k in free:
    p = m["parameters"][k]
    se = p["std_error"] if p["std_error"] is not None else float("nan")
    print("%-8s %14.6g %14.3g %14.6g" % (k, p["value"], se, s["parameters"][k]))
print("maglev: wall %.3f s (process, incl. loading), fit %.3f s, %d iterations, final cost %.4f"
      % (wall, m["statistics"]["seconds"], m["termination"]["iterations"], m["statistics"]["final_cost"]))
print("scipy:  wall %.3f s (least_squares only, best of %d; %s, %s Jacobian), %d evaluations + %d "
      "Jacobians, final cost %.4f (%s)" % (s["wall_seconds"], s["repeats"], s["method"], s["jacobian"],
      s["nfev"], s["njev"], s["final_cost"], s["message"]))
print("maglev optimum evaluated by the scipy model: cost %.4f" % s["maglev_optimum_cost_here"])
print("speed ratio scipy/maglev: %.1fx" % (s["wall_seconds"] / wall))
PY

# The Octave peer (MATLAB-like): lsqnonlin (octave-optim) around ode45 (identify_octave.m), with
# the SciPy peer's absolute tolerances. A full fit takes far too long on the shared machine: it
# is stopped after OCTAVE_MAX_ITER iterations (default 1) and its time per iteration extrapolated
# to maglev's iteration count (an estimate, printed as such; OCTAVE_MAX_ITER=400 runs it to the end).
if command -v octave > /dev/null; then
  atol=$(/usr/bin/python3 -c "import json, sys; print(','.join(map(repr, json.load(open(sys.argv[1]))['atol'])))" "$out/scipy.json")
  values=$(/usr/bin/python3 -c "import json, sys; p = json.load(open(sys.argv[1]))['parameters']; print(','.join(repr(p[k]['value']) for k in sys.argv[2].split(',')))" "$out/maglev.json" "$free")
  octave --no-gui -q "$here/identify_octave.m" "$traces/switch_on_120V.csv" "$traces/switch_on_170V.csv" \
    "$atol" "$values" "${OCTAVE_MAX_ITER:-1}" > "$out/octave.txt"
  cat "$out/octave.txt"
  /usr/bin/python3 - "$out/maglev.json" "$out/scipy.json" "$out/octave.txt" "$maglev_wall" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2])); wall = float(sys.argv[4])
o = dict(line.split() for line in open(sys.argv[3]) if line.strip())
print("octave model: cost at maglev's optimum %.4f (scipy model %.4f, maglev %.4f)"
      % (float(o["octave_maglev_optimum_cost"]), s["maglev_optimum_cost_here"], m["statistics"]["final_cost"]))
if "octave_lsqnonlin_seconds" in o:
    t, n = float(o["octave_lsqnonlin_seconds"]), int(o["octave_lsqnonlin_iterations"])
    done = int(o["octave_lsqnonlin_exitflag"]) > 0
    it_m = m["termination"]["iterations"]
    print("octave lsqnonlin: %d iterations, %s evaluations, %.1f s, cost %.4f (%s)"
          % (n, o["octave_lsqnonlin_evaluations"], t, float(o["octave_lsqnonlin_cost"]),
             "converged" if done else "stopped at the iteration limit"))
    if done:
        print("speed ratio octave/maglev: %.0fx" % (t / wall))
    else:
        est = t / max(n, 1) * it_m
        print("extrapolated to maglev's %d iterations: ~%.0f s, speed ratio octave/maglev ~%.0fx (an estimate)"
              % (it_m, est, est / wall))
PY
else
  echo "octave not found: its lsqnonlin peer is skipped (bash scripts/setup.sh --bench installs it)"
fi
