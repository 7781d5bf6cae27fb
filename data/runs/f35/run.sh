#!/bin/bash
# Run f35: f33 final continued 6,000 steps (seed 36) on a variant of f33's scenes (more facades, more terraced
# streets, tighter parked rows: scene.yaml here), as a soup ingredient unlike f34a (same scenes, seed 34).
# Another variant (data/runs/f36/run.sh): RUN=NAME SEED=S run.sh ..., with data/runs/NAME/scene.yaml.
# Usage: run.sh CORE [--resume]   (binaries copied to /work/runs/bin; run from a copy of this script)
set -e
cd /work/main
C=$1; shift 1
B=/work/runs/bin
RUN=${RUN:-f35}
D=/work/main/data/runs/$RUN
O=/work/runs/$RUN
export LD_LIBRARY_PATH=$B OMP_WAIT_POLICY=PASSIVE
taskset -c $C $B/smac_train --out $O --init /work/main/data/runs/f33/final.smac --sensor /work/main/data/runs/f33/sensor.yaml \
  --scene $D/scene.yaml --steps 6000 --lr 0.001 --warmup 100 --threads 1 --val-scans 10 --validate-every 6000 \
  --checkpoint-every 200 --ema-decay 0.999 --ema-start 1000 --seed ${SEED:-36} "$@" >> $O.train.log 2>&1
echo done > $O.done
