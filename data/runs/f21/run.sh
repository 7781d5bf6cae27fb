#!/bin/bash
# Run f21: f19 final continued 4,000 steps, seed 23, with remission dropout 0.5, on the simulator of f17/f19
# (low railings, camber, curbs, wider mount randomisation). Rule: data/runs/f21/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_t
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-1}
taskset -c $C $B/smac_train --out /work/runs/f21 --init /work/runs/f19_final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 23 --remission-dropout 0.5 > /work/runs/f21.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f21/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f21/select_$m.txt 2>&1
done
echo done > /work/runs/f21.done
