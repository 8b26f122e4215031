#!/bin/sh
# Gain-design benchmark: maglev's NLopt design against SciPy's peers in their best honest
# configurations (scipy_peers.py), on the same objective and bounds, both signs, each the best of
# 5 runs, in one run on this machine. Usage: bench/design/run.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-${MAGLEV_BUILD_DIR:-$root/build}}
model=$root/datasets/tuned_lc/jin_higuchi1996.toml
MAGLEV_BUILD_DIR="$build" bash "$root/scripts/build.sh" --target bench_design
m=$("$build/bench/design/bench_design" "$model")
peers=""
for peer in de-tight de-default de-workers direct; do
  echo "running scipy $peer (best of 5) ..." >&2
  peers="$peers$(/usr/bin/python3 "$here/scipy_peers.py" "$model" "$peer" 5)
"
done
/usr/bin/python3 - "$m" "$peers" <<'PY'
import json, sys
m = json.loads(sys.argv[1])
peers = [json.loads(line) for line in sys.argv[2].splitlines() if line.strip()]
def row(r):
    cells = " | ".join(f"{r['by_sign'][s]['spectral_abscissa']:+.4f} (Kp {r['by_sign'][s]['Kp']:.3g}, T {r['by_sign'][s]['T']:.4g}, n {r['by_sign'][s]['n']})"
                       for s in ("-1", "1"))
    return f"| {r['tool']} | {r['seconds']:.4f} s | {r['seconds'] / m['seconds']:.1f} | {cells} |"
print("| | best of 5 | time / maglev | sign -1 abscissa [1/s] | sign +1 abscissa [1/s] |")
print("|---|---|---|---|---|")
print(row(m))
for p in peers:
    print(row(p))
best_peer = {s: min(p["by_sign"][s]["spectral_abscissa"] for p in peers) for s in ("-1", "1")}
ok = all(m["by_sign"][s]["spectral_abscissa"] <= best_peer[s] + 1e-6 for s in ("-1", "1"))
fastest = min(peers, key=lambda p: p["seconds"])
print(f"fastest peer: {fastest['tool']}, {fastest['seconds'] / m['seconds']:.1f}x maglev's time")
print("target <= 0.02 s:", "met" if m["seconds"] <= 0.02 else "MISSED", f"({m['seconds'] * 1e3:.1f} ms)")
print("maglev margin at least as good as the best peer's, both signs:", "yes" if ok else "NO")
PY
