#!/bin/sh
# Gain-design benchmark: maglev's NLopt design against SciPy differential_evolution
# on the same objective and bounds, both signs. Usage: bench/design/run.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-${MAGLEV_BUILD_DIR:-$root/build}}
model=$root/datasets/tuned_lc/jin_higuchi1996.toml
MAGLEV_BUILD_DIR="$build" bash "$root/scripts/build.sh" --target bench_design
m=$("$build/bench/design/bench_design" "$model")
s=$(/usr/bin/python3 "$here/scipy_de.py" "$model")
/usr/bin/python3 - "$m" "$s" <<'PY'
import json, sys
m, s = json.loads(sys.argv[1]), json.loads(sys.argv[2])
print(f"maglev : {m['seconds']:.4f} s")
print(f"scipy  : {s['seconds']:.4f} s   (ratio scipy/maglev = {s['seconds'] / m['seconds']:.1f})")
ok = True
for sign in ("-1", "1"):
    a, b = m["by_sign"][sign], s["by_sign"][sign]
    print(f"sign {sign:>2}: abscissa maglev {a['spectral_abscissa']:+.4f} 1/s (Kp {a['Kp']:.4g}, T {a['T']:.4g}, n {a['n']}, {a['evaluations']} evals)"
          f" | scipy {b['spectral_abscissa']:+.4f} 1/s (Kp {b['Kp']:.4g}, T {b['T']:.4g}, n {b['n']}, {b['evaluations']} evals)")
    ok &= a["spectral_abscissa"] <= b["spectral_abscissa"] + 1e-6
print("target <= 0.2 s:", "met" if m["seconds"] <= 0.2 else "MISSED")
print("maglev margin at least as good as scipy:", "yes" if ok else "NO")
PY
