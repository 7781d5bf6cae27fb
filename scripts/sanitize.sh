#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer pass: builds the libraries, the tools and
# their tests with -DPCL_SMAC_SANITIZE=ON into build-asan (gcc by default; CC/CXX choose
# another compiler) and runs ctest there. Any sanitizer report (memory error, leak, UB)
# fails the test that triggered it. See docs/hardening.md for its run time.
#
# Usage: scripts/sanitize.sh [build-dir]
#   SANITIZE_CTEST_ARGS  extra ctest arguments (default: everything but the installed-package
#                        consumer test, which only re-runs CMake, and the multi-process
#                        LibTorch runs named below)
#   SANITIZE_TARGETS     build targets (default: all test executables and tools)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build-asan}"
"$here/scripts/setup.sh"
# The benchmarks are not built: no test runs them under the sanitizers (the bad-input matrix
# skips the tools a tree does not have; its benchmark rows run in the Release build).
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCL_SMAC_SANITIZE=ON -DPCL_SMAC_BUILD_BENCHMARKS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j "$(nproc)" ${SANITIZE_TARGETS:+--target $SANITIZE_TARGETS}
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
# Third-party leaks on failed writes (PCL's PCD writer, VTK's PNG writer): see the file.
export LSAN_OPTIONS="suppressions=$here/scripts/lsan_suppressions.txt:print_suppressions=0:${LSAN_OPTIONS:-}"
# Left to the Release pass of scripts/test.sh: the tests that run whole trainings or
# inferences in several processes or threads (two-rank training and its kills, sharded
# inference, network facades in threads). Under the sanitizers they repeat, process after
# process, network code that the single-process tests run instrumented already, and they
# are among the longest tests of the suite (docs/hardening.md, "CI"); threads are
# ThreadSanitizer's job (scripts/tsan.sh).
multi_process='^(DistributedTraining|DistributedKill|SmacInferShards|FacadeThreads)\.'
if [ -n "${SANITIZE_CTEST_ARGS:-}" ]; then
  # shellcheck disable=SC2086
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" $SANITIZE_CTEST_ARGS
else
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE package -E "$multi_process"
fi
