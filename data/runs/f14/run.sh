#!/bin/bash
# Run f14: f12 final (the shipped sim_only.smac) continued 4,000 steps on the simulator of f12 plus the fitted
# remission fall-off with range (sensor from smac_fit_sensor ... --remission-by-range --sim-scans 100; data/runs/f14/sensor.yaml).
# A measurement of the fall-off on the real frames; the shipped sensor file does not carry the fall-off.
# The model is final.smac, fixed before any score.
set -e
cd /work/main
B=/work/runs/bin_o
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 1 $B/smac_train --out /work/runs/f14 --init /work/runs/f12_final.smac --sensor /work/runs/hdl64_1024_fo2.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 19 > /work/runs/f14.train.log 2>&1
taskset -c 1 $B/smac_score_model /work/runs/f14/final.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f14/real_final.txt 2>&1
taskset -c 1 $B/smac_score_model /work/runs/f14/final.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f14/select_final.txt 2>&1
taskset -c 1 $B/smac_score_model /work/runs/f12_final.smac --sim 50 --sim-seed 1000000010 --threads 1 --sim-sensor /work/runs/hdl64_1024_fo2.yaml > /work/runs/f14/select_f12_on_this_sim.txt 2>&1
echo done > /work/runs/f14.done
