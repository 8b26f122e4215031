#!/usr/bin/env bash
# Scaling of maglev's costs (issue 13): simulate wall time against the simulated duration; identify
# wall time against the number of traces and their length, on 1 and 2 threads; the peak memory of
# identify on 8 traces of 10 s. The traces are made by `maglev simulate` from Table 1 with seeded
# noise (i1 0.05 A at 5 kHz, z 1 mm at 120 fps), V_rms spread over 110..180 V. Prints a Markdown
# table and writes the numbers to OUT/scaling.json and a plot to OUT/scaling.svg (gnuplot).
# Usage: bench/scaling/run.sh [OUT]   (default: a temporary folder, the table on stdout)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
maglev="$build/cli/maglev"
bash "$root/scripts/build.sh" --target maglev > /dev/null
out="${1:-$(mktemp -d)}"
mkdir -p "$out/traces"
model="$root/datasets/thomson_ring/maximov2020.toml"
free="R1,l1,R2,beta"

# measure NAME COMMAND...: wall seconds and peak RSS (MB) of one run, appended to $out/runs.txt.
measure() {
  local name="$1"; shift
  /usr/bin/time -f "%e %M" -o "$out/time.txt" "$@" > "$out/last.log" 2>&1 ||
    { echo "$name failed:"; tail -5 "$out/last.log"; exit 1; }
  read -r wall kb < "$out/time.txt"
  echo "$name $wall $((kb / 1024))" | tee -a "$out/runs.txt" >&2
}
: > "$out/runs.txt"

for d in 1 10 100; do
  measure "simulate_${d}s" "$maglev" simulate --model "$model" --V-rms 120 --duration "$d" --out "$out/sim.csv"
done

voltages=(120 170 135 155 110 180 145 125)
for length in 0.5 2.5 10; do
  for k in 0 1 2 3 4 5 6 7; do
    "$maglev" simulate --model "$model" --V-rms "${voltages[k]}" --duration "$length" --noise i1=0.05,z=0.001 \
      --seed $((k + 1)) --z-rate 120 --out "$out/traces/${length}s_$k.csv" > /dev/null 2>&1
  done
done
for length in 0.5 2.5 10; do
  for n in 1 2 4 8; do
    args=()
    for ((k = 0; k < n; k++)); do args+=(--trace "$out/traces/${length}s_$k.csv"); done
    for threads in 1 2; do
      measure "identify_${n}x${length}s_t${threads}" "$maglev" identify --model "$model" "${args[@]}" \
        --free "$free" --noise i1=0.05,z=0.001 --threads "$threads" --json "$out/id.json"
    done
  done
done

/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
runs = {}
for line in open(os.path.join(out, "runs.txt")):
    name, wall, mb = line.split()
    runs[name] = (float(wall), int(mb))
json.dump(runs, open(os.path.join(out, "scaling.json"), "w"), indent=1)
print("| simulate duration | wall | peak RSS |\n|---|---|---|")
for d in (1, 10, 100):
    w, m = runs[f"simulate_{d}s"]
    print(f"| {d} s | {w:.2f} s | {m} MB |")
print("\n| traces × length | wall, 1 thread | wall, 2 threads | speed-up | peak RSS (2 threads) |\n|---|---|---|---|---|")
for length in ("0.5", "2.5", "10"):
    for n in (1, 2, 4, 8):
        w1, _ = runs[f"identify_{n}x{length}s_t1"]
        w2, m2 = runs[f"identify_{n}x{length}s_t2"]
        print(f"| {n} × {length} s | {w1:.2f} s | {w2:.2f} s | {w1 / w2:.2f} | {m2} MB |")
peak = runs["identify_8x10s_t2"][1]
print(f"\npeak memory of identify on 8 traces of 10 s: {peak} MB (limit 200 MB: {'met' if peak < 200 else 'MISSED'})")
with open(os.path.join(out, "scaling.dat"), "w") as f:
    for length in ("0.5", "2.5", "10"):
        for n in (1, 2, 4, 8):
            f.write(f"{float(length) * n} {runs[f'identify_{n}x{length}s_t2'][0]} {length}\n")
        f.write("\n\n")
PY
if command -v gnuplot > /dev/null; then
  gnuplot -e "set terminal svg size 640,420; set output '$out/scaling.svg'; set logscale xy;
    set xlabel 'total trace length (traces x length) [s]'; set ylabel 'identify wall time, 2 threads [s]';
    set key left top; plot for [i=0:2] '$out/scaling.dat' index i using 1:2 with linespoints title sprintf('%s s traces', word('0.5 2.5 10', i+1))"
  echo "plot: $out/scaling.svg" >&2
fi
