#!/bin/bash
# Cross-drive recipe (as ft4_c / ft4_d / ft6_*) from run f9's weight average; this one script ran both ft9_c and ft9_d, the simulator with the stuff remission texture.
# The model of each run is final_ema.smac, fixed before any score.
set -e
cd /work/main
B=/work/runs/bin_l
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
K=../shared/data/semantickitti; S=../shared/data/segnet4d
for run in c d; do
  if [ $run = c ]; then own=$K; other=$S; else own=$S; other=$K; fi
  taskset -c 1 $B/smac_train --out /work/runs/ft9_$run --init /work/runs/f9_ema.smac --sensor /work/runs/hdl64_1024_tex.yaml \
    --finetune $own --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 --ema-decay 0.99 --ema-start 0 --threads 1 \
    --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 > /work/runs/ft9_$run.train.log 2>&1
  taskset -c 1 $B/smac_score_model /work/runs/ft9_$run/final_ema.smac --kitti $other $own --threads 1 > /work/runs/ft9_$run/scores_final_ema.txt 2>&1
done
echo done > /work/runs/ft9.done
