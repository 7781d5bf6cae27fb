#!/usr/bin/env bash
# Builds the libFuzzer targets in fuzz/ with clang (-fsanitize=fuzzer,address,undefined)
# into build-fuzz and runs each one for a fixed number of executions or seconds, starting
# from the seed corpus in fuzz/corpus/<target> and the fixed crashes in fuzz/regressions/<target>
# (copied, so the repository stays small). Any crash, leak, timeout, out-of-memory or sanitizer
# report fails the script; the input that caused it is kept in build-fuzz/artifacts/. The last
# line is a summary: "fuzz (MODE): N targets, M executions, F failures".
#
# Usage: scripts/fuzz.sh [--runs N | --seconds S | --deterministic] [--seed S] [--valgrind]
#                        [--build-dir DIR] [--no-build] [target ...]
#   default: --runs 1000000 for every target, run one after the other under nice -n 19, with a
#   random seed (a campaign: each run explores differently).
#   --deterministic: the gating run of CI. Each target gets the number of executions that
#   fuzz/deterministic_runs gives it, seed 1 unless --seed, and a fresh corpus (the seeds and
#   the regressions only). Not reproducible input for input (scratch names, libFuzzer's
#   own state: docs/hardening.md), but a failure keeps its input in artifacts/.
#   --seed S: libFuzzer's -seed (0 = random, the default outside --deterministic).
#   --valgrind: build the targets without sanitizers (build-fuzz-valgrind) and run them under
#   valgrind's memcheck, which also sees out-of-bounds writes inside uninstrumented
#   libraries (PCL, yaml-cpp, LibTorch) that ASan cannot; ~20x slower. The input of a
#   report is the target's scratch file, copied to artifacts/<target>-valgrind-input.
#   fuzz/<target>.options holds extra libFuzzer flags for a target (one per line), and
#   fuzz/<target>.dict a dictionary. FUZZ_NICE sets the niceness of the runs (default 19).
# Example (CI): scripts/fuzz.sh --deterministic
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build-fuzz"
limit=(-runs=1000000)
targets=()
deterministic=0
seed=0
no_build=0
valgrind=0
build_set=0
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) limit=(-runs="$2"); shift 2 ;;
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --deterministic) deterministic=1; shift ;;
    --seed) seed="$2"; shift 2 ;;
    --build-dir) build="$2"; build_set=1; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --valgrind) valgrind=1; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
runner=()
sanitizers=ON
if [ $valgrind -eq 1 ]; then
  command -v valgrind >/dev/null || { echo "fuzz.sh: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
  [ $build_set -eq 0 ] && build="$here/build-fuzz-valgrind"
  runner=(valgrind -q --error-exitcode=99 --exit-on-first-error=yes)
  sanitizers=OFF
fi

if [ $no_build -eq 0 ]; then
  cmake -S "$here" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCL_SMAC_BUILD_FUZZERS=ON -DPCL_SMAC_FUZZ_WITH_SANITIZERS=$sanitizers \
    -DPCL_SMAC_BUILD_TESTS=OFF -DPCL_SMAC_BUILD_TOOLS=OFF >/dev/null
  # Only the named targets when there are some (fuzz_model_file needs all of LibTorch's code).
  build_targets=(pcl_smac_fuzzers)
  [ ${#targets[@]} -gt 0 ] && build_targets=("${targets[@]}")
  nice -n 19 cmake --build "$build" --target "${build_targets[@]}" -j "$(nproc)" >/dev/null
fi

if [ ${#targets[@]} -eq 0 ]; then
  for exe in "$build"/fuzz/fuzz_*; do
    [ -x "$exe" ] && [ -f "$exe" ] && targets+=("$(basename "$exe")")
  done
fi
mkdir -p "$build/artifacts" "$build/logs"
if [ $deterministic -eq 1 ]; then
  [ "$seed" = 0 ] && seed=1
  mode="deterministic, seed $seed"
else
  mode="${limit[0]#-*=} executions per target"
  [ "${limit[0]%%=*}" = -max_total_time ] && mode="${limit[0]#-*=} s per target"
  if [ "$seed" = 0 ]; then mode+=", random seed"; else mode+=", seed $seed"; fi
fi
total_execs=0
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
failed=0
printf '%-26s %12s %8s %10s %s\n' target executions seconds exec/s result
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  runs=("${limit[@]}")
  if [ $deterministic -eq 1 ]; then
    corpus="$build/corpus-deterministic/$t"
    rm -rf "$corpus"
    n=$(awk -v t="$t" '$1 == t { print $2 }' "$here/fuzz/deterministic_runs")
    [ -n "$n" ] || { echo "fuzz.sh: $t has no line in fuzz/deterministic_runs" >&2; exit 1; }
    runs=(-runs="$n")
  fi
  mkdir -p "$corpus"
  seeds=()
  for d in "$here/fuzz/corpus/$t" "$here/fuzz/regressions/$t"; do
    [ -d "$d" ] && seeds+=("$d")
  done
  dict=()
  [ -f "$here/fuzz/$t.dict" ] && dict=(-dict="$here/fuzz/$t.dict")
  [ -f "$here/fuzz/$t.options" ] && mapfile -t -O ${#dict[@]} dict < "$here/fuzz/$t.options"
  log="$build/logs/$t.log"
  start=$(date +%s.%N)
  set +e
  nice -n "${FUZZ_NICE:-19}" "${runner[@]}" "$build/fuzz/$t" "${runs[@]}" -seed="$seed" "${dict[@]}" -rss_limit_mb=2048 -timeout=25 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "$corpus" "${seeds[@]}" >"$log" 2>&1 &
  pid=$!
  wait $pid
  rc=$?
  # valgrind exits at the first error before libFuzzer can save the input: keep the scratch file.
  for f in /dev/shm/pcl_smac_fuzz_"$pid".* /tmp/pcl_smac_fuzz_"$pid".*; do
    [ -f "$f" ] && mv "$f" "$build/artifacts/$t-valgrind-input"
  done
  set -e
  secs=$(echo "$(date +%s.%N) - $start" | bc)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  execs=${execs:-0}
  total_execs=$((total_execs + execs))
  if [ $rc -eq 0 ]; then result=ok; else result="FAILED (rc $rc, see $log)"; failed=$((failed + 1)); fi
  printf '%-26s %12s %8.0f %10.0f %s\n' "$t" "$execs" "$secs" "$(echo "$execs / ($secs + 0.001)" | bc -l)" "$result"
done
echo "fuzz ($mode): ${#targets[@]} targets, $total_execs executions, $failed failures"
[ $failed -eq 0 ]
