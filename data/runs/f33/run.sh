#!/bin/bash
# Run f33: f30 final continued 4,000 steps on the gains sensor and speckles refitted at 1024.
# Usage: run.sh CORE [--resume]   (binaries copied to /work/runs/bin_ab; run from a copy of this script)
set -e
cd /work/main
C=$1; shift
B=/work/runs/bin_ab
D=/work/main/data/runs/f33
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out /work/runs/f33 --init /work/runs/f30/final.smac --sensor $D/sensor.yaml --scene $D/scene.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 4000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 33 "$@" >> /work/runs/f33.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f33/$m.smac --sim 50 --sim-seed 1000000010 --scene $D/scene.yaml --threads 1 > /work/runs/f33/select_$m.txt 2>&1
done
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f33/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f33/real_$m.txt 2>&1
done
taskset -c $C $B/smac_score_model data/models/default.smac --sim 50 --sim-seed 1000000010 --sim-sensor $D/sensor.yaml --scene $D/scene.yaml --threads 1 > /work/runs/f33/select_f23_same_scans.txt 2>&1
echo done > /work/runs/f33.done
