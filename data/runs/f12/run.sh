#!/bin/bash
# Run f12: f9 weight average (sim_only.smac) continued 4,000 steps on the simulator with per-class stuff
# speckle (SceneParams facade 0.13, fence 0.42, bark 0.21, pole 0.10, foliage 0.30, grass 0.30) and the transfer refitted on it.
# Selection fixed before any score: data/runs/f11/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_m
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 0 $B/smac_train --out /work/runs/f12 --init /work/runs/f12_init.smac --sensor /work/runs/hdl64_1024_sp.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 17 > /work/runs/f12.train.log 2>&1
for m in final final_ema; do
  taskset -c 0 $B/smac_score_model /work/runs/f12/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f12/select_$m.txt 2>&1
done
echo done > /work/runs/f12.done
