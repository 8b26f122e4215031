#!/usr/bin/env bash
# maglev identify against its compiled peer (cvodes_identify_peer.cc: CVODES with forward
# sensitivities from ceres::Jet, the event jumps, Ceres' Levenberg-Marquardt; what CasADi's
# cvodes plugin would do) on the identify bench: R1, l1, R2, beta, alpha1, alpha2, beta1, beta2
# free, the two 2.5 s traces of bench/identify/traces, Table 1 start, one start (as run.sh).
# Both sides as whole processes, best of 3 in wall and in CPU time (user + system: the yardstick
# on a loaded machine), the peer's fit alone in-process, both optima under the peer's model at
# its rtol and at rtol 1e-10 (the accurate yardstick), and the ratios (bench/README.md,
# "Compiled CVODES peer").
# Usage: bench/identify/compiled_peer.sh [path/to/maglev]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
maglev="${1:-$build/cli/maglev}"
if [ -n "${1:-}" ]; then bash "$root/scripts/build.sh" --target cvodes_identify_peer; else bash "$root/scripts/build.sh" --target cvodes_identify_peer --target maglev; fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
traces=("$here/traces/switch_on_120V.csv" "$here/traces/switch_on_170V.csv")
echo "load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$maglev" "$build/bench/identify/cvodes_identify_peer" "$root" "$out" "${traces[@]}" <<'PY'
import json, resource, subprocess, sys, time

maglev, peer, root, out = sys.argv[1:5]
traces = sys.argv[5:]
free = ["R1", "l1", "R2", "beta", "alpha1", "alpha2", "beta1", "beta2"]


def cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def best(cmd, n):
    """Best wall and best CPU seconds of n runs, and the last run's output."""
    wall, used, result = 1e30, 1e30, None
    for _ in range(n):
        t0, c0 = time.perf_counter(), cpu()
        result = subprocess.run(cmd, check=True, capture_output=True, text=True)
        wall, used = min(wall, time.perf_counter() - t0), min(used, cpu() - c0)
    return wall, used, result.stdout


cmd = [maglev, "identify", "--model", f"{root}/datasets/thomson_ring/maximov2020.toml"]
for tr in traces:
    cmd += ["--trace", tr]
cmd += ["--free", ",".join(free), "--noise", "i1=0.05,z=0.001", "--starts", "1", "--json", f"{out}/maglev.json"]
maglev_wall, maglev_cpu, _ = best(cmd, 3)
m = json.load(open(f"{out}/maglev.json"))
values = ",".join(repr(m["parameters"][k]["value"]) for k in free)
peer_wall, peer_cpu, text = best([peer, *traces], 3)
p = dict(line.split(maxsplit=1) for line in text.splitlines())
_, _, text = best([peer, *traces, "--compare", values], 1)
p.update(dict(line.split(maxsplit=1) for line in text.splitlines() if "cost_" in line))
print("%-8s %14s %14s %14s %10s" % ("", "maglev", "+- std error", "peer", "(p-m)/se"))
for k in free:
    q = m["parameters"][k]
    se = q["std_error"]
    pv = float(p["peer_" + k])
    print("%-8s %14.8g %14.3g %14.8g %10.4f" % (k, q["value"], se, pv, (pv - q["value"]) / se))
print("maglev: whole process %.3f s wall, %.3f s CPU (best of 3), %d iterations, final cost %.4f (its own "
      "model, rtol 1e-9)" % (maglev_wall, maglev_cpu, m["termination"]["iterations"], m["statistics"]["final_cost"]))
print("peer:   whole process %.3f s wall, %.3f s CPU (best of 3), fit alone %.3f s wall, %s iterations, final "
      "cost %.4f (%s)" % (peer_wall, peer_cpu, float(p["peer_fit_seconds"]), p["peer_iterations"],
                          float(p["peer_final_cost"]), p["peer_termination"]))
print("under the peer's model at rtol 1e-10: maglev's optimum %.4f, the peer's %.4f (difference %.4f)"
      % (float(p["peer_cost_at_maglev_accurate"]), float(p["peer_cost_own_accurate"]),
         float(p["peer_cost_own_accurate"]) - float(p["peer_cost_at_maglev_accurate"])))
print("ratio peer / maglev, whole process: %.1fx wall, %.1fx CPU" % (peer_wall / maglev_wall, peer_cpu / maglev_cpu))
PY
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
