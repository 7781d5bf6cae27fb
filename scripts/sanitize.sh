#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer pass: builds the libraries, the tools and
# their tests with -DPCL_SMAC_SANITIZE=ON into build-asan (gcc by default; CC/CXX choose
# another compiler) and runs ctest there. Any sanitizer report (memory error, leak, UB)
# fails the test that triggered it. See docs/hardening.md for its run time.
#
# Usage: scripts/sanitize.sh [build-dir]
#   SANITIZE_CTEST_ARGS  extra ctest arguments (default: -LE package, i.e. everything but
#                        the installed-package consumer test, which only re-runs CMake)
#   SANITIZE_TARGETS     build targets (default: all test executables and tools)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build-asan}"
"$here/scripts/setup.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCL_SMAC_SANITIZE=ON >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j "$(nproc)" ${SANITIZE_TARGETS:+--target $SANITIZE_TARGETS}
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
# Third-party leaks on failed writes (PCL's PCD writer, VTK's PNG writer): see the file.
export LSAN_OPTIONS="suppressions=$here/scripts/lsan_suppressions.txt:print_suppressions=0:${LSAN_OPTIONS:-}"
# shellcheck disable=SC2086
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" ${SANITIZE_CTEST_ARGS:--LE package}
