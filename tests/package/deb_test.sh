#!/usr/bin/env bash
# `cpack -G DEB` makes a Debian package that installs a working CLI: built from this build,
# checked with dpkg-deb (and lintian if installed), extracted into a scratch root, and the
# extracted `maglev --version` run. Usage: deb_test.sh <build dir> <project version>
set -euo pipefail
build=$1 version=$2
scratch=$build/package-test/deb
rm -rf "$scratch"
mkdir -p "$scratch"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch" > "$scratch/cpack.log"
deb=$(ls "$scratch"/maglev_"$version"_*.deb)
dpkg-deb --info "$deb" > "$scratch/info.txt"
dpkg-deb --contents "$deb" > "$scratch/contents.txt"
cat "$scratch/info.txt"
# The executable's libraries come from dpkg-shlibdeps (Ceres, SUNDIALS, NLopt, ...).
for dep in libceres libsundials-cvodes libnlopt-cxx gnuplot-nox; do
  grep -q "Depends:.*$dep" "$scratch/info.txt" || { echo "deb_test: no dependency on $dep" >&2; exit 1; }
done
for path in ./usr/bin/maglev ./usr/include/maglev/ring/ring_model.h ./usr/lib/cmake/maglev/maglevConfig.cmake; do
  grep -q " $path\$" "$scratch/contents.txt" || { echo "deb_test: $path missing from the package" >&2; exit 1; }
done
if grep -q "ring_dynamics.h" "$scratch/contents.txt"; then
  echo "deb_test: an internal header is packaged" >&2
  exit 1
fi
if command -v lintian > /dev/null; then lintian --no-tag-display-limit "$deb" || true; fi
dpkg-deb -x "$deb" "$scratch/root"
got=$("$scratch/root/usr/bin/maglev" --version)
echo "$got"
[ "$got" = "maglev $version" ] || { echo "deb_test: expected 'maglev $version'" >&2; exit 1; }
