#!/usr/bin/env bash
# ThreadSanitizer pass over the facade in threads: builds the libraries and the facade tests
# with clang -fsanitize=thread into build-tsan and runs the FacadeThreads tests (4 threads x
# 2 facades, on a shared cloud and on clouds of their own, labels compared with the sequential
# run; tests/pcl/test_facade_threads.cpp). Any report fails the script.
#
# LibTorch, OpenMP (libgomp), TBB, PCL and yaml-cpp come from Debian and are not built with
# TSan: TSan cannot see the synchronisation inside them, so scripts/tsan_suppressions.txt
# suppresses the reports with a frame inside them (race:) and the interceptors they call
# (called_from_lib:). Races between accesses made by our code outside those libraries are still
# reported. See docs/hardening.md, "Threads".
#
# Usage: scripts/tsan.sh [build-dir]   (TSAN_GTEST_FILTER overrides the test selection)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build-tsan}"
command -v clang++ >/dev/null || { echo "tsan.sh: clang++ not found (apt-get install clang)" >&2; exit 1; }
flags="-fsanitize=thread -g -O1 -fno-omit-frame-pointer"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread \
  -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread -DPCL_SMAC_BUILD_BENCHMARKS=OFF >/dev/null
# The options hold for the build too: CTest's test discovery runs the test program at link time.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$here/scripts/tsan_suppressions.txt:${TSAN_OPTIONS:-}"
export OMP_NUM_THREADS=1
cmake --build "$build" --target pcl_smac_pcl_tests -j "$(nproc)"
# TSan's shadow memory needs the classic address layout: without ASLR (setarch -R) it also
# runs on kernels whose mmap randomisation it does not expect.
setarch "$(uname -m)" -R "$build/tests/pcl_smac_pcl_tests" --gtest_filter="${TSAN_GTEST_FILTER:-FacadeThreads.*}"
echo "tsan: no race reported"
