#!/bin/bash
# Run f5: f4's recipe (f4 continued 6000 steps, lr 0.001, EMA 0.999 from 1000, seed 10) on the
# simulator with unmarked parking strips (SceneParams::marked_parking_share 0.3). f4 is the baseline.
set -e
cd /work/main
B=/work/runs/bin_i
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
cp data/models/sim_only.smac /work/runs/f5_init.smac
taskset -c 1 $B/smac_train --out /work/runs/f5 --init /work/runs/f5_init.smac --sensor /work/runs/hdl64_1024.yaml \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 1500 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 10 > /work/runs/f5.train.log 2>&1
for m in final final_ema; do
  taskset -c 1 $B/smac_score_model /work/runs/f5/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f5/select_$m.txt 2>&1
  taskset -c 1 $B/smac_score_model /work/runs/f5/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f5/real_$m.txt 2>&1
done
echo done > /work/runs/f5.done
