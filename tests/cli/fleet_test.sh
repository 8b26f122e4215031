#!/usr/bin/env bash
# A small fleet end to end (docs/fleets.md): 3 rigs x 2 runs of synthetic switch-on traces,
# where rig-C's coil resistance R1 rose by 6 % between its runs (a drift) and rig-A and rig-B
# stayed the same; `maglev batch plan` writes the jobs, GNU parallel runs them, and
# `maglev report --fleet` must flag rig-C's R1 (and nothing of rig-A or rig-B) and put rig-C
# first. Expectation: the R1 step of 0.64 Ohm is ~180 sigma of a 0.4 s fit (combined sigma
# ~ 0.004 Ohm); the steady rigs' drifts are N(0, 1) draws (seeded), so |drift| < 4 sigma (P = 0.99994
# each). The traces hold v, i1 and z (i2 is not measured on a real rig).
set -euo pipefail
maglev="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
command -v parallel > /dev/null || { echo "GNU parallel is not installed: run scripts/setup.sh"; exit 1; }

truth="$root/datasets/thomson_ring/traces/truth.toml"
seed=1
for rig in rig-A rig-B rig-C; do
  for run in 2026-12-01 2026-12-08; do
    mkdir -p "$dir/data/$rig/$run"
    model="$truth"
    if [ "$rig" = rig-C ] && [ "$run" = 2026-12-08 ]; then
      sed 's/^R1 = 10.6 /R1 = 11.24/' "$truth" > "$dir/drifted.toml"
      grep -q '^R1 = 11.24' "$dir/drifted.toml"
      model="$dir/drifted.toml"
    fi
    "$maglev" simulate --model "$model" --duration 0.4 --noise i1=0.05,z=0.001 --z-rate 120 --channels v,i1,z \
      --seed $seed --out "$dir/data/$rig/$run/switch_on.csv" > /dev/null
    seed=$((seed + 1))
  done
done

{
  echo "out = \"results\""
  for rig in rig-A rig-B rig-C; do
    printf '[[rig]]\nname = "%s"\nmodel = "%s"\n' "$rig" "$truth"
    for run in 2026-12-01 2026-12-08; do
      printf '[[rig.run]]\nlabel = "%s"\ntraces = ["data/%s/%s/*.csv"]\n' "$run" "$rig" "$run"
    done
  done
  printf '[[command]]\nname = "identify"\nargs = "--free R1,l1 --starts 1 --noise i1=0.05,z=0.001"\n'
} > "$dir/fleet.toml"

"$maglev" batch plan "$dir/fleet.toml" --slurm "$dir/fleet.sbatch"
test "$(wc -l < "$dir/results/jobs.txt")" -eq 6
grep -q '^#SBATCH --array=1-6$' "$dir/fleet.sbatch"
parallel --jobs 2 --halt now,fail=1 < "$dir/results/jobs.txt"
test "$(ls "$dir"/results/*/*/identify.json | wc -l)" -eq 6

set +e
"$maglev" report --fleet --no-progress --drift-sigma 4 --results "$dir"/results/*/*/identify.json \
  --out "$dir/fleet.html" > "$dir/report.out" 2>&1
status=$?
set -e
cat "$dir/report.out"
test $status -eq 1                               # a drift is exit 1
grep -q '^DRIFT rig-C R1' "$dir/report.out"
if grep -q '^DRIFT rig-[AB]' "$dir/report.out"; then echo "a steady rig was flagged"; exit 1; fi
# rig-C is the first row of the fleet table.
first_row=$(sed -n '/id="fleet-table"/,/<\/table>/p' "$dir/fleet.html" | grep -o '<td[^>]*>rig-[ABC]</td>' | head -1)
echo "first row: $first_row"
[[ "$first_row" == *rig-C* ]] || { echo "rig-C is not the first row"; exit 1; }
# Bad manifests are exit 2 naming the file, line and key.
bad() {  # expected message, manifest text
  printf '%s\n' "$2" > "$dir/bad.toml"
  set +e
  out=$("$maglev" batch plan "$dir/bad.toml" 2>&1)
  code=$?
  set -e
  [ $code -eq 2 ] || { echo "exit $code for: $2"; exit 1; }
  [[ "$out" == *"$1"* ]] || { echo "expected '$1' in: $out"; exit 1; }
}
rig='[[rig]]\nname = "a"\nmodel = "'"$truth"'"'
bad "key 'rig[1].run[1].traces': 'none/*.csv' matches no file" "$(printf "$rig"'\n[[rig.run]]\nlabel = "r"\ntraces = "none/*.csv"\n[[command]]\nname = "identify"')"
bad "key 'command[1].name': 'design' cannot run per rig" "$(printf "$rig"'\n[[rig.run]]\nlabel = "r"\ntraces = "data/rig-A/2026-12-01/*.csv"\n[[command]]\nname = "design"')"
bad "key 'rig[1].name': 'a/b' is no plain name" "$(printf '[[rig]]\nname = "a/b"\nmodel = "x"')"
bad "key 'rig[1].modle': unknown key" "$(printf "$rig"'\nmodle = "x"\n[[rig.run]]\nlabel = "r"\ntraces = "data/rig-A/2026-12-01/*.csv"\n[[command]]\nname = "identify"')"
bad "holds a shell metacharacter" "$(printf "$rig"'\n[[rig.run]]\nlabel = "r"\ntraces = "data/rig-A/2026-12-01/*.csv"\n[[command]]\nname = "identify"\nargs = "--free R1; rm x"')"
echo "fleet test: rig-C's R1 drift flagged, rig-A and rig-B steady; bad manifests named"
