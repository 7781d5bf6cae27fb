#!/bin/bash
# Runs f34a / f34b: f33 final continued 6,000 steps (seed 34) on the shipped simulator, without (a) or with (b)
# the alternation of consecutive firings in the training sensor.
# Usage: run.sh a|b CORE [--resume]   (binaries copied to /work/runs/bin_ac; run from a copy of this script)
set -e
cd /work/main
V=$1; C=$2; shift 2
B=/work/runs/bin_ac
D=/work/main/data/runs/f34
if [ "$V" = a ]; then S=/work/main/data/runs/f33/sensor.yaml; else S=$D/sensor_parity.yaml; fi
O=/work/runs/f34$V
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out $O --init /work/main/data/runs/f33/final.smac --sensor $S \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 6000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 34 "$@" >> $O.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model $O/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > $O/select_$m.txt 2>&1
done
taskset -c $C $B/smac_score_model /work/main/data/runs/f33/final.smac --sim 50 --sim-seed 1000000010 --sim-sensor $S --threads 1 > $O/select_f33_same_scans.txt 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model $O/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > $O/real_$m.txt 2>&1
done
echo done > $O.done
