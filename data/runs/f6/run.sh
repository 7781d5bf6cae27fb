#!/bin/bash
# Run f6: f4 continued as f5 (seed 11) on the simulator with unmarked parking strips and terraced streets
# (SceneParams::terraced_street_share 0.3). f5 (parking only) is its control.
set -e
cd /work/main
B=/work/runs/bin_j
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
cp data/models/sim_only.smac /work/runs/f6_init.smac
taskset -c 0 $B/smac_train --out /work/runs/f6 --init /work/runs/f6_init.smac --sensor /work/runs/hdl64_1024.yaml \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 1500 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 11 > /work/runs/f6.train.log 2>&1
for m in final final_ema; do
  taskset -c 0 $B/smac_score_model /work/runs/f6/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f6/select_$m.txt 2>&1
  taskset -c 0 $B/smac_score_model /work/runs/f6/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f6/real_$m.txt 2>&1
done
echo done > /work/runs/f6.done
