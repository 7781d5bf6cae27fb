#!/bin/bash
set -e
cd /work/main
B=/work/runs/bin_l
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 1 $B/smac_train --out /work/runs/f10 --init /work/runs/f10_init.smac --sensor /work/runs/hdl64_1024_tex.yaml \
  --steps 8000 --lr 0.002 --warmup 200 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 2000 --seed 15 --resume > /work/runs/f10.train2.log 2>&1
echo done > /work/runs/f10.done
