#!/bin/bash
# Run f44: f38 final continued 4,000 steps (seed 46) with the projection by laser rows by rank
# (data/runs/f44/sensor.yaml), the simulator that deskews like KITTI, f33's scenes: run f38's script with these settings.
# Usage: run.sh CORE [--resume]; run from a copy, with a copy of f38's script beside it. Binaries in /work/runs/bin5.
RUN=f44 SEED=46 STEPS=4000 INIT=/work/runs/f38/final.smac SENSOR=/work/main/data/runs/f44/sensor.yaml B=/work/runs/bin5 \
  exec bash "$(dirname "$0")/f38_run.sh" "$@"
