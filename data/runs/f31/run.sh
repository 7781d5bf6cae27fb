#!/bin/bash
# Runs f31/f32: f30 final / f29 final continued 8,000 steps on f29's sensor (gains).
# Usage: f31_run.sh f31|f32 CORE [--resume]
set -e
cd /work/main
run=$1; C=$2; shift 2
B=/work/runs/bin_z
S=/work/runs/hdl64_1024_gain.yaml
init=/work/runs/f30/final.smac; seed=31
[ $run = f32 ] && init=/work/runs/f29/final.smac && seed=32
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out /work/runs/$run --init $init --sensor $S \
  --steps 8000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 4000 --checkpoint-every 200 \
  --ema-decay 0.999 --ema-start 1000 --seed $seed "$@" >> /work/runs/$run.train.log 2>&1
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/$run/$m.smac --sim 50 --sim-seed 1000000010 --threads 1 > /work/runs/$run/select_$m.txt 2>&1
done
for m in final final_ema; do
  taskset -c $C $B/smac_score_model /work/runs/$run/$m.smac --kitti ../shared/data/semantickitti ../shared/data/segnet4d --threads 1 --confusion > /work/runs/$run/real_$m.txt 2>&1
done
echo done > /work/runs/$run.done
