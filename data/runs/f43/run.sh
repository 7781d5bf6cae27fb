#!/bin/bash
# Run f43: the shipped C3 continued 4,000 steps (seed 45) with rows by elevation (data/runs/f38/sensor.yaml), the
# simulator that deskews like KITTI, f33's scenes: run f38's script with these settings; then stamped with laser rows.
# Usage: run.sh CORE [--resume]; run from a copy, with a copy of f38's script beside it. Binaries in /work/runs/bin4.
set -e
RUN=f43 SEED=45 STEPS=4000 INIT=/work/runs/lr/C3.smac SENSOR=/work/main/data/runs/f38/sensor.yaml B=/work/runs/bin4 \
  bash "$(dirname "$0")/f38_run.sh" "$@"
LD_LIBRARY_PATH=/work/runs/bin4 /work/runs/bin4/smac_model_info /work/runs/f43/final.smac \
  --sensor /work/main/data/runs/f40/sensor.yaml --out /work/runs/f43/final_lr.smac
