#!/bin/bash
# Run f18: f15 final continued 3,000 steps with remission dropout 1 (shape alone), seed 21, on main's simulator.
# Rule: data/runs/f18/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_s
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-1}
taskset -c $C $B/smac_train --out /work/runs/f18 --init /work/runs/f15_final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --steps 3000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 3000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 500 --seed 21 --remission-dropout 1 > /work/runs/f18.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f18/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f18/select_$m.txt 2>&1
done
echo done > /work/runs/f18.done
