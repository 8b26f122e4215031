#!/usr/bin/env bash
# Peak memory of `maglev identify` on 8 traces of 10 s (issue 13; the last case of run.sh):
# ring, free R1, l1, R2, beta, i1 at 5 kHz (σ 0.05 A), z at 120 fps (σ 1 mm), traces made by
# `maglev simulate --noise` at V_rms 110..180 V, 2 threads. With a second binary (the peer,
# e.g. a build from before a change) both run side by side on the same traces: peak RSS
# (/usr/bin/time), wall and CPU time, their ratios, and whether the fits agree (optimum, σ̂ and
# correlations to 6 significant digits).
# Usage: bench/scaling/memory.sh [maglev [peer-maglev]] [OUT]   (default: the build's maglev)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
maglev="${1:-$build/cli/maglev}"
peer="${2:-}"
out="${3:-$(mktemp -d)}"
[ -n "${1:-}" ] || bash "$root/scripts/build.sh" --target maglev > /dev/null
mkdir -p "$out/traces"
model="$root/datasets/thomson_ring/maximov2020.toml"
voltages=(120 170 135 155 110 180 145 125)
args=()
for k in 0 1 2 3 4 5 6 7; do
  f="$out/traces/10s_$k.csv"
  [ -f "$f" ] || "$maglev" simulate --model "$model" --V-rms "${voltages[k]}" --duration 10 \
    --noise i1=0.05,z=0.001 --seed $((k + 1)) --z-rate 120 --out "$f" > /dev/null 2>&1
  args+=(--trace "$f")
done

# run NAME BINARY: peak RSS, wall and CPU of one identify, to $out/NAME.{time,json}.
run() {
  /usr/bin/time -f "%M %e %U %S" -o "$out/$1.time" "$2" identify --model "$model" "${args[@]}" \
    --free R1,l1,R2,beta --noise i1=0.05,z=0.001 --threads 2 --json "$out/$1.json" > "$out/$1.log" 2>&1 ||
    { echo "$1 failed:"; tail -5 "$out/$1.log"; exit 1; }
}
run maglev "$maglev"
[ -z "$peer" ] || run peer "$peer"

/usr/bin/python3 - "$out" "$([ -n "$peer" ] && echo 1 || echo 0)" <<'PY'
import json, os, sys
out, with_peer = sys.argv[1], sys.argv[2] == "1"
def figures(name):
    kb, wall, user, system = open(os.path.join(out, name + ".time")).read().split()
    return int(kb) / 1024.0, float(wall), float(user) + float(system)
def fit(name):
    d = json.load(open(os.path.join(out, name + ".json")))
    p = {k: (v["value"], v["std_error"]) for k, v in d["parameters"].items() if v.get("std_error") is not None}
    return d["statistics"]["final_cost"], p, [[round6(x) for x in row] for row in d["correlation"]["matrix"]]
def round6(x):
    return None if x is None else float(f"{x:.6g}")
names = ["maglev"] + (["peer"] if with_peer else [])
for n in names:
    mb, wall, cpu = figures(n)
    print(f"{n:7s} peak RSS {mb:7.1f} MB, wall {wall:7.2f} s, CPU {cpu:7.2f} s, final cost {fit(n)[0]:.6f}")
mb, _, _ = figures("maglev")
print(f"peak memory of identify on 8 traces of 10 s: {mb:.0f} MB (limit 200 MB: {'met' if mb < 200 else 'MISSED'})")
if with_peer:
    (m_mb, m_wall, m_cpu), (p_mb, p_wall, p_cpu) = figures("maglev"), figures("peer")
    print(f"ratio maglev/peer: memory {m_mb / p_mb:.2f}, wall {m_wall / p_wall:.2f}, CPU {m_cpu / p_cpu:.2f}")
    (mc, mp, mr), (pc, pp, pr) = fit("maglev"), fit("peer")
    g = round6
    same = g(mc) == g(pc) and mp.keys() == pp.keys() and mr == pr and all(
        g(mp[k][0]) == g(pp[k][0]) and g(mp[k][1]) == g(pp[k][1]) for k in mp)
    print("fits agree to 6 significant digits (cost, values, std errors, correlations):", "yes" if same else "NO")
    if not same:
        for k in mp:
            print(f"  {k}: {mp[k]} vs {pp.get(k)}")
PY
