#!/usr/bin/env bash
# The installed package (its libraries, headers and CMake files: component dev) works for a
# program outside the tree: `cmake --install` of this build into a scratch prefix, then
# tests/package/consumer configured with find_package(maglev) against that prefix only, built
# and run (it checks published values itself). Every installed header compiles alone, includes
# maglev's headers as <maglev/...>, and is the list docs/library.md documents.
# Usage: consumer_test.sh <build dir> <source dir>
set -euo pipefail
build=$1 source=$2
scratch=$build/package-test/consumer
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" --component dev > "$scratch/install.log"
# Only public headers are installed: an internal one must not be there.
test -f "$scratch/prefix/include/maglev/identify/trace_identification.h"
test ! -e "$scratch/prefix/include/maglev/ring/ring_dynamics.h"
test -f "$scratch/prefix/lib/cmake/maglev/maglevConfig.cmake" ||
  test -f "$scratch/prefix/lib/x86_64-linux-gnu/cmake/maglev/maglevConfig.cmake"
# Each installed header alone: one file that includes only it, the way a consumer writes it.
headers=$(cd "$scratch/prefix/include" && find maglev -name '*.h' | sort)
[ -n "$headers" ]
mkdir -p "$scratch/each_header"
tus=()
while read -r h; do
  tu=$scratch/each_header/$(tr '/.' '__' <<< "$h").cc
  echo "#include <$h>" > "$tu"
  tus+=("$tu")
  # Installed headers name maglev's own headers as <maglev/...> only.
  if grep -nE '#include "(common|io|rig|ring|sim|tuned_lc|ball_levitator|inductance|special|signal|results|identify|design|reports)/' \
      "$scratch/prefix/include/$h"; then
    echo "consumer_test: $h includes a maglev header by its source-tree name" >&2; exit 1
  fi
done <<< "$headers"
# The installed list is the one docs/library.md documents, header by header.
documented=$(grep -oE '`[a-z_]+/[a-z_0-9]+\.h`' "$source/docs/library.md" | tr -d '`' | sed 's|^|maglev/|' | sort -u)
if [ "$documented" != "$headers" ]; then
  echo "consumer_test: docs/library.md and the installed headers differ (< documented, > installed):" >&2
  diff <(echo "$documented") <(echo "$headers") >&2 || true
  exit 1
fi
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$source/tests/package/consumer" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" "-DMAGLEV_HEADER_TUS=$(IFS=';'; echo "${tus[*]}")" "${launcher[@]}" \
  > "$scratch/configure.log"
cmake --build "$scratch/build" -j 2 > "$scratch/build.log" || { cat "$scratch/build.log" >&2; exit 1; }
"$scratch/build/consumer"
