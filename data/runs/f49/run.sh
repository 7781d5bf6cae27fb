#!/bin/bash
# Run f49: f40's recipe (f38 final + 4,000 steps, seed 41, laser rows: data/runs/f40/sensor.yaml) with each laser's
# remission gain jittered by +-60 % per scan (--laser-gain-jitter 0.6). Usage: run.sh CORE [--resume]; run from a
# copy, with a copy of data/runs/f38/run.sh beside it as f38_run.sh. Binaries in /work/runs/bin6.
RUN=f49 SEED=41 STEPS=4000 INIT=/work/runs/f38/final.smac SENSOR=/work/main/data/runs/f40/sensor.yaml B=/work/runs/bin6 \
  exec bash "$(dirname "$0")/f38_run.sh" "$@" --laser-gain-jitter 0.6
