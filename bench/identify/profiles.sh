#!/usr/bin/env bash
# Profile likelihoods on the identify benchmark (issue 13): the run of run.sh (ring, the two
# 2.5 s traces here, eight free parameters, --noise i1=0.05,z=0.001, one start) with
# --profile all --profile-points POINTS (points per side up to the threshold, so about
# 2 POINTS + 2 per parameter; default 10: ~20 per parameter). With a peer binary (e.g. a build
# from before a change) both run side by side: wall and CPU time (/usr/bin/time), the profiles'
# own seconds and re-optimisations, their ratios, and how far the likelihood-ratio intervals
# and verdicts agree (interval ends in units of the Gaussian half-width 1.96 σ̂ on the fit
# coordinate).
# Usage: bench/identify/profiles.sh [maglev [peer-maglev [POINTS]]]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
maglev="${1:-$build/cli/maglev}"
peer="${2:-}"
points="${3:-10}"
[ -n "${1:-}" ] || bash "$root/scripts/build.sh" --target maglev > /dev/null
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

# run NAME BINARY: one identify with all profiles, to $out/NAME.{time,json}.
run() {
  /usr/bin/time -f "%e %U %S" -o "$out/$1.time" "$2" identify --model "$root/datasets/thomson_ring/maximov2020.toml" \
    --trace "$here/traces/switch_on_120V.csv" --trace "$here/traces/switch_on_170V.csv" \
    --free R1,l1,R2,beta,alpha1,alpha2,beta1,beta2 --noise i1=0.05,z=0.001 --starts 1 \
    --profile all --profile-points "$points" --json "$out/$1.json" > "$out/$1.log" 2>&1 ||
    { echo "$1 failed:"; tail -5 "$out/$1.log"; exit 1; }
}
run maglev "$maglev"
[ -z "$peer" ] || run peer "$peer"

/usr/bin/python3 - "$out" "$([ -n "$peer" ] && echo 1 || echo 0)" <<'PY'
import json, math, os, sys
out, with_peer = sys.argv[1], sys.argv[2] == "1"
def load(name):
    wall, user, system = map(float, open(os.path.join(out, name + ".time")).read().split())
    d = json.load(open(os.path.join(out, name + ".json")))
    return wall, user + system, d["profiles"], d
names = ["maglev"] + (["peer"] if with_peer else [])
runs = {n: load(n) for n in names}
for n in names:
    wall, cpu, prof, d = runs[n]
    solves = sum(p["solves"] for p in prof["parameters"])
    npoints = sum(len(p["points"]) for p in prof["parameters"])
    print(f"{n:7s} wall {wall:7.2f} s, CPU {cpu:7.2f} s, profiles {prof['seconds']:7.2f} s, fit "
          f"{d['statistics']['seconds']:.2f} s; {npoints} points, {solves} re-optimisations")
    for p in prof["parameters"]:
        iv = p["interval"]
        ends = ", ".join("open" if e is None else f"{e:.6g}" for e in iv)
        print(f"    {p['name']:7s} [{ends}] {p['verdict']}, {len(p['points'])} points, {p['solves']} solves")
if with_peer:
    (mw, mc, mp, _), (pw, pc, pp, _) = runs["maglev"], runs["peer"]
    print(f"ratio maglev/peer: wall {mw / pw:.3f}, CPU {mc / pc:.3f}, profiles {mp['seconds'] / pp['seconds']:.3f}")
    worst, verdicts = 0.0, True
    for a, b in zip(mp["parameters"], pp["parameters"]):
        verdicts &= a["verdict"] == b["verdict"]
        log = a["coordinate"] == "log"
        theta = (lambda v: math.log(v)) if log else (lambda v: v)
        half = 1.959964 * a["std_error"] / (a["value"] if log else 1.0)
        for x, y in zip(a["interval"], b["interval"]):
            if (x is None) != (y is None):
                verdicts = False
            elif x is not None:
                worst = max(worst, abs(theta(x) - theta(y)) / half)
    print(f"verdicts equal: {'yes' if verdicts else 'NO'}; largest difference of an interval end: "
          f"{worst:.4f} of the Gaussian half-width")
PY
