#!/usr/bin/env bash
# The bundled fleet (datasets/fleet: 6 rigs x 3 dates, rig-04's R1 drifting) end to end, on
# either engine; maglev itself schedules nothing (docs/fleets.md). The one-line run of each:
#   GNU parallel:  parallel --jobs N --halt never < OUT/jobs.txt
#   Slurm:         sbatch --wait OUT/fleet.sbatch      (a job array, one task per line of jobs.txt)
# then           maglev report --fleet --drift-sigma 4 --results OUT/*/*/identify.json --out OUT/fleet.html
# Usage: bash scripts/fleet.sh [--slurm] [--jobs N] [OUT]   (OUT default out/fleet; MAGLEV = the binary)
# Exit status: the fleet report's (1 when a rig drifted, as rig-04 does), or the engine's failure.
# --drift-sigma 4: the 15 steady comparisons (5 rigs x 3 parameters) are N(0, 1) draws, and at
# 3 sigma one of them would be flagged 4 % of the time, at 4 sigma 0.1 %.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
maglev="${MAGLEV:-$root/build/cli/maglev}"
engine=parallel
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --slurm) engine=slurm; shift ;;
    --jobs) jobs="$2"; shift 2 ;;
    -*) echo "fleet.sh: unknown option $1 (usage: fleet.sh [--slurm] [--jobs N] [OUT])" >&2; exit 2 ;;
    *) break ;;
  esac
done
out="$(realpath -m "${1:-$root/out/fleet}")"
mkdir -p "$out"
"$maglev" batch plan "$root/datasets/fleet/fleet.toml" --out "$out" --slurm "$out/fleet.sbatch"
if [ "$engine" = parallel ]; then
  parallel --jobs "$jobs" --halt never < "$out/jobs.txt"
else
  (cd "$out" && sbatch --wait fleet.sbatch)
fi
"$maglev" report --fleet --no-progress --drift-sigma 4 --results "$out"/*/*/identify.json --out "$out/fleet.html"
