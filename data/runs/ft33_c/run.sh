#!/bin/bash
# Cross-drive fine-tuning of run f33. Usage: run.sh c|d|both CORE. Rule: data/runs/ft33_c/selection_rule.txt.
# Another start (data/runs/ftsoup_c/run.sh): INIT=MODEL.smac PREFIX=NAME B=BINARIES [SENSOR=FILE.yaml] run.sh ...
set -e
cd /work/main
B=${B:-/work/runs/bin_ab}
D=/work/main/data/runs/f33
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
K=../shared/data/semantickitti; S=../shared/data/segnet4d
run=$1
case $run in c) own="$K"; other=$S ;; d) own="$S"; other=$K ;; both) own="$K $S"; other="" ;; esac
name=${PREFIX:-ft33}_$run
taskset -c $2 $B/smac_train --out /work/runs/$name --init ${INIT:-/work/runs/f33/final.smac} --sensor ${SENSOR:-$D/sensor.yaml} --scene $D/scene.yaml \
  --finetune $own --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 --ema-decay 0.99 --ema-start 0 --threads 1 \
  --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 > /work/runs/$name.train.log 2>&1
taskset -c $2 $B/smac_score_model /work/runs/$name/final_ema.smac --kitti $other $own --threads 1 > /work/runs/$name/scores_final_ema.txt 2>&1
echo done > /work/runs/$name.done
