#!/bin/bash
# Run ft21_both: run f21 fine-tuned on both labelled drives with the recipe of ft21_c / ft21_d (which beat the
# simulator-only model on the drive they were not tuned on, both ways: data/runs/ft21_c/selection_rule.txt).
set -e
cd /work/main
B=/work/runs/bin_v
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
C=${1:-1}
taskset -c $C $B/smac_train --out /work/runs/ft21_both --init /work/runs/f21_final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --finetune ../shared/data/semantickitti ../shared/data/segnet4d --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 \
  --ema-decay 0.99 --ema-start 0 --threads 1 --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 \
  --remission-dropout 0.5 > /work/runs/ft21_both.train.log 2>&1
taskset -c $C $B/smac_score_model /work/runs/ft21_both/final_ema.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 > /work/runs/ft21_both/scores_final_ema.txt 2>&1
echo done > /work/runs/ft21_both.done
