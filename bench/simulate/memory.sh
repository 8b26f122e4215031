#!/usr/bin/env bash
# Peak memory of `maglev simulate --out` against the simulated duration (1, 10, 100 s of the
# Table 1 ring at 5 kHz, the default rtol), measured by /usr/bin/time -v (maximum resident set
# size); target: 100 s in at most 30 MB, i.e. flat in the duration (bench/README.md). With a
# second binary (e.g. a build before issue 33), the same runs of it beside.
# Usage: memory.sh [MAGLEV [OTHER_MAGLEV]]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
maglev="${1:-${MAGLEV_BUILD_DIR:-$root/build}/cli/maglev}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-10s %-8s %10s %12s %10s\n' binary duration wall "peak RSS" rows
for binary in "$maglev" ${2:+"$2"}; do
  for duration in 1 10 100; do
    /usr/bin/time -v "$binary" simulate --model "$root/datasets/thomson_ring/maximov2020.toml" \
      --duration "$duration" --force --out "$work/trace.csv" > /dev/null 2> "$work/time.txt"
    rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time.txt")
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$work/time.txt")
    rows=$(($(grep -vc '^#' "$work/trace.csv") - 1))
    printf '%-10s %-8s %10s %9.1f MB %10d\n' "$([ "$binary" = "$maglev" ] && echo this || echo other)" \
      "$duration s" "$wall" "$(echo "$rss / 1024" | bc -l)" "$rows"
  done
done
