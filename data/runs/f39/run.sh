#!/bin/bash
# Run f39: run f38 with seed 40 (the second ingredient of a soup of two continuations on the simulator that
# deskews like KITTI). Usage: run.sh CORE [--resume]; run from a copy, with a copy of f38's script beside it.
RUN=f39 SEED=40 exec bash "$(dirname "$0")/f38_run.sh" "$@"
