#!/bin/sh
# Gain-design benchmark: maglev's NLopt design against SciPy's peers in their best honest
# configurations (scipy_peers.py), on the same objective and bounds, both signs, each the best of
# 5 runs, in one run on this machine; then the ball levitator's design with its default goals
# (bench_ball_design, best of 5) and its loop's margins beside SciPy's (scipy_ball_margins.py).
# Usage: bench/design/run.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-${MAGLEV_BUILD_DIR:-$root/build}}
model=$root/datasets/tuned_lc/jin_higuchi1996.toml
MAGLEV_BUILD_DIR="$build" bash "$root/scripts/build.sh" --target bench_design bench_ball_design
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
print("target <= 0.03 s (margins computed):", "met" if m["seconds"] <= 0.03 else "MISSED", f"({m['seconds'] * 1e3:.1f} ms)",
      "; Ms of sign +1:", m["by_sign"]["1"]["Ms"], f"; one margins computation {m['margins_seconds'] * 1e6:.1f} us")
print("maglev margin at least as good as the best peer's, both signs:", "yes" if ok else "NO")
PY
ball=$root/datasets/ball_levitator/quanser_maglev.toml
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
"$build/bench/design/bench_ball_design" "$ball" > "$tmp"
echo "running scipy ball margins (best of 5) ..." >&2
peer=$(/usr/bin/python3 "$here/scipy_ball_margins.py" "$tmp" 5)
/usr/bin/python3 - "$tmp" "$peer" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
p = json.loads(sys.argv[2])
keys = ("gain_margin_up_db", "gain_margin_down_db", "phase_margin_deg", "delay_margin_s", "Ms")
print()
print(f"ball design (default goals): best of 5 {m['seconds']:.3f} s, {m['evaluations']} evaluations, "
      f"|z| {m['worst_spectral_radius']:.5f}, feasible {m['feasible']}")
print("target <= 0.5 s:", "met" if m["seconds"] <= 0.5 else "MISSED")
print("| | one margins computation | time / maglev | " + " | ".join(keys) + " |")
print("|---|---|---|" + "---|" * len(keys))
print(f"| maglev | {m['margins_seconds'] * 1e6:.1f} us | 1.0 | " + " | ".join(f"{m['margins'][k]:.10g}" for k in keys) + " |")
print(f"| SciPy (numpy grid + brentq) | {p['seconds'] * 1e6:.1f} us | {p['seconds'] / m['margins_seconds']:.0f} | "
      + " | ".join(f"{p[k]:.10g}" for k in keys) + " |")
worst = max(abs(m["margins"][k] - p[k]) / abs(p[k]) for k in keys)
print(f"largest relative difference {worst:.1e}:", "agree" if worst < 1e-6 else "DISAGREE")
PY
