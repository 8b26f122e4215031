#!/usr/bin/env bash
# maglev simulate against its compiled peer (cvodes_peer.cc: CVODES Adams and BDF in C++ against
# Debian's SUNDIALS, its own code) on 10 s of the Table 1 ring at 120 V, rtol 1e-9, atol 1e-10,
# 5 kHz output, in one run (bench/README.md, "Compiled CVODES peer"):
#   1. the integration alone, in-process, samples kept in memory, best of 20 (simulate_bench's
#      SimulateRing with its trace; the peer's --repeats): on a loaded machine the best of many
#      runs is the one least disturbed;
#   2. the whole process writing the CSV trace, best of 10 (`maglev simulate --out` against
#      `cvodes_peer --out`, the peer writing its numbers with std::to_chars as maglev does, and
#      with printf's %.17g);
#   3. accuracy: every 5 kHz sample of i1 and z of each side against CVODES Adams at rtol 1e-13,
#      and maglev at a tighter rtol until it is at least as accurate as the peer on both
#      channels (the ratio at equal accuracy).
# Usage: compiled_peer.sh [EQUAL_RTOL] (default 7e-10: maglev's rtol for the equal-accuracy run)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
equal_rtol="${1:-7e-10}"
bash "$root/scripts/build.sh" --target simulate_bench --target cvodes_peer --target maglev
cd "$root"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
model=datasets/thomson_ring/maximov2020.toml
echo "load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
m=$("$build/bench/simulate/simulate_bench" "$model" "$work/reference.csv" 1e-9 20)
e=$("$build/bench/simulate/simulate_bench" "$model" "" "$equal_rtol" 20 | grep dop853_trace)
a=$("$build/bench/simulate/cvodes_peer" --method adams --repeats 20 --out "$work/adams.csv")
b=$("$build/bench/simulate/cvodes_peer" --method bdf --repeats 20 --out "$work/bdf.csv")
echo "load average at the end of the in-process runs: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$build" "$work" "$model" "$equal_rtol" "$m" "$e" "$a" "$b" <<'PY'
import subprocess, sys, time
import numpy as np

build, work, model, equal_rtol = sys.argv[1:5]
v = {}
for block in (sys.argv[5], sys.argv[7], sys.argv[8]):  # maglev at rtol 1e-9, the peer's two runs
    for line in block.splitlines():
        k, x = line.split()
        v[k] = float(x)
equal = {k: float(x) for k, x in (l.split() for l in sys.argv[6].splitlines())}
ref = np.loadtxt(f"{work}/reference.csv", delimiter=",")


def errors(path):
    """Largest error of the i1 and z samples of a CSV trace (t,v,i1,i2,z,zdot) vs the reference."""
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    names = lines[0].strip().split(",")
    d = np.loadtxt(lines[1:], delimiter=",")
    t, i1, z = (d[:, names.index(c)] for c in ("t", "i1", "z"))
    if len(d) != len(ref) or np.max(np.abs(t - ref[:, 0])) > 1e-12:
        sys.exit(f"{path}: not the reference's sample times")
    return np.max(np.abs(i1 - ref[:, 1])), np.max(np.abs(z - ref[:, 2]))


def best(cmd, n=10):
    t = 1e30
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        t = min(t, time.perf_counter() - t0)
    return t


maglev = f"{build}/cli/maglev"
peer = f"{build}/bench/simulate/cvodes_peer"
sim = [maglev, "simulate", "--model", model, "--duration", "10", "--rate", "5000", "--atol", "1e-10"]
whole = {
    "maglev": best(sim + ["--rtol", "1e-9", "--out", f"{work}/maglev.csv"]),
    f"maglev rtol {equal_rtol}": best(sim + ["--rtol", equal_rtol, "--out", f"{work}/maglev_equal.csv"]),
    "peer adams": best([peer, "--method", "adams", "--out", f"{work}/adams.csv"]),
    "peer adams printf": best([peer, "--method", "adams", "--format", "printf", "--out", f"{work}/adams_printf.csv"]),
    "peer bdf": best([peer, "--method", "bdf", "--out", f"{work}/bdf.csv"]),
    "maglev --version": best([maglev, "--version"]),
}
err = {
    "maglev": errors(f"{work}/maglev.csv"),
    f"maglev rtol {equal_rtol}": errors(f"{work}/maglev_equal.csv"),
    "peer adams": errors(f"{work}/adams.csv"),
    "peer bdf": errors(f"{work}/bdf.csv"),
}
inproc = {
    "maglev": v["maglev_dop853_trace_seconds"],
    f"maglev rtol {equal_rtol}": equal["maglev_dop853_trace_seconds"],
    "peer adams": v["peer_adams_integration_seconds"],
    "peer bdf": v["peer_bdf_integration_seconds"],
}
steps = {"maglev": v["maglev_dop853_trace_steps"], f"maglev rtol {equal_rtol}": equal["maglev_dop853_trace_steps"],
         "peer adams": v["peer_adams_steps"], "peer bdf": v["peer_bdf_steps"]}
print(f"{'':24s} {'steps':>7s} {'integration':>12s} {'whole process':>14s} {'max err i1 [A]':>15s} {'max err z [m]':>14s}")
for k in inproc:
    print(f"{k:24s} {steps[k]:7.0f} {inproc[k]:11.4f}s {whole[k]:13.4f}s {err[k][0]:15.2e} {err[k][1]:14.2e}")
print(f"{'peer adams, %.17g':24s} {'':7s} {'':12s} {whole['peer adams printf']:13.4f}s")
print(f"process start (maglev --version): {whole['maglev --version']:.4f} s")
print(f"mean height: maglev {v['maglev_dop853_trace_mean_height']:.13f} m, peer adams {v['peer_adams_mean_height']:.13f} m, "
      f"reference {v['reference_mean_height']:.13f} m")
eq = f"maglev rtol {equal_rtol}"
as_accurate = err[eq][0] <= err["peer adams"][0] and err[eq][1] <= err["peer adams"][1]
print(f"maglev at rtol {equal_rtol} is {'at least as accurate as' if as_accurate else 'LESS ACCURATE than'} "
      f"the peer on both channels")
for name, t in (("integration alone", inproc), ("whole process", whole)):
    print(f"ratio peer adams / maglev, {name}: {t['peer adams'] / t['maglev']:.1f}x at the same rtol, "
          f"{t['peer adams'] / t[eq]:.1f}x at equal accuracy; peer bdf / maglev: {t['peer bdf'] / t['maglev']:.1f}x")
print(f"ratio with the peer writing %.17g, whole process: {whole['peer adams printf'] / whole['maglev']:.1f}x")
print(f"target 10x (integration alone, equal accuracy): {'met' if inproc['peer adams'] / inproc[eq] >= 10 else 'NOT met'}")
PY
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
