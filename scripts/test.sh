#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with ctest.
#   test.sh              Release build in build/ (MAGLEV_BUILD_DIR)
#   test.sh --sanitize   the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer
#                        (CMake option MAGLEV_SANITIZE) in build-sanitize/ (MAGLEV_SANITIZE_BUILD_DIR);
#                        any sanitizer report aborts the process and so fails its test.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "${1:-}" in
  "") ;;
  --sanitize)
    export MAGLEV_BUILD_DIR="${MAGLEV_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
    # RelWithDebInfo: optimised as the shipped build (-O2), with line numbers in the reports.
    # The benchmarks are not part of the suite.
    export MAGLEV_CMAKE_ARGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAGLEV_SANITIZE=ON -DMAGLEV_BUILD_BENCH=OFF"
    # abort_on_error: a report ends the process with SIGABRT, which no test mistakes for the
    # exit status 1 of a failed job; detect_leaks: a leak at exit is a report too.
    export ASAN_OPTIONS="abort_on_error=1:halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
    export UBSAN_OPTIONS="abort_on_error=1:halt_on_error=1:print_stacktrace=1"
    # Read by tests/reports/baseline_test.sh (a smaller workload under the sanitizers).
    export MAGLEV_SANITIZED=1 ;;
  *) echo "usage: $0 [--sanitize]" >&2; exit 2 ;;
esac
bash "$root/scripts/setup.sh" --tests
bash "$root/scripts/build.sh"
cd "${MAGLEV_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "$(nproc)"
