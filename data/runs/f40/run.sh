#!/bin/bash
# Run f40: f38 final continued 4,000 steps (seed 41) with the projection by laser rows (data/runs/f40/sensor.yaml:
# f38's sensor with laser_rows: true), the simulator that deskews like KITTI, f33's scenes: run f38's script with
# these settings (the exact command is in f40's invocations.txt). Binaries copied to /work/runs/bin4.
# Usage: run.sh CORE [--resume]; run from a copy, with a copy of f38's script beside it.
RUN=f40 SEED=41 STEPS=4000 INIT=/work/runs/f38/final.smac SENSOR=/work/main/data/runs/f40/sensor.yaml B=/work/runs/bin4 \
  exec bash "$(dirname "$0")/f38_run.sh" "$@"
