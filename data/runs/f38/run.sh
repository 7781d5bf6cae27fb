#!/bin/bash
# Run f38: f33 final continued 5,000 steps (seed 39) on the simulator that deskews like KITTI (sweeps start and end
# facing backwards, points in the frame at mid-sweep: the seam behind the vehicle) and on the shipped sensor refitted
# under it (data/runs/f38/sensor.yaml: data/sensors/hdl64.yaml at width 1024), f33's scenes, ego at 0-12 m/s.
# Usage: [RUN=f38 SEED=39 STEPS=5000 INIT=MODEL SENSOR=FILE B=BINARIES] run.sh CORE [--resume]
# (binaries copied to /work/runs/bin3; run from a copy of this script)
set -e
cd /work/main
C=$1; shift 1
B=${B:-/work/runs/bin3}
N=${STEPS:-5000}
O=/work/runs/${RUN:-f38}
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out $O --init ${INIT:-/work/main/data/runs/f33/final.smac} --sensor ${SENSOR:-/work/main/data/runs/f38/sensor.yaml} \
  --scene /work/main/data/runs/f33/scene.yaml --steps $N --lr 0.001 --warmup 100 --threads 1 \
  --val-scans 10 --validate-every $N --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed ${SEED:-39} "$@" >> $O.train.log 2>&1
echo done > $O.done
