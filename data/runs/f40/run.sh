#!/bin/bash
# Run f40: f38 final continued 4,000 steps (seed 41) with the projection by laser rows (data/runs/f40/sensor.yaml:
# f38's sensor with laser_rows: true), the simulator that deskews like KITTI, f33's scenes.
# Usage: run.sh CORE [--resume]   (binaries copied to /work/runs/bin4; run from a copy of this script)
set -e
cd /work/main
C=$1; shift 1
B=/work/runs/bin4
O=/work/runs/f40
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out $O --init /work/runs/f38/final.smac --sensor /work/main/data/runs/f40/sensor.yaml \
  --scene /work/main/data/runs/f33/scene.yaml --steps 4000 --lr 0.001 --warmup 100 --threads 1 \
  --val-scans 10 --validate-every 4000 --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed 41 "$@" >> $O.train.log 2>&1
echo done > $O.done
