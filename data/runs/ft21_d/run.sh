#!/bin/bash
# Cross-drive fine-tuning of run f21 (two-pass model): run c tunes on seq 00 and is scored on segnet4d, run d the
# reverse. The recipe of data/runs/ft12_c with --remission-dropout 0.5 (so the fine-tuned file says
# remission_input both). Rule: data/runs/ft21_c/selection_rule.txt. Usage: run.sh c|d CORE
set -e
cd /work/main
B=/work/runs/bin_v
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
K=../shared/data/semantickitti; S=../shared/data/segnet4d
run=$1
if [ $run = c ]; then own=$K; other=$S; else own=$S; other=$K; fi
taskset -c $2 $B/smac_train --out /work/runs/ft21_$run --init /work/runs/f21_final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --finetune $own --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 --ema-decay 0.99 --ema-start 0 --threads 1 \
  --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 --remission-dropout 0.5 > /work/runs/ft21_$run.train.log 2>&1
taskset -c $2 $B/smac_score_model /work/runs/ft21_$run/final_ema.smac --kitti $other $own --threads 1 > /work/runs/ft21_$run/scores_final_ema.txt 2>&1
echo done > /work/runs/ft21_$run.done
