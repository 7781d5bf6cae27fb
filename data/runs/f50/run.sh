#!/bin/bash
# Runs f50 and f51: f46's and f47's recipes (4,000 steps from f39 / f38, seeds 42 / 41, --laser-gain-jitter 0.3)
# with the projection by elevation (data/runs/f38/sensor.yaml, as f38 and f39 were trained) instead of laser rows.
# Runs f52 and f53: f50's and f51's recipes without the jitter (their twins).
# Runs f54 and f55: f50's and f51's recipes with --laser-gain-jitter 0.6.
# Usage: run.sh f50|f51|f52|f53|f54|f55 CORE   (binaries /work/runs/bin6; run from a copy of this script and of data/runs/f38/run.sh)
set -e
case $1 in
  f50) INIT=/work/runs/f39/final.smac SEED=42 ;;
  f51) INIT=/work/runs/f38/final.smac SEED=41 ;;
  f52) INIT=/work/runs/f39/final.smac SEED=42 ;;
  f53) INIT=/work/runs/f38/final.smac SEED=41 ;;
  f54) INIT=/work/runs/f39/final.smac SEED=42 ;;
  f55) INIT=/work/runs/f38/final.smac SEED=41 ;;
  *) echo "usage: run.sh f50|f51|f52|f53|f54|f55 CORE" >&2; exit 2 ;;
esac
JITTER=(--laser-gain-jitter 0.3)
case $1 in f52|f53) JITTER=() ;; f54|f55) JITTER=(--laser-gain-jitter 0.6) ;; esac
RUN=$1 SEED=$SEED STEPS=4000 INIT=$INIT SENSOR=/work/main/data/runs/f38/sensor.yaml B=/work/runs/bin6 \
  bash /work/runs/f38_run.sh $2 "${JITTER[@]}"
