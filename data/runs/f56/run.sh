#!/bin/bash
# Runs f56 and f57: shorter, gentler continuations of f39 / f38 (2,000 steps at peak lr 0.0005 instead of 4,000 at
# 0.001), seeds 43 / 44, --laser-gain-jitter 0.3, the projection by elevation (data/runs/f38/sensor.yaml), f33's scenes;
# otherwise f50's / f51's recipe (data/runs/f50/run.sh, data/runs/f38/run.sh).
# The question: does a continuation this short keep f38's / f39's real score (seq 00's motorcyclist, lost by every
# 4,000-step continuation) while moving far enough to add to a soup?
# Runs f58 and f59: the soup J5 (data/models/sim_only.smac of 25 Dec 2026, third session; /work/runs/g/J5.smac)
# continued the same way, seeds 45 / 46, with laser rows (data/runs/f40/sensor.yaml, J5's projection).
# Usage: run.sh f56|f57|f58|f59 CORE   (binaries /work/runs/bin6; run from a copy of this script)
set -e
case $1 in
  f56) INIT=/work/runs/f39/final.smac SEED=43 ;;
  f57) INIT=/work/runs/f38/final.smac SEED=44 ;;
  f58) INIT=/work/runs/g/J5.smac SEED=45 ;;
  f59) INIT=/work/runs/g/J5.smac SEED=46 ;;
  *) echo "usage: run.sh f56|f57|f58|f59 CORE" >&2; exit 2 ;;
esac
SENSOR=/work/main/data/runs/f38/sensor.yaml
case $1 in f58|f59) SENSOR=/work/main/data/runs/f40/sensor.yaml ;; esac
cd /work/main
B=/work/runs/bin6
O=/work/runs/$1
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $2 $B/smac_train --out $O --init $INIT --sensor $SENSOR \
  --scene /work/main/data/runs/f33/scene.yaml --steps 2000 --lr 0.0005 --warmup 100 --threads 1 \
  --val-scans 10 --validate-every 2000 --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed $SEED \
  --laser-gain-jitter 0.3 >> $O.train.log 2>&1
echo done > $O.done
