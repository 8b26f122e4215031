#!/usr/bin/env bash
# The main job on the bundled data: installs what is missing, builds, then runs maglev on the
# Table 1 jumping ring of Maximov et al. (2020). Results go to out/ (or $MAGLEV_OUT).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
maglev="${MAGLEV_BUILD_DIR:-$root/build}/src/cli/maglev"
out="${MAGLEV_OUT:-$root/out}"
mkdir -p "$out"
ring="$root/datasets/thomson_ring/maximov2020.toml"

echo "== Equilibrium heights of the Table 1 ring (perturbation eq 44 and exact periodic) =="
"$maglev" equilibrium --model "$ring" --V-rms 120 150 180 --json "$out/equilibrium.json"
"$maglev" equilibrium --model "$ring" --V-rms 120 150 180
echo
echo "== Switch-on transient at 120 V, 2.5 s =="
"$maglev" simulate --model "$ring" --V-rms 120 --duration 2.5 --out "$out/switch_on_120V.csv"
echo
echo "Results are in $out/"
