#!/bin/bash
# Run f36: f33 final continued 6,000 steps (seed 37) on another variant of f33's scenes (more green frontage, more
# fence panels, lower curbs, looser parked rows: scene.yaml here), a soup ingredient unlike f34a and f35.
# Usage: run.sh CORE [--resume]   (f35's script with this run's name, scenes and seed)
RUN=f36 SEED=37 exec /work/main/data/runs/f35/run.sh "$@"
