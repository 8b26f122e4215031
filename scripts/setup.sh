#!/usr/bin/env bash
# Installs the Debian 12 packages maglev needs, only those that are missing. Idempotent.
# `setup.sh --tests` adds what only the test suite needs (headless Chromium for the report
# render test; Slurm and munge for the single-node Slurm test of the fleet path).
# `setup.sh --bench` adds the Octave peers of bench/ (octave: ode45 in bench/simulate;
# octave-optim: lsqnonlin in bench/identify).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libceres-dev libnlopt-cxx-dev libeigen3-dev libboost-dev libsundials-dev libcli11-dev
  libtomlplusplus-dev nlohmann-json3-dev libgtest-dev
  libmatio-dev                          # MATLAB .mat traces (v4, v5, v7.3 through HDF5)
  python3 python3-numpy python3-scipy   # peer baselines in bench/
  gnuplot-nox                           # maglev report draws its plots with gnuplot
  parallel                              # GNU parallel runs the jobs of `maglev batch plan`
  help2man                              # the man pages, made from each command's --help
  zlib1g-dev                            # PNG decoding in the report render test
  pybind11-dev python3-pybind11 python3-dev  # the Python module maglev (docs/python.md)
  python3-pytest                        # its tests (tests/python)
)
if [ "${1:-}" = "--tests" ]; then
  packages+=(chromium)                  # the report render test (headless Chromium)
  packages+=(slurm-wlm munge)           # tests/cli/slurm_test.sh starts a single-node Slurm
  packages+=(lintian)                   # tests/package/lintian_test.sh checks the .deb packages
fi
if [ "${1:-}" = "--bench" ]; then
  packages+=(octave octave-optim)       # the Octave peers of bench/simulate and bench/identify
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "maglev setup: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
