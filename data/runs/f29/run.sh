#!/bin/bash
# Runs f29/f30: f23 final continued 4,000 steps, lr 0.001, per-pixel, refitted sensor with per-laser remission gains
# (1024 columns). Usage: f29_run.sh f29|f30 SEED CORE
set -e
cd /work/main
run=$1; seed=$2; C=$3
B=/work/runs/bin_z
S=/work/runs/hdl64_1024_gain.yaml
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out /work/runs/$run --init /work/runs/f23_final.smac --sensor $S \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed $seed > /work/runs/$run.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/$run/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/$run/select_$m.txt 2>&1
done
if [ $run = f29 ]; then
  taskset -c $C $B/smac_score_model /work/runs/f23_final.smac --sim-sensor $S --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/$run/select_f23_on_this_sim.txt 2>&1
fi
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/$run/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/$run/real_$m.txt 2>&1
done
echo done > /work/runs/$run.done
