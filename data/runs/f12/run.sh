#!/bin/bash
# Run f12: f10 final continued 4,000 steps on the simulator with per-class speckle of stuff and things
# (things: vehicles 0.12, cycles 0.22, persons and riders 0.31), transfer refitted; seed 16 as f11, so the
# same scenes: f11 against f12 measures the things' speckle. Selection: data/runs/f11/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_n
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 0 $B/smac_train --out /work/runs/f12 --init /work/runs/f11_init.smac --sensor /work/runs/hdl64_1024_sp3.yaml \
  --steps 4000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 16 > /work/runs/f12.train.log 2>&1
for m in final final_ema; do
  taskset -c 0 $B/smac_score_model /work/runs/f12/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f12/select_$m.txt 2>&1
done
echo done > /work/runs/f12.done
