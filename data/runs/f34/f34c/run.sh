#!/bin/bash
# Run f34c: f33 final continued 4,000 steps (seed 35) on f33's training sensor; then soup3 and its scores.
# Usage: run.sh CORE   (binaries in /work/runs/bin_ad; run from a copy of this script)
set -e
cd /work/main
C=$1
B=/work/runs/bin_ad
O=/work/runs/f34c
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out $O --init /work/main/data/runs/f33/final.smac --sensor /work/main/data/runs/f33/sensor.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 4000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 35 >> $O.train.log 2>&1
taskset -c $C $B/smac_average_models /work/main/data/runs/f33/final.smac /work/main/data/runs/f34/f34a/final.smac $O/final.smac --out $O/soup3.smac
echo trained > $O.done
