#!/bin/bash
# Identification benchmark: identify R1, l1, R2, beta, alpha1, alpha2, beta1, beta2 (l2 fixed) from
# the two 2.5 s synthetic switch-on traces in bench/identify/traces (V_rms 120 and 170 V; i1 and v
# at 5 kHz, z at 120 fps, with noise), starting from Table 1 -- with maglev and with the SciPy
# peer (identify_scipy.py: least_squares + solve_ivp, same model, data, weights and start).
# Prints both wall times, both final costs, the cost of maglev's optimum under the SciPy
# model, and the speed ratio. Usage: bench/identify/run.sh [path/to/maglev]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
maglev="${1:-$build/cli/maglev}"
[ -n "${1:-}" ] || bash "$root/scripts/build.sh" --target maglev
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
  --compare "$out/maglev.json" > "$out/scipy.json"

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
print("scipy:  wall %.3f s (least_squares only), %d evaluations, final cost %.4f (%s)"
      % (s["wall_seconds"], s["nfev"], s["final_cost"], s["message"]))
print("maglev optimum evaluated by the scipy model: cost %.4f" % s["maglev_optimum_cost_here"])
print("speed ratio scipy/maglev: %.1fx" % (s["wall_seconds"] / wall))
PY
