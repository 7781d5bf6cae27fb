#!/bin/bash
# The cross-drive fine-tuning recipe (as ft4_c, ft4_d, ft4_both) from run f6's selected model ($1).
set -e
cd /work/main
B=/work/runs/bin_j
INIT=$1
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
run() { # core out roots... ; scored on all
  core=$1; out=$2; shift 2
  taskset -c $core $B/smac_train --out /work/runs/$out --init $INIT --sensor /work/runs/hdl64_1024.yaml \
    --finetune "$@" --sim-share 0.5 --steps 600 --lr 0.001 --warmup 50 --ema-decay 0.99 --ema-start 0 \
    --threads 1 --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 1 > /work/runs/$out.train.log 2>&1
  taskset -c $core $B/smac_score_model /work/runs/$out/final_ema.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 > /work/runs/$out/scores_final_ema.txt 2>&1
}
run 0 ft6_c ../shared/data/semantickitti &
run 1 ft6_d ../shared/data/segnet4d
wait
run 1 ft6_both ../shared/data/semantickitti ../shared/data/segnet4d
taskset -c 1 $B/smac_score_model /work/runs/ft6_both/final_ema.smac --sim 100 --threads 1 > /work/runs/ft6_both/scores_sim.txt 2>&1
echo done > /work/runs/ft_f6.done
