#!/bin/bash
# Cross-drive fine-tuning of run f23 (the new simulator-only model). Usage: ft23_run.sh c|d CORE [b]
# Without b: the recipe of data/runs/ft12_c (per-pixel). With b: that of data/runs/ft21_c (--remission-dropout 0.5,
# remission_input both). Rule: data/runs/ft23_c/selection_rule.txt.
set -e
cd /work/main
B=/work/runs/bin_w
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
K=../shared/data/semantickitti; S=../shared/data/segnet4d
run=$1
if [ $run = c ]; then own=$K; other=$S; else own=$S; other=$K; fi
extra=""; name=ft23_$run
if [ "$3" = b ]; then extra="--remission-dropout 0.5"; name=ft23b_$run; fi
taskset -c $2 $B/smac_train --out /work/runs/$name --init /work/runs/f23_final.smac --sensor /work/runs/hdl64_1024_cb.yaml \
  --finetune $own --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 --ema-decay 0.99 --ema-start 0 --threads 1 \
  --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 $extra > /work/runs/$name.train.log 2>&1
taskset -c $2 $B/smac_score_model /work/runs/$name/final_ema.smac --kitti $other $own --threads 1 > /work/runs/$name/scores_final_ema.txt 2>&1
echo done > /work/runs/$name.done
