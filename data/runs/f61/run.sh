#!/bin/bash
# Runs f61 and f62: f58's / f59's recipe (data/runs/f56/run.sh: the soup J5 continued 2,000 steps at peak lr 0.0005,
# seeds 45 / 46, --laser-gain-jitter 0.3, laser rows, f33's scenes) on the smoother simulator of
# docs/simulator.md, "Measured: range noise and roughness along the laser": range noise 0.008 m instead of the spec
# sheet's 0.02 (data/runs/f61/sensor.yaml = data/runs/f40/sensor.yaml with range_noise_std changed), no facade bumps,
# foliage depth 0.06 m instead of 0.1, grass height scatter 0.005 m (data/runs/f61/scene.yaml = f33's + those three).
# Paired with f58 / f59 (same seeds, same start): the difference is the simulator alone.
# Usage: run.sh f61|f62 CORE   (binaries /work/runs/bin6; run from a copy of this script)
set -e
case $1 in
  f61) SEED=45 ;;
  f62) SEED=46 ;;
  *) echo "usage: run.sh f61|f62 CORE" >&2; exit 2 ;;
esac
cd /work/main
B=/work/runs/bin6
O=/work/runs/$1
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $2 $B/smac_train --out $O --init /work/runs/g/J5.smac --sensor /work/main/data/runs/f61/sensor.yaml \
  --scene /work/main/data/runs/f61/scene.yaml --steps 2000 --lr 0.0005 --warmup 100 --threads 1 \
  --val-scans 10 --validate-every 2000 --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed $SEED \
  --laser-gain-jitter 0.3 >> $O.train.log 2>&1
echo done > $O.done
