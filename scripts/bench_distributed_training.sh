#!/usr/bin/env bash
# Scaling of data-parallel smac_train on this machine (docs/distributed.md): the same
# training (batch 2 per step, cpu preset, 64 x 512 crops) as
#   A: 1 process x 1 thread, batch 2          (core 1)
#   B: 2 processes x 1 thread, batch 1 each   (rank 0 on core 0, rank 1 on core 1)
#   C: 1 process x 2 threads, batch 2         (cores 0 and 1)
# PIN=0,1 puts every process on those cores instead (the kernel balances them).
# Each configuration runs RUNS times (default 3); a run's figure is the wall time per step
# from log.csv between step 10 and the last (start-up excluded) and the CPU time (user +
# sys, all processes of the run) per step. Prints every run and the medians.
# Usage: [RUNS=3] [STEPS=30] [CONFIGS="A B C"] scripts/bench_distributed_training.sh [build-dir]
set -euo pipefail
BUILD=${1:-build}
TRAIN="$BUILD/tools/smac_train"
RUNS=${RUNS:-3}
STEPS=${STEPS:-30}
PORT=${PORT:-29517}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
common=(--steps "$STEPS" --val-scans 0 --log-every 10 --checkpoint-every 100000 --warmup 5 --seed 1)

wall_per_step() {  # seconds per step between step 10 and the last, from log.csv
  awk -F, -v last="$STEPS" '$1 == 10 {a = $NF} $1 == last {b = $NF} END {printf "%.4f", (b - a) / (last - 10)}' "$1/log.csv"
}
cpu_of() { awk '{s += $1 + $2} END {printf "%.2f", s}' "$@"; }

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

run_config() {
  local name=$1 i
  : > "$WORK/$name.wall"
  : > "$WORK/$name.cpu"
  for i in $(seq "$RUNS"); do
    rm -rf "$WORK/run" "$WORK"/time.*
    case $name in
      A) /usr/bin/time -f "%U %S" -o "$WORK/time.0" taskset -c "${PIN:-1}" "$TRAIN" --out "$WORK/run" --batch 2 --threads 1 "${common[@]}" > /dev/null 2>&1 ;;
      B) for r in 0 1; do
           /usr/bin/time -f "%U %S" -o "$WORK/time.$r" taskset -c "${PIN:-$r}" "$TRAIN" --out "$WORK/run" --batch 1 --threads 1 "${common[@]}" \
             --rank $r --world-size 2 --dist-url "tcp://127.0.0.1:$PORT" > /dev/null 2>&1 &
         done
         wait ;;
      C) /usr/bin/time -f "%U %S" -o "$WORK/time.0" taskset -c "${PIN:-0,1}" "$TRAIN" --out "$WORK/run" --batch 2 --threads 2 "${common[@]}" > /dev/null 2>&1 ;;
    esac
    local wall cpu
    wall=$(wall_per_step "$WORK/run")
    cpu=$(cpu_of "$WORK"/time.*)
    echo "$name run $i: $wall s per step wall, $cpu s CPU for the run (load: $(cut -d' ' -f1-3 /proc/loadavg))"
    echo "$wall" >> "$WORK/$name.wall"
    echo "$cpu" >> "$WORK/$name.cpu"
  done
  echo "$name median: $(median < "$WORK/$name.wall") s per step wall, $(median < "$WORK/$name.cpu") s CPU per run of $STEPS steps"
}

for c in ${CONFIGS:-A B C}; do run_config "$c"; done
