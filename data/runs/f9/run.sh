#!/bin/bash
# Run f9: f6 (sim_only.smac) continued 6,000 steps on the simulator with the stuff remission texture
# (SceneParams::stuff_remission_texture 0.14, speckle 0.07 / foliage 0.22) and the transfer refitted on it.
# Selection fixed before any score: f6, f9 final or f9 weight average, best on --sim 50 --sim-seed 1000000010 of this simulator.
set -e
cd /work/main
B=/work/runs/bin_l
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 1 $B/smac_train --out /work/runs/f9 --init /work/runs/f9_init.smac --sensor /work/runs/hdl64_1024_tex.yaml \
  --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 1500 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed 14 > /work/runs/f9.train.log 2>&1
for m in final final_ema; do
  taskset -c 1 $B/smac_score_model /work/runs/f9/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f9/select_$m.txt 2>&1
done
for m in final final_ema; do
  taskset -c 1 $B/smac_score_model /work/runs/f9/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f9/real_$m.txt 2>&1
done
echo done > /work/runs/f9.done
