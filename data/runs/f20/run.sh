#!/bin/bash
# Run f20: f18's weight average continued 4,000 steps with remission dropout 1 (shape alone), seed 23.
# Rule: data/runs/f20/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_s
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-0}
taskset -c $C $B/smac_train --out /work/runs/f20 --init /work/runs/f18_final_ema.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 4000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 23 --remission-dropout 1 > /work/runs/f20.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f20/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f20/select_$m.txt 2>&1
done
echo done > /work/runs/f20.done
