#!/bin/bash
# Run f24: f22 final continued 4,000 steps (lr 0.001, seed 26, remission dropout 0.5) on the simulator with the
# grass bump field (0.05 m, 1.0 m), sensor of f17. Scored with remission_input both.
set -e
cd /work/main
B=/work/runs/bin_w
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-0}
taskset -c $C $B/smac_train --out /work/runs/f24 --init /work/runs/f22/final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 26 --remission-dropout 0.5 > /work/runs/f24.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_model_info /work/runs/f24/$m.smac --remission-input both --out /work/runs/f24/${m}_both.smac > /dev/null
  taskset -c $C $B/smac_score_model /work/runs/f24/${m}_both.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f24/select_${m}_both.txt 2>&1
done
echo done > /work/runs/f24.done
