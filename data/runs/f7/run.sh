#!/bin/bash
# Run f7: f6 continued 6000 steps (seed 12) on the simulator with foliage depth scatter (SceneParams::foliage_depth_scatter 0.1 m)
# on top of unmarked parking and terraced streets. f6 is the baseline.
set -e
cd /work/main
B=/work/runs/bin_k
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
cp /work/runs/f6/final.smac /work/runs/f7_init.smac
taskset -c 0 $B/smac_train --out /work/runs/f7 --init /work/runs/f7_init.smac --sensor /work/runs/hdl64_1024.yaml \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 1500 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 12 > /work/runs/f7.train.log 2>&1
for m in final final_ema; do
  taskset -c 0 $B/smac_score_model /work/runs/f7/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f7/select_$m.txt 2>&1
  taskset -c 0 $B/smac_score_model /work/runs/f7/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f7/real_$m.txt 2>&1
done
echo done > /work/runs/f7.done
