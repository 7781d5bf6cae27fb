#!/bin/bash
# Run f10: f6 continued 8,000 steps at lr 0.002 on the simulator with the stuff remission texture (as f9, longer, twice the rate)
# (SceneParams::stuff_remission_texture 0.14, speckle 0.07 / foliage 0.22) and the transfer refitted on it.
# Selection fixed before any score: f6, f10 final or f10 weight average, best on --sim 50 --sim-seed 1000000010 of this simulator.
set -e
cd /work/main
B=/work/runs/bin_l
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c 0 $B/smac_train --out /work/runs/f10 --init /work/runs/f10_init.smac --sensor /work/runs/hdl64_1024_tex.yaml \
  --steps 8000 --lr 0.002 --warmup 200 --threads 1 --val-scans 10 --validate-every 2000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 2000 --seed 15 --resume > /work/runs/f10.train.log 2>&1
for m in final final_ema; do
  taskset -c 0 $B/smac_score_model /work/runs/f10/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/f10/select_$m.txt 2>&1
done
for m in final final_ema; do
  taskset -c 0 $B/smac_score_model /work/runs/f10/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/f10/real_$m.txt 2>&1
done
echo done > /work/runs/f10.done
