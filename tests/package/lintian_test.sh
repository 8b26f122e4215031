#!/usr/bin/env bash
# lintian on the packages deb_test.sh made: no error (E) and no warning (W); informational tags
# (I) are printed only. Exit 77 (ctest: skipped) without lintian.
# Usage: lintian_test.sh <build dir>
set -euo pipefail
build=$1
if ! command -v lintian > /dev/null; then
  echo "lintian_test: skipped: lintian not installed (Debian: apt-get install lintian, scripts/setup.sh --tests)"
  exit 77
fi
debs=("$build"/package-test/deb/*.deb)
[ -e "${debs[0]}" ] || { echo "lintian_test: no packages in $build/package-test/deb (deb_test.sh makes them)" >&2; exit 1; }
report=$(lintian --tag-display-limit 0 "${debs[@]}" 2>&1 || true)
echo "$report"
errors=$(grep -E '^(E|W): ' <<< "$report" || true)
[ -z "$errors" ] || { echo "lintian_test: errors and warnings:" >&2; echo "$errors" >&2; exit 1; }
echo "lintian_test: OK"
