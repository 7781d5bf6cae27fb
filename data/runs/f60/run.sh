#!/bin/bash
# Run f60: f58's recipe (data/runs/f56/run.sh: the soup J5 continued 2,000 steps at peak lr 0.0005, seed 45,
# --laser-gain-jitter 0.3, laser rows, f33's scenes) with RangeNet++'s cross-entropy class weights
# (--class-weight-power 1: (content + 0.001)^-1 instead of ^-0.5), paired with f58 (same seed, same scans).
# The question: do the rare classes that stay below IoU 0.5 on the real frames (parking, fence, trunk, bicycle,
# traffic-sign) gain from heavier weights without the frequent ones losing?
# Usage: run.sh CORE   (binaries /work/runs/bin6; run from a copy of this script)
set -e
cd /work/main
B=/work/runs/bin6
O=/work/runs/f60
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $1 $B/smac_train --out $O --init /work/runs/g/J5.smac --sensor /work/main/data/runs/f40/sensor.yaml \
  --scene /work/main/data/runs/f33/scene.yaml --steps 2000 --lr 0.0005 --warmup 100 --threads 1 \
  --val-scans 10 --validate-every 2000 --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed 45 \
  --laser-gain-jitter 0.3 --class-weight-power 1 >> $O.train.log 2>&1
echo done > $O.done
