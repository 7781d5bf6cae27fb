#!/bin/bash
# Cross-drive recipe (as ft9_c / ft9_d) from run f12's final weights (the simulator-only candidate chosen by
# data/runs/f11/selection_rule.txt); the simulator with per-class speckle of stuff and things.
# $1 = c (tune on seq 00, score on segnet4d) or d (the reverse); $2 = the core. The model of each run is final_ema.smac, fixed before any score.
set -e
cd /work/main
B=/work/runs/bin_n
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
K=../shared/data/semantickitti; S=../shared/data/segnet4d
run=$1
if [ $run = c ]; then own=$K; other=$S; else own=$S; other=$K; fi
taskset -c $2 $B/smac_train --out /work/runs/ft12_$run --init /work/runs/f12_final.smac --sensor /work/runs/hdl64_1024_sp3.yaml \
  --finetune $own --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 --ema-decay 0.99 --ema-start 0 --threads 1 \
  --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 > /work/runs/ft12_$run.train.log 2>&1
taskset -c $2 $B/smac_score_model /work/runs/ft12_$run/final_ema.smac --kitti $other $own --threads 1 > /work/runs/ft12_$run/scores_final_ema.txt 2>&1
echo done > /work/runs/ft12_$run.done
