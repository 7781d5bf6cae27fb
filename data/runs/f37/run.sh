#!/bin/bash
# Run f37: f33 final continued 4,000 steps (seed 38) on f33's sensor and scenes with the ego at 0-4 m/s instead of
# 0-12 (smac_train --ego-speed-max 4): the simulated lasers' elevation spread over a sweep is then the real one.
# Usage: run.sh CORE [--resume]   (binaries copied to /work/runs/bin2; run from a copy of this script)
set -e
cd /work/main
C=$1; shift 1
B=/work/runs/bin2
O=/work/runs/f37
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out $O --init /work/main/data/runs/f33/final.smac --sensor /work/main/data/runs/f33/sensor.yaml \
  --scene /work/main/data/runs/f33/scene.yaml --ego-speed-max 4 --steps 4000 --lr 0.001 --warmup 100 --threads 1 \
  --val-scans 10 --validate-every 4000 --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed 38 "$@" >> $O.train.log 2>&1
echo done > $O.done
