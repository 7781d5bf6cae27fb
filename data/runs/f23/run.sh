#!/bin/bash
# Run f23: f12 final continued 4,000 steps (lr 0.001, seed 25) on the simulator with the grass bump field
# (grass_bump_height 0.05 m, grass_bump_scale 1.0 m), sensor of f17 (hdl64_1024_cb.yaml). Per-pixel remission.
set -e
cd /work/main
B=/work/runs/bin_w
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-1}
taskset -c $C $B/smac_train --out /work/runs/f23 --init /work/runs/f12_final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 25 > /work/runs/f23.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/f23/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f23/select_$m.txt 2>&1
done
taskset -c $C $B/smac_score_model /work/runs/f12_final.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f23/select_f12_on_this_sim.txt 2>&1
echo done > /work/runs/f23.done
