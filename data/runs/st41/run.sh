#!/bin/bash
# Run st41: self-training from the shipped C3 on the 5 unlabelled KITTI scans (no real label read).
# Usage: run.sh CORE [--resume]; run from a copy. Binaries in /work/runs/bin4.
set -e
cd /work/main
C=$1; shift 1
B=/work/runs/bin4
M=/work/main/data/models/sim_only.smac
P=/work/runs/st41_pseudo
O=/work/runs/st41
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
[ -d $P ] || taskset -c $C $B/smac_pseudo_label $M --scans ../shared/data/kitti_unlabeled --out $P --min-confidence 0.9 \
  --threads 1 > $O.pseudo.log 2>&1
taskset -c $C $B/smac_train --out $O --init $M --sensor /work/main/data/runs/f40/sensor.yaml \
  --scene /work/main/data/runs/f33/scene.yaml --finetune $P --sim-share 0.5 --steps 2000 --lr 0.001 --warmup 50 \
  --ema-decay 0.99 --ema-start 0 --threads 1 --val-scans 5 --validate-every 0 --checkpoint-every 100 --seed 43 \
  "$@" >> $O.train.log 2>&1
echo done > $O.done
