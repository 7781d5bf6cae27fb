#!/bin/bash
# Runs f27/f28: f23 final continued 4,000 steps, lr 0.001, per-pixel, sensor of f17 with drop_run_length 8.9.
# Usage: f27_run.sh f27|f28 SEED CORE
set -e
cd /work/main
run=$1; seed=$2; C=$3
B=/work/runs/bin_y
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out /work/runs/$run --init /work/runs/f23_final.smac --sensor /work/runs/hdl64_1024_cb_runs.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed $seed > /work/runs/$run.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/$run/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/$run/select_$m.txt 2>&1
done
[ $run = f27 ] && taskset -c $C $B/smac_score_model /work/runs/f23_final.smac --sim-sensor /work/runs/hdl64_1024_cb_runs.yaml --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/$run/select_f23_on_this_sim.txt 2>&1
echo done > /work/runs/$run.done
