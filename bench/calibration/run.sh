#!/bin/bash
# Calibration audits: do the reported standard errors and 95 % intervals hold up over many
# simulated experiments from a known truth? Each audit is a program of this folder that prints
# a Markdown table; this script builds and runs every audit listed in `audits` and writes its
# table to bench/calibration/<audit>.md (bench/README.md, "Calibration", quotes them).
#   bash bench/calibration/run.sh [N] [AUDIT...]   N experiments per case (default: 2000 for
#   curve_fits, 200 for trace_fits, whose tuned-LC case alone takes ~15 min, 100 for
#   ball_quantisation), all audits by default
# To add an audit: a program <audit>_calibration (CMake target of this folder) taking N as its
# only argument, or a <audit>.py run with /usr/bin/python3 taking --n N --maglev PATH, and its
# name below.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
audits=(curve_fits trace_fits ball_quantisation)

n="${1:-}"
[ -z "$n" ] || { [[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -ge 10 ]; } || { echo "run.sh: N must be an integer >= 10, got '$n'" >&2; exit 2; }
shift || true
[ $# -gt 0 ] && audits=("$@")

for audit in "${audits[@]}"; do
  if [ -f "$here/$audit.py" ]; then
    bash "$root/scripts/build.sh" --target maglev
    run=(/usr/bin/python3 "$here/$audit.py" --n "${n:-200}" --jobs 2 --maglev "$build/cli/maglev")
  else
    bash "$root/scripts/build.sh" --target "${audit}_calibration"
    default=2000
    [ "$audit" = ball_quantisation ] && default=100
    run=("$build/bench/calibration/${audit}_calibration" "${n:-$default}")
  fi
  start=$(date +%s)
  "${run[@]}" > "$here/$audit.md.tmp"
  mv "$here/$audit.md.tmp" "$here/$audit.md"
  echo "$audit: $(( $(date +%s) - start )) s, table in $here/$audit.md"
done
