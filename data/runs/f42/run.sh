#!/bin/bash
# Run f42: the shipped C3 continued 4,000 steps (seed 44) with the projection by laser rows (data/runs/f40/sensor.yaml),
# the simulator that deskews like KITTI, f33's scenes: run f38's script with these settings.
# Usage: run.sh CORE [--resume]; run from a copy, with a copy of f38's script beside it. Binaries in /work/runs/bin4.
RUN=f42 SEED=44 STEPS=4000 INIT=/work/runs/lr/C3.smac SENSOR=/work/main/data/runs/f40/sensor.yaml B=/work/runs/bin4 \
  exec bash "$(dirname "$0")/f38_run.sh" "$@"
