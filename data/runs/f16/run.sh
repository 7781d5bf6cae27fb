#!/bin/bash
# Run f16: f12 final continued 6,000 steps, seed 18 as f13 (its control), on the simulator with low railings.
# Rule: data/runs/f16/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_q
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-1}
taskset -c $C $B/smac_train --out /work/runs/f16 --init /work/runs/f12_final.smac --sensor /work/runs/hdl64_1024_lf.yaml \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 3000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 18 > /work/runs/f16.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f16/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f16/select_$m.txt 2>&1
done
echo done > /work/runs/f16.done
