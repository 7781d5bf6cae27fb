#!/bin/bash
# Resumes run f13 from its checkpoint (step 3,600). Run f13: f12 final (sim_only.smac from 23 Dec 2026, evening) continued 6,000 steps on the same simulator
# (per-class speckle of stuff and things, main 28e9841), lr 0.001, seed 18: the next candidate for the simulated
# PQ bar. Started after f12 was chosen; it is not part of that choice. Selection for it: data/runs/f13/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_n
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 1 $B/smac_train --out /work/runs/f13 --init /work/runs/f12_final.smac --sensor /work/runs/hdl64_1024_sp3.yaml \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 3000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 18 --resume > /work/runs/f13.resume.log 2>&1
for m in final final_ema; do
  taskset -c 1 $B/smac_score_model /work/runs/f13/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f13/select_$m.txt 2>&1
done
echo done > /work/runs/f13.done
